#include "engine/core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <system_error>

#include "engine/core/error.hpp"

namespace stewart {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTemporaryMarker = ".stewart-tmp-";
constexpr const char* kLegacyProjectMarker = ".json.tmp-";  // saveProjectAtomically before issue 14
constexpr std::size_t kMaxNameBytesKept = 180;              // room for the marker within NAME_MAX (255)

std::string errnoText(int error) {
  return std::strerror(error);
}

// "--out: 'x.csv'" or "'x.csv'": how messages name a target.
std::string label(const std::string& what, const fs::path& path) {
  std::string text = what;
  if (!text.empty()) text += ": ";
  text += '\'';
  text += path.string();
  text += '\'';
  return text;
}

const char* fileKindName(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

bool isReadOnly(const struct stat& st, const fs::path& path) {
  // Mode bits as well as access(): root passes access(W_OK) on a 0444 file.
  return (st.st_mode & 0222) == 0 || ::access(path.c_str(), W_OK) != 0;
}

bool allDigits(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

bool processAlive(long pid) {
  if (pid <= 0 || pid > 0x7fffffffL) return true;  // not a pid we could own: keep the file
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string temporaryName(const std::string& target_name) {
  static std::atomic<unsigned long> sequence{0};
  // Appended piece by piece: "literal" + string trips g++ 12's -Wrestrict.
  std::string name(1, '.');
  name += target_name.substr(0, kMaxNameBytesKept);
  name += kTemporaryMarker;
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(++sequence);
  return name;
}

// --- Temporary files a terminating signal removes ---------------------------------
// A fixed table, because a signal handler may neither allocate nor lock. A
// write that finds it full still works; only its cleanup is left to
// removeStaleTemporaryFiles().

constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
  char path[kPathBytes];
};
Slot g_slots[kSlots];

int registerTemporary(const fs::path& path) {
  std::error_code ec;
  const std::string text = fs::absolute(path, ec).string();
  if (ec || text.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, text.c_str(), text.size() + 1);
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

extern "C" void removeTemporariesAndTerminate(int signal_number) {
  for (Slot& slot : g_slots)
    if (slot.state.load() == 2) ::unlink(slot.path);
  // SA_RESETHAND restored the default action; the signal is blocked until we
  // return, then ends the process as it would have without this handler.
  ::raise(signal_number);
}

// The first write into a folder in this process removes what killed processes left there.
void cleanFolderOnce(const fs::path& folder) {
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  std::error_code ec;
  const fs::path key = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
  {
    const std::lock_guard<std::mutex> guard(mutex);
    if (!cleaned.insert((ec ? folder : key).string()).second) return;
  }
  removeStaleTemporaryFiles(folder.empty() ? fs::path(".") : folder);
}

}  // namespace

fs::path resolveOutputTarget(const fs::path& path) {
  fs::path resolved = path;
  for (int hop = 0; hop < 40; ++hop) {
    std::error_code ec;
    if (!fs::is_symlink(resolved, ec)) break;
    const fs::path link = fs::read_symlink(resolved, ec);
    if (ec) break;
    resolved = link.is_absolute() ? link : resolved.parent_path() / link;
  }
  return resolved;
}

void checkOutputTarget(const fs::path& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ELOOP) throw InputError(label(what, path) + " is a loop of symbolic links; choose another file name");
    return;  // a new file: its folder is checked when it is created
  }
  if (!S_ISREG(st.st_mode))
    throw InputError(label(what, path) + " is " + fileKindName(st.st_mode) +
                     ", not a regular file; outputs only create or replace regular files: choose a file name");
}

bool isReadOnlyFile(const fs::path& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && isReadOnly(st, path);
}

void checkOutputFolder(const fs::path& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw InputError(label(what, path) + " is " + (S_ISREG(st.st_mode) ? "a file" : fileKindName(st.st_mode)) +
                     ", not a folder; choose a folder name");
}

AtomicFile::AtomicFile(const fs::path& target, AtomicWriteOptions options)
    : requested_(target), target_(resolveOutputTarget(target)), options_(std::move(options)) {
  checkOutputTarget(requested_, options_.what);
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  if (exists && !options_.allow_read_only && isReadOnly(st, target_))
    throw InputError(label(options_.what, requested_) + " is read-only; make it writable or save under another name");
  cleanFolderOnce(target_.parent_path());
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary_ = target_.parent_path() / temporaryName(target_.filename().string());
    fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) {
      const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
      throw InputError(label(options_.what, requested_) + ": cannot create a file in the folder '" + folder.string() +
                       "': " + errnoText(errno));
    }
  }
  if (fd < 0) throw InputError(label(options_.what, requested_) + ": no free temporary file name beside it");
  if (exists) (void)::fchmod(fd, st.st_mode & 07777);  // keep the replaced file's permissions
  ::close(fd);
  slot_ = registerTemporary(temporary_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temporary_.c_str());
  unregisterTemporary(slot_);
}

