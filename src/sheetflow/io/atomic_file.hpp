// Writes a whole file so that a crash or kill never leaves it half-written: temporary file, fsync, rename.
#pragma once

#include <string>

namespace sheetflow {

// Replaces `path` with `content` atomically (POSIX rename). Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& content);

// The whole of `path` (binary). Throws std::runtime_error naming it if it cannot be read.
std::string read_whole_file(const std::string& path);

}  // namespace sheetflow
