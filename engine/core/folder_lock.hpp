#pragma once
// The lock of a results folder: an advisory lock (flock) on DIR/.stewart-run.lock,
// held while a run writes into DIR, so that a second run into the same folder
// fails at once with a clear message instead of interleaving its files with
// the first one's. The kernel releases the lock when the process ends, however
// it ends, so a killed run never blocks the next. The file holds the owner's
// description ("stewart run pid 1234 since 2024-05-01T12:34:56Z") for that message.

#include <filesystem>
#include <string>

namespace stewart {

class FolderLock {
 public:
  static constexpr const char* kFileName = ".stewart-run.lock";

  // Takes the lock of `folder` (which must exist) for `owner`, or throws
  // InputError: "<what>: folder 'DIR' is in use by <owner of the lock>; wait
  // for it or choose another <what>". `what` names the option ("--out").
  FolderLock(const std::filesystem::path& folder, const std::string& owner, const std::string& what);
  ~FolderLock();  // removes the lock file and releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

// "stewart run pid 1234 since 2024-05-01T12:34:56Z": the owner text of this process.
std::string folderLockOwner(const std::string& command, const std::string& started_utc);

}  // namespace stewart
