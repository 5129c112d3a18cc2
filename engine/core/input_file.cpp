#include "engine/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

// Closes the descriptor on every exit path.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string fileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

[[noreturn]] void failSystemCall(const std::filesystem::path& path, std::string_view what, const char* action) {
  throw InputError(path.string() + ": cannot " + action + " the " + std::string(what) + ": " + std::strerror(errno));
}

[[noreturn]] void failTooLarge(const std::filesystem::path& path, std::string_view what, const std::string& size,
                               std::uintmax_t max_bytes) {
  throw InputError(path.string() + ": the " + std::string(what) + " is too large: got " + size + ", expected at most " +
                   describeByteCount(max_bytes));
}

// Reads until end of file, or until one byte more than `max_bytes` has been read.
std::string readAtMost(int fd, const std::filesystem::path& path, std::string_view what, std::uintmax_t size_hint,
                       std::uintmax_t max_bytes) {
  constexpr std::size_t kChunk = 1 << 16;
  std::string text;
  text.reserve(static_cast<std::size_t>(std::min(size_hint, max_bytes) + 1));
  char buffer[kChunk];
  while (text.size() <= max_bytes) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uintmax_t>(kChunk, max_bytes + 1 - text.size()));
    const ssize_t n = ::read(fd, buffer, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) failSystemCall(path, what, "read");
    if (n == 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  failTooLarge(path, what, "more than " + describeByteCount(max_bytes), max_bytes);
}

}  // namespace

std::string describeByteCount(std::uintmax_t bytes) {
  static constexpr const char* kUnits[] = {"KiB", "MiB", "GiB", "TiB"};
  const std::string exact = std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  if (bytes < 1024) return exact;
  int unit = 0;
  while (unit + 1 < 4 && bytes >= (std::uintmax_t{1024} << (10 * (unit + 1)))) ++unit;
  const std::uintmax_t unit_bytes = std::uintmax_t{1024} << (10 * unit);
  if (bytes % unit_bytes == 0) return std::to_string(bytes / unit_bytes) + " " + kUnits[unit];
  char rounded[32];
  std::snprintf(rounded, sizeof rounded, "%.1f %s", static_cast<double>(bytes) / static_cast<double>(unit_bytes),
                kUnits[unit]);
  return exact + " (" + rounded + ")";
}

std::string readInputFile(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (fd.get() < 0) failSystemCall(path, what, "open");
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) failSystemCall(path, what, "inspect");
  if (!S_ISREG(info.st_mode))
    throw InputError(path.string() + ": is " + fileTypeName(info.st_mode) + ", expected a regular file (the " +
                     std::string(what) + ")");
  const auto size = static_cast<std::uintmax_t>(info.st_size);
  if (size > max_bytes) failTooLarge(path, what, describeByteCount(size), max_bytes);
  try {
    // The size may change while reading, and files such as those in /proc
    // report 0: the limit is enforced on what is read, not on st_size.
    return readAtMost(fd.get(), path, what, size, max_bytes);
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() + ": out of memory reading the " + std::string(what) + " of " +
                     describeByteCount(size));
  }
}

}  // namespace stewart
