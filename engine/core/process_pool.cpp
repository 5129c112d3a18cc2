#include "engine/core/process_pool.hpp"

#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "engine/core/error.hpp"

namespace stewart {

int availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

void ByteWriter::put(double v) {
  bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void ByteWriter::put(std::int64_t v) {
  bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void ByteWriter::put(const std::string& s) {
  put(static_cast<std::int64_t>(s.size()));
  bytes_.append(s);
}
void ByteWriter::put(const std::vector<double>& v) {
  put(static_cast<std::int64_t>(v.size()));
  bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

void ByteReader::take(void* out, std::size_t size) {
  if (size > bytes_.size() - at_) throw std::logic_error("ByteReader: read past the end of the bytes");
  std::memcpy(out, bytes_.data() + at_, size);
  at_ += size;
}
double ByteReader::real() {
  double v;
  take(&v, sizeof v);
  return v;
}
std::int64_t ByteReader::integer() {
  std::int64_t v;
  take(&v, sizeof v);
  return v;
}
std::string ByteReader::text() {
  const auto size = static_cast<std::size_t>(integer());
  if (size > bytes_.size() - at_) throw std::logic_error("ByteReader: a text longer than the bytes left");
  std::string s = bytes_.substr(at_, size);
  at_ += size;
  return s;
}
std::vector<double> ByteReader::reals() {
  const auto size = static_cast<std::size_t>(integer());
  if (size > (bytes_.size() - at_) / sizeof(double)) throw std::logic_error("ByteReader: more reals than bytes left");
  std::vector<double> v(size);
  take(v.data(), size * sizeof(double));
  return v;
}

namespace {

// A child's messages: one type byte, the payload's length (8 bytes), the payload.
enum Frame : char { kProgress = 'P', kResult = 'R', kInputError = 'I', kFailure = 'F' };

void writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);  // the parent is gone: nothing to report to
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void sendFrame(int fd, Frame type, const std::string& payload) {
  std::string frame(1, type);
  const std::uint64_t size = payload.size();
  frame.append(reinterpret_cast<const char*>(&size), sizeof size);
  frame.append(payload);
  writeAll(fd, frame.data(), frame.size());
}

[[noreturn]] void runChild(int fd, const std::function<std::string(const TaskProgress&)>& task) {
  int code = 0;
  try {
    double reported = -1.0;
    const TaskProgress progress = [&](double f) {
      if (f < reported + 0.005 && f < 1.0) return;  // a frame per half per cent at most
      reported = f;
      ByteWriter w;
      w.put(f);
      sendFrame(fd, kProgress, w.bytes());
    };
    sendFrame(fd, kResult, task(progress));
  } catch (const InputError& e) {
    sendFrame(fd, kInputError, e.what());
    code = 1;
  } catch (const std::exception& e) {
    sendFrame(fd, kFailure, e.what());
    code = 1;
  } catch (...) {
    sendFrame(fd, kFailure, "an exception that is not a std::exception");
    code = 1;
  }
  ::close(fd);
  _exit(code);
}

struct Child {
  pid_t pid = -1;
  int fd = -1;
  int task = 0;
  std::string buffer;  // bytes read but not yet parsed
  bool reported = false;
  ProcessTaskResult result;
};

// Parses the complete frames at the front of the child's buffer.
void parseFrames(Child& child, ProcessTaskResult& result, const std::function<void(int, double)>& progress) {
  constexpr std::size_t kHeader = 1 + sizeof(std::uint64_t);
  for (;;) {
    if (child.buffer.size() < kHeader) return;
    std::uint64_t size;
    std::memcpy(&size, child.buffer.data() + 1, sizeof size);
    if (child.buffer.size() - kHeader < size) return;
    const char type = child.buffer[0];
    std::string payload = child.buffer.substr(kHeader, size);
    child.buffer.erase(0, kHeader + size);
    if (type == kProgress) {
      if (progress) progress(child.task, ByteReader(payload).real());
      continue;
    }
    child.reported = true;
    result.status = type == kResult       ? ProcessTaskResult::Status::Done
                    : type == kInputError ? ProcessTaskResult::Status::InputError
                                          : ProcessTaskResult::Status::Failed;
    (type == kResult ? result.bytes : result.message) = std::move(payload);
  }
}

std::string exitDescription(int status) {
  if (WIFSIGNALED(status))
    return "the worker process died of signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "the worker process exited with code " + std::to_string(WEXITSTATUS(status)) + " without a result";
}

void reap(Child& child, ProcessTaskResult& result, bool killed) {
  ::close(child.fd);
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (killed && !child.reported) {
    result = ProcessTaskResult{};
    return;
  }
  if (!child.reported) {
    result.status = ProcessTaskResult::Status::Failed;
    result.message = exitDescription(status);
  }
}

// A child must not outlive the process that started it (a killed run would
// leave solves running on its cores), nor hold that process's other files
// open: a run's folder lock (flock) lasts while any process holds its
// descriptor, so a child of a killed run would block the next run.
void detachChild(int keep_fd, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) _exit(1);  // the parent died before the prctl
  if (keep_fd > 3) ::close_range(3, static_cast<unsigned>(keep_fd) - 1, 0);
  ::close_range(static_cast<unsigned>(keep_fd) + 1, ~0U, 0);
}

Child spawn(int id, const std::function<std::string(const TaskProgress&)>& task) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::system_error(errno, std::generic_category(), "process pool: pipe");
  // Empty stdio's buffers first: a child must not write the parent's pending
  // output a second time (Ipopt's libraries flush stdio in the child).
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::system_error(error, std::generic_category(), "process pool: fork");
  }
  if (pid == 0) {
    ::close(fds[0]);
    detachChild(fds[1], parent);
    runChild(fds[1], task);
  }
  ::close(fds[1]);
  Child child;
  child.pid = pid;
  child.fd = fds[0];
  child.task = id;
  return child;
}

}  // namespace

