#include "sim/output_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace servopneu::sim {

void ensure_output_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder: " + ec.message());
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::string pattern = path_ + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
  temporary_ = name.data();
  // mkstemp's 0600 would make results private to the writer.
  [[maybe_unused]] const int mode_rc = ::fchmod(fd_, 0644);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!published_) ::unlink(temporary_.c_str());
}

void AtomicFile::write(std::string_view data) {
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + written, data.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(temporary_ + ": write failed: " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  sync();
  publish();
}

void AtomicFile::sync() {
  if (synced_) return;
  const int fd = fd_;
  fd_ = -1;
  synced_ = true;
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(temporary_ + ": flush failed: " + std::strerror(err));
  }
  if (::close(fd) != 0)
    throw std::runtime_error(temporary_ + ": flush failed: " + std::strerror(errno));
}

void AtomicFile::publish() {
  if (!synced_) throw std::logic_error(path_ + ": published before it was synced");
  if (::rename(temporary_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot replace: " + std::strerror(errno));
  published_ = true;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

}  // namespace servopneu::sim
