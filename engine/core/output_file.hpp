#pragma once
// Output files that cannot hurt the user: the one check of an output target and
// the one atomic writer behind every file the programs write (CSV, JSON,
// Markdown, PNG, MP4, project saves).
//
// - A target that exists must be a regular file (or a symbolic link to one): a
//   directory, device, FIFO or socket is refused with an InputError naming the
//   option or job and the path, so `--out /dev/null` never replaces the device.
// - A symbolic link as the target is resolved: the file it points to is
//   replaced and the link stays a link.
// - Data goes to a temporary file in the target's folder, unique per process
//   and write (".NAME.stewart-tmp-PID-N"), renamed over the target at the end:
//   a reader sees the old file or the new one, never half of one, and two
//   processes never share a temporary file. It is removed on every exit path:
//   exceptions (RAII), SIGINT/SIGTERM/SIGHUP/SIGQUIT once
//   installTemporaryFileCleanupOnSignals() ran, and after kill -9 by
//   removeStaleTemporaryFiles() in the next process that writes into the
//   folder (an AtomicFile cleans each folder once per process; the name
//   carries the owner's pid; files of live processes are kept).

#include <filesystem>
#include <string>

namespace stewart {

// The file a write to `path` replaces: `path` itself or, for a symbolic link,
// the file it points to (links followed, relative ones against their folder).
std::filesystem::path resolveOutputTarget(const std::filesystem::path& path);

// Throws InputError if `path` exists and is not a regular file (after
// following symbolic links): "<what>: '<path>' is a character device, not a
// regular file; ...". `what` names the option or job ("--out", "job 'x'").
void checkOutputTarget(const std::filesystem::path& path, const std::string& what);

// Throws InputError if `path` exists and is not a folder (outputs that are folders: --out DIR).
void checkOutputFolder(const std::filesystem::path& path, const std::string& what);

// True if `path` (links followed) exists and cannot be written: no write
// permission bit, or access() refuses it. Root counts as refused by the bits.
bool isReadOnlyFile(const std::filesystem::path& path);

struct AtomicWriteOptions {
  bool durable = false;         // fsync the file and its folder before returning (project saves)
  bool allow_read_only = true;  // false: an existing target without write permission is refused
  std::string what;             // names the option or job in messages; default: the path alone
};

// One atomic write. The constructor checks the target and creates the
// temporary file (permissions of the file it replaces, else 0666 less the
// umask); the writer fills temporaryPath() by any means (ofstream, libpng,
// FFmpeg); commit() renames it over the target. Without commit() the
// destructor removes it. Throws InputError naming the file on failure.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& target, AtomicWriteOptions options = {});
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temporaryPath() const { return temporary_; }
  // The file that commit() replaces (symbolic links resolved).
  const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path requested_, target_, temporary_;
  AtomicWriteOptions options_;
  int slot_ = -1;  // entry in the signal-cleanup registry, -1 if none
  bool committed_ = false;
};

// Writes `text` atomically (AtomicFile).
void writeTextFileAtomically(const std::string& text, const std::filesystem::path& path,
                             const AtomicWriteOptions& options = {});

// True if `name` (a file name, no folder) is a temporary file of AtomicFile
// (or of the project saves of earlier versions, "NAME.json.tmp-PID"); sets
// `owner_pid` to the pid in it.
bool isTemporaryFileName(const std::string& name, long& owner_pid);

// Removes the temporary files in `folder` (not below it) whose owner process
// is gone: those left by a killed process. Never those of a live process,
// never any other file. Returns how many were removed; errors are ignored.
std::size_t removeStaleTemporaryFiles(const std::filesystem::path& folder);

// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGQUIT that remove this
// process's open temporary files, then end the process as the signal would
// have. Call once at start-up (the CLI and the GUI do).
void installTemporaryFileCleanupOnSignals();

}  // namespace stewart