void runProcessQueue(int workers, const NextTask& next, const TaskDone& done,
                     const std::function<void(int, double)>& progress, const std::atomic<bool>* cancel) {
  if (workers < 1) throw std::logic_error("runProcessQueue: workers must be at least 1");
  std::vector<Child> running;
  auto cancelled = [&] { return cancel && cancel->load(); };
  auto killAll = [&] {
    for (Child& c : running) {
      ::kill(c.pid, SIGKILL);
      reap(c, c.result, true);  // a task that had already reported keeps its result
      if (c.result.status != ProcessTaskResult::Status::NotRun) done(c.task, std::move(c.result));
    }
    running.clear();
  };
  try {
    for (;;) {
      while (!cancelled() && static_cast<int>(running.size()) < workers) {
        std::optional<QueuedTask> queued = next();
        if (!queued) break;
        running.push_back(spawn(queued->id, queued->run));
      }
      if (cancelled()) {
        killAll();
        return;
      }
      if (running.empty()) return;  // nothing runs and nothing is left to start
      std::vector<pollfd> fds;
      for (const Child& c : running) fds.push_back({c.fd, POLLIN, 0});
      // A timeout, so that a cancel is seen while every child computes.
      if (::poll(fds.data(), fds.size(), 100) < 0 && errno != EINTR)
        throw std::system_error(errno, std::generic_category(), "process pool: poll");
      for (std::size_t i = running.size(); i-- > 0;) {
        if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Child& c = running[i];
        char chunk[65536];
        const ssize_t n = ::read(c.fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n > 0) {
          c.buffer.append(chunk, static_cast<std::size_t>(n));
          parseFrames(c, c.result, progress);
          continue;
        }
        // End of file: the child has finished. done() may queue more work.
        Child finished = std::move(c);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        reap(finished, finished.result, false);
        done(finished.task, std::move(finished.result));
      }
    }
  } catch (...) {
    for (Child& c : running) {
      ::kill(c.pid, SIGKILL);
      ProcessTaskResult ignored;
      reap(c, ignored, true);
    }
    throw;
  }
}

std::vector<ProcessTaskResult> runInProcesses(int count, int workers, const ProcessTask& task,
                                              const std::function<void(int, double)>& progress,
                                              const std::atomic<bool>* cancel) {
  std::vector<ProcessTaskResult> results(static_cast<std::size_t>(std::max(count, 0)));
  int next = 0;
  runProcessQueue(
      workers,
      [&]() -> std::optional<QueuedTask> {
        if (next >= count) return std::nullopt;
        const int index = next++;
        return QueuedTask{index, [&task, index](const TaskProgress& report) { return task(index, report); }};
      },
      [&](int index, ProcessTaskResult r) { results[index] = std::move(r); }, progress, cancel);
  return results;
}

}  // namespace stewart