void AtomicFile::commit() {
  if (committed_) return;
  const auto fail = [&](const std::string& step, int error) {
    ::unlink(temporary_.c_str());
    throw InputError(label(options_.what, requested_) + ": " + step + ": " + errnoText(error));
  };
  // Checked again: the target may have been replaced while the data was written.
  checkOutputTarget(target_, options_.what);
  if (options_.durable) {
    const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int error = errno;
      if (fd >= 0) ::close(fd);
      fail("cannot flush '" + temporary_.string() + "' to disk", error);
    }
    ::close(fd);
  }
  if (::rename(temporary_.c_str(), target_.c_str()) != 0)
    fail("cannot rename '" + temporary_.string() + "' over it", errno);
  committed_ = true;
  unregisterTemporary(slot_);
  slot_ = -1;
  if (options_.durable) {
    // Makes the rename itself durable; failing here loses nothing already written.
    const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
    if (const int dir_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir_fd >= 0) {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
  }
}

void writeTextFileAtomically(const std::string& text, const fs::path& path, const AtomicWriteOptions& options) {
  AtomicFile file(path, options);
  {
    std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out)
      throw InputError(label(options.what, path) + ": cannot write '" + file.temporaryPath().string() +
                       "': " + errnoText(errno));
  }
  file.commit();
}

bool isTemporaryFileName(const std::string& name, long& owner_pid) {
  std::string_view pid_text;
  if (const auto at = name.rfind(kTemporaryMarker); at != std::string::npos && !name.empty() && name[0] == '.') {
    const std::string_view rest = std::string_view(name).substr(at + std::strlen(kTemporaryMarker));
    const auto dash = rest.find('-');
    if (dash == std::string_view::npos || !allDigits(rest.substr(dash + 1))) return false;
    pid_text = rest.substr(0, dash);
  } else if (const auto legacy = name.rfind(kLegacyProjectMarker); legacy != std::string::npos && legacy > 0) {
    pid_text = std::string_view(name).substr(legacy + std::strlen(kLegacyProjectMarker));
  } else {
    return false;
  }
  if (!allDigits(pid_text) || pid_text.size() > 10) return false;
  owner_pid = std::stol(std::string(pid_text));
  return true;
}

std::size_t removeStaleTemporaryFiles(const fs::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    long pid = 0;
    if (!isTemporaryFileName(it->path().filename().string(), pid)) continue;
    if (pid == ::getpid() || processAlive(pid)) continue;
    std::error_code entry_ec;
    if (!it->is_regular_file(entry_ec) || it->is_symlink(entry_ec)) continue;
    if (fs::remove(it->path(), entry_ec)) ++removed;
  }
  return removed;
}

void installTemporaryFileCleanupOnSignals() {
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    struct sigaction current {};
    if (::sigaction(signal_number, nullptr, &current) != 0 || current.sa_handler != SIG_DFL) continue;  // keep SIG_IGN
    struct sigaction action {};
    action.sa_handler = removeTemporariesAndTerminate;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    ::sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace stewart
