#include "io/modbus/file_parameter_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

namespace servopneu::io::modbus {
namespace {

// Closes a descriptor on every path out of a function.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  bool close_checked() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }

 private:
  int fd_;
};

bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

bool FileParameterStore::load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) {
  Fd fd(::open(path_.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return false;
  size = 0;
  while (true) {
    // Read one byte past capacity to tell "fits" from "too long".
    std::uint8_t probe = 0;
    std::uint8_t* dst = size < capacity ? buffer + size : &probe;
    const std::size_t want = size < capacity ? capacity - size : 1;
    const ssize_t n = ::read(fd.get(), dst, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    if (size >= capacity) return false;  // longer than any valid blob
    size += static_cast<std::size_t>(n);
  }
}

bool FileParameterStore::save(const std::uint8_t* data, std::size_t size) {
  const std::string tmp = temporary_path();
  {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) return false;
    if (!write_all(fd.get(), data, size) || ::fsync(fd.get()) != 0 || !fd.close_checked()) {
      ::unlink(tmp.c_str());
      return false;
    }
  }
  if (::rename(tmp.c_str(), path_.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return false;
  }
  // The rename itself is durable only once the directory entry is on disk.
  std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  if (dir.empty()) dir = ".";
  Fd dir_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  return dir_fd.get() >= 0 && ::fsync(dir_fd.get()) == 0;
}

}  // namespace servopneu::io::modbus
