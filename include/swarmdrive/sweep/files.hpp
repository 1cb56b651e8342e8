#pragma once
/// File helpers of the sweep module: atomic file writes (tmp + rename) and whole-file reads. The
/// text helpers (numbers, trim, CSV) are common/text.hpp.
#include <string>

namespace swarmdrive::sweep {

/// Writes `content` to `path` + ".tmp", flushes it to disk and renames it over `path`, so a reader
/// sees either the old or the new file, never a half-written one. Throws swarmdrive::Error.
void write_file_atomic(const std::string& path, const std::string& content);

/// The whole file; throws InputError "<path>: cannot open file (<reason>)".
std::string read_file(const std::string& path);

}  // namespace swarmdrive::sweep
