#pragma once
/// The text toolkit of every module: numbers as the shortest text that reads back exactly, strict
/// number parsing, trimming and splitting, CSV fields and records (RFC 4180). One copy for the
/// whole project (issue 14); SUMO-free and allocation-light.
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace swarmdrive::text {

/// Shortest text that parses back to exactly v (std::to_chars): "600", "12.5", "0.05", "1e-06",
/// "-0"; "nan" ("-nan" for a NaN with the sign bit), "inf", "-inf".
std::string format_number(double v);

/// format_number(v) appended to `out` (no temporary string: for per-cycle CSV rows).
void append_number(std::string& out, double v);

/// The whole of `s` as a T (one leading '+' allowed, no spaces: trim first where they are
/// allowed); nullopt if it is not exactly one number, out of T's range, or for a floating T not
/// finite.
template <class T>
std::optional<T> parse_number(std::string_view s) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return v;
}

/// `s` without the spaces, tabs, carriage returns and line feeds at both ends (a view into `s`:
/// keep `s` alive).
std::string_view trim(std::string_view s);

/// `text` split at every `sep`, each entry trimmed; empty entries are kept (so callers can reject
/// them), "" gives one empty entry.
std::vector<std::string> split(std::string_view text, char sep);

/// One CSV field (RFC 4180): quoted, with quotes doubled, only if it holds a comma, a quote or a
/// line break; otherwise as it is.
std::string csv_field(std::string_view s);
/// csv_field(s) appended to `out`.
void append_csv_field(std::string& out, std::string_view s);

/// The fields of one CSV record (RFC 4180, as csv_field writes them). A carriage return outside
/// quotes is dropped; "" gives one empty field.
std::vector<std::string> parse_csv_record(std::string_view record);

/// A whole CSV text: one entry per record, each the fields of parse_csv_record. Records end at a
/// line feed outside quotes (so a quoted field may hold line breaks); blank lines are skipped.
std::vector<std::vector<std::string>> parse_csv(std::string_view text);

/// The 1-based line of byte `offset` in `text` (offsets past the end count as the end): where a
/// parser's error offset points, for a "line L" in its message.
std::size_t line_of_offset(std::string_view text, std::size_t offset);

/// `bytes` start with the gzip magic bytes 1f 8b (SUMO reads .xml.gz files).
bool is_gzip(std::string_view bytes);

}  // namespace swarmdrive::text
