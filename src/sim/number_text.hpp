#pragma once
/// Numbers as text: the shortest text of a number for messages and SUMO arguments, and a strict
/// parse of an XML attribute (private to src/sim; one copy
/// for scenario.cpp, sumo_args.cpp and ego_trip.cpp until issue 14's common text toolkit lands).
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace swarmdrive::sim::detail {

/// Shortest text that parses back to exactly v: "0.05", "600", "0.8".
inline std::string format_number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}

/// The whole text (spaces and tabs around it ignored, one leading '+' allowed) as a T; nullopt if
/// it is not exactly one number, or for a double not finite.
template <class T>
std::optional<T> parse_number(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return v;
}

}  // namespace swarmdrive::sim::detail
