#pragma once
// Independent tasks run in forked child processes, at most `workers` at once.
//
// Why processes and not threads: the work this serves (one Ipopt solve per
// start of the worst-case optimiser) calls MUMPS, which keeps global state
// and is not thread-safe (coin-or/Ipopt#733), so two solves in one process
// corrupt each other. A forked child has its own copy of that state, sees the
// parent's model without copying it (copy-on-write), and sends its result
// back through a pipe as bytes (ByteWriter / ByteReader below); a task is
// deterministic, so its bytes are the same as in the parent.
//
// The child leaves through _exit: it runs no destructor or atexit handler of
// the parent's objects; stdio's buffers are emptied before each fork, so that
// nothing the parent had printed is printed again by a child. Forking from a
// multithreaded process (the GUI runs jobs in a background thread) is safe
// for this work because the child only computes, allocates and writes to its
// pipe before it exits.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace stewart {

// The cores this process may use (its CPU affinity mask), at least 1.
int availableCores();

// Little-endian byte encoding of plain values for ProcessTaskResult::bytes.
class ByteWriter {
 public:
  void put(double v);
  void put(std::int64_t v);
  void put(int v) { put(static_cast<std::int64_t>(v)); }
  void put(bool v) { put(static_cast<std::int64_t>(v ? 1 : 0)); }
  void put(const std::string& s);
  void put(const std::vector<double>& v);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what ByteWriter wrote, in the same order; reading past the end is a
// programmer error (std::logic_error).
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  double real();
  std::int64_t integer();
  bool flag() { return integer() != 0; }
  std::string text();
  std::vector<double> reals();
  bool done() const { return at_ == bytes_.size(); }

 private:
  void take(void* out, std::size_t size);
  const std::string& bytes_;
  std::size_t at_ = 0;
};

struct ProcessTaskResult {
  enum class Status {
    NotRun,      // cancelled before it started, or killed by the cancel
    Done,        // bytes hold the task's result
    InputError,  // the task threw stewart::InputError: message is its what()
    Failed,      // it threw another exception, or the child died (message says how)
  };
  Status status = Status::NotRun;
  std::string bytes;
  std::string message;
};

// Reports a task's own progress in [0, 1] from inside the task.
using TaskProgress = std::function<void(double fraction)>;
using ProcessTask = std::function<std::string(int task, const TaskProgress& progress)>;

// Runs task(0) .. task(count - 1), each in its own forked child, at most
// `workers` (>= 1) at a time, in index order as workers free up. progress is
// called in this process (the caller's thread) with a task's index and its
// fraction done. Setting *cancel kills the running children (their results are
// NotRun) and starts no more. Throws std::system_error if a pipe or fork
// cannot be made.
std::vector<ProcessTaskResult> runInProcesses(int count, int workers, const ProcessTask& task,
                                              const std::function<void(int task, double fraction)>& progress = {},
                                              const std::atomic<bool>* cancel = nullptr);

// The queue form, for work that is found as results come in: whenever a
// worker is free, next() is asked for a task (nullopt: nothing to start now);
// done(id, result) is called as each task ends, and may make next() return
// more. Ends when nothing runs and next() has nothing; a cancel kills the
// running tasks (done is not called for them) and ends it.
struct QueuedTask {
  int id = 0;  // passed back to done() and progress
  std::function<std::string(const TaskProgress& progress)> run;
};
using NextTask = std::function<std::optional<QueuedTask>()>;
using TaskDone = std::function<void(int id, ProcessTaskResult result)>;
void runProcessQueue(int workers, const NextTask& next, const TaskDone& done,
                     const std::function<void(int id, double fraction)>& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
