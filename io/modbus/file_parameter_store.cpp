#include "io/modbus/file_parameter_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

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

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "not a regular file";
}

}  // namespace

FileParameterStore::LoadError FileParameterStore::last_load_error() const {
  std::lock_guard lock(status_mutex_);
  return load_error_;
}

std::string FileParameterStore::last_load_message() const {
  std::lock_guard lock(status_mutex_);
  return load_message_;
}

bool FileParameterStore::fail_load(LoadError error, std::string message) {
  std::lock_guard lock(status_mutex_);
  load_error_ = error;
  load_message_ = path_ + ": " + std::move(message);
  return false;
}

bool FileParameterStore::load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  Fd fd(::open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ENOENT) return fail_load(LoadError::missing, "no such file");
    return fail_load(LoadError::read_failed, std::string("cannot open: ") + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    return fail_load(LoadError::read_failed, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return fail_load(LoadError::not_regular,
                     std::string(file_kind(st.st_mode)) + ", not a regular file");
  size = 0;
  while (true) {
    // Read one byte past capacity to tell "fits" from "too long".
    std::uint8_t probe = 0;
    std::uint8_t* dst = size < capacity ? buffer + size : &probe;
    const std::size_t want = size < capacity ? capacity - size : 1;
    const ssize_t n = ::read(fd.get(), dst, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return fail_load(LoadError::read_failed, std::string("read: ") + std::strerror(errno));
    if (n == 0) break;
    if (size >= capacity)  // longer than any valid blob
      return fail_load(LoadError::too_long, std::to_string(st.st_size) + " bytes, more than the " +
                                                std::to_string(capacity) +
                                                " a parameter set can have");
    size += static_cast<std::size_t>(n);
  }
  std::lock_guard lock(status_mutex_);
  load_error_ = LoadError::none;
  load_message_.clear();
  return true;
}

std::size_t FileParameterStore::remove_stale_temporaries() {
  namespace fs = std::filesystem;
  const fs::path prefix(temporary_prefix());
  const std::string name_prefix = prefix.filename().string();
  fs::path dir = prefix.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  std::size_t removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() != name_prefix.size() + 6 || name.compare(0, name_prefix.size(), name_prefix))
      continue;
    // symlink_status: a planted symlink is removed itself, never followed.
    const fs::file_status st = fs::symlink_status(it->path(), ec);
    if (ec || fs::is_directory(st)) continue;
    if (fs::remove(it->path(), ec)) ++removed;
  }
  return removed;
}

bool FileParameterStore::save(const std::uint8_t* data, std::size_t size) {
  std::string name = temporary_prefix() + "XXXXXX";
  std::vector<char> tmp(name.begin(), name.end());
  tmp.push_back('\0');
  // mkstemp creates the file exclusively (O_CREAT | O_EXCL), never through a symlink.
  Fd fd(::mkostemp(tmp.data(), O_CLOEXEC));
  if (fd.get() < 0) return false;
  if (::fchmod(fd.get(), 0644) != 0 || !write_all(fd.get(), data, size) || ::fsync(fd.get()) != 0 ||
      !fd.close_checked()) {
    ::unlink(tmp.data());
    return false;
  }
  if (::rename(tmp.data(), path_.c_str()) != 0) {
    ::unlink(tmp.data());
    return false;
  }
  // The rename itself is durable only once the directory entry is on disk.
  std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  if (dir.empty()) dir = ".";
  Fd dir_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  return dir_fd.get() >= 0 && ::fsync(dir_fd.get()) == 0;
}

}  // namespace servopneu::io::modbus
