#pragma once
// Writing results without ever leaving a half-written or lost file: every file goes to a
// temporary name in the same folder, is flushed to disk, then renamed over the old one.
#include <string>

namespace servopneu::sim {

// Creates the folder (and parents) if needed. Throws std::runtime_error naming the path.
void ensure_output_dir(const std::string& dir);
// Atomic replace of dir/name with content. Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace servopneu::sim
