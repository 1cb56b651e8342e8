// The text toolkit (text.hpp).
#include "swarmdrive/common/text.hpp"

#include <algorithm>
#include <array>

namespace swarmdrive::text {

namespace {

constexpr std::string_view kBlank = " \t\r\n";

bool is_blank(std::string_view s) {
  return s.find_first_not_of(kBlank) == std::string_view::npos;
}

}  // namespace

std::string format_number(double v) {
  std::string out;
  append_number(out, v);
  return out;
}

void append_number(std::string& out, double v) {
  std::array<char, 64> buf{};  // the longest double is 24 characters ("-2.2250738585072014e-308")
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(kBlank);
  if (b == std::string_view::npos) return s.substr(s.size());
  return s.substr(b, s.find_last_not_of(kBlank) - b + 1);
}

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t pos = text.find(sep, begin);
    out.emplace_back(trim(text.substr(begin, pos == std::string_view::npos ? pos : pos - begin)));
    if (pos == std::string_view::npos) break;
    begin = pos + 1;
  }
  return out;
}

std::string csv_field(std::string_view s) {
  std::string out;
  append_csv_field(out, s);
  return out;
}

void append_csv_field(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  for (const char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

namespace {

/// Reads one record from text[i...]: its fields; `i` ends after the record's line feed (or at the
/// end). `stop_at_newline` false: the whole text is one record (parse_csv_record).
std::vector<std::string> read_record(std::string_view text, std::size_t& i, bool stop_at_newline) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch == '\n' && stop_at_newline) {
      ++i;
      break;
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  return fields;
}

}  // namespace

std::vector<std::string> parse_csv_record(std::string_view record) {
  std::size_t i = 0;
  return read_record(record, i, false);
}

std::vector<std::vector<std::string>> parse_csv(std::string_view text) {
  std::vector<std::vector<std::string>> records;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t begin = i;
    std::vector<std::string> fields = read_record(text, i, true);
    if (!is_blank(text.substr(begin, i - begin))) records.push_back(std::move(fields));
  }
  return records;
}

std::size_t line_of_offset(std::string_view text, std::size_t offset) {
  const std::string_view head = text.substr(0, std::min(offset, text.size()));
  return 1 + static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
}

bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

}  // namespace swarmdrive::text
