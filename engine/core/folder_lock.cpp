#include "engine/core/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

// The owner text of a held lock, "" if the owner has not written it yet.
std::string ownerOf(int fd) {
  char text[512];
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string owner(text, static_cast<std::size_t>(n));
  while (!owner.empty() && (owner.back() == '\n' || owner.back() == '\r')) owner.pop_back();
  return owner;
}

bool sameFile(int fd, const std::filesystem::path& path) {
  struct stat held {
  }, named{};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
         held.st_ino == named.st_ino;
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& folder, const std::string& owner, const std::string& what)
    : file_(folder / kFileName) {
  const std::string where = what + ": folder '" + folder.string() + "'";
  // The owner removes the file when it is done; one that was removed between
  // our open and our flock is no lock at all, so open it again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      throw InputError(where + ": cannot open the lock file '" + file_.string() + "': " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = ownerOf(fd);
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw InputError(where + " is in use by " + (holder.empty() ? std::string("another stewart process") : holder) +
                         "; wait for it or choose another " + what);
      throw InputError(where + ": cannot lock '" + file_.string() + "': " + std::strerror(error));
    }
    if (sameFile(fd, file_)) {
      const std::string text = owner + "\n";
      const bool described =
          ::ftruncate(fd, 0) == 0 && ::pwrite(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size());
      (void)described;  // without its description the lock still holds; a second run then names no owner
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw InputError(where + ": cannot take the lock '" + file_.string() + "': it keeps being replaced");
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());  // while still holding the lock: see the constructor
  ::close(fd_);
}

std::string folderLockOwner(const std::string& command, const std::string& started_utc) {
  return command + " pid " + std::to_string(::getpid()) + " since " + started_utc;
}

}  // namespace stewart
