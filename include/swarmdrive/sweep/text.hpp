#pragma once
/// Small text and file helpers of the sweep module: number formatting, CSV fields, value lists
/// and atomic file writes (tmp + rename).
#include <string>
#include <vector>

namespace swarmdrive::sweep {

/// Shortest text that parses back to exactly v ("600", "12.5", "0.05"); "nan", "inf", "-inf".
std::string format_number(double v);

/// Parses a finite number ("600", "12.5"); false if `text` is not exactly one.
bool parse_number(const std::string& text, double& out);

/// Spaces and tabs (and a trailing \r) removed at both ends.
std::string trim(const std::string& s);

/// `text` split at `sep`, entries trimmed (empty entries are kept, so callers can reject them).
std::vector<std::string> split(const std::string& text, char sep);

/// RFC 4180: quoted only if it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);

/// One CSV record (RFC 4180, as written by csv_field) into its fields.
std::vector<std::string> parse_csv_line(const std::string& line);

/// Writes `content` to `path` + ".tmp", flushes it to disk and renames it over `path`, so a reader
/// sees either the old or the new file, never a half-written one. Throws swarmdrive::Error.
void write_file_atomic(const std::string& path, const std::string& content);

/// The whole file; throws InputError "<path>: cannot open file (<reason>)".
std::string read_file(const std::string& path);

}  // namespace swarmdrive::sweep
