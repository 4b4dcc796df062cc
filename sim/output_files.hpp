#pragma once
// Writing results without ever leaving a half-written or lost file: every file goes to a
// temporary name in the same folder, is flushed to disk, then renamed over the old one.
#include <string>
#include <string_view>

namespace servopneu::sim {

// Creates the folder (and parents) if needed. Throws std::runtime_error naming the path.
void ensure_output_dir(const std::string& dir);

// A file written in pieces that appears at `path` only on commit(): until then it is a
// temporary file with a unique name beside it (created exclusively, so nothing planted
// under that name is followed), removed again if the writer is destroyed uncommitted (an
// error or bad input halfway). Throws std::runtime_error naming the path.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);
  // fsync, close, rename over `path`: sync() then publish().
  void commit();
  // fsync and close the temporary file, which stays under its temporary name (removed if
  // the writer is destroyed unpublished). Files written together are synced first, each
  // while the others are still being made, and published last, so that an error on any
  // of them leaves every earlier result as it was.
  void sync();
  // Renames the synced temporary file over `path`.
  void publish();
  const std::string& path() const { return path_; }
  // Where the bytes written so far are (readable before commit()).
  const std::string& temporary_path() const { return temporary_; }

 private:
  std::string path_;
  std::string temporary_;
  int fd_ = -1;
  bool synced_ = false;
  bool published_ = false;
};

// Atomic replace of dir/name with content. Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace servopneu::sim
