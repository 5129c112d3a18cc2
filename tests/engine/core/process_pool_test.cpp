// The process pool: results in task order whatever the number of workers,
// each failure kept to its task (an input error, another exception, a child
// that dies), progress from inside the children, and a cancel that starts
// nothing more.

#include "engine/core/process_pool.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <deque>
#include <map>
#include <set>

#include "engine/core/error.hpp"
#include "engine/core/folder_lock.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

std::string encodeSquare(int task) {
  ByteWriter w;
  w.put(task);
  w.put(std::sqrt(static_cast<double>(task)));
  w.put(std::string("task ") + std::to_string(task));
  w.put(std::vector<double>(static_cast<std::size_t>(task), 0.25));
  w.put(static_cast<std::int64_t>(::getpid()));
  return w.bytes();
}

TEST(ByteCoding, ReadsBackWhatWasWrittenAndRefusesToReadPastTheEnd) {
  ByteWriter w;
  w.put(-1.0 / 3.0);
  w.put(std::numeric_limits<double>::quiet_NaN());
  w.put(true);
  w.put(std::string("a\0b", 3));
  w.put(std::vector<double>{1.0, 2.5});
  ByteReader r(w.bytes());
  EXPECT_EQ(r.real(), -1.0 / 3.0);  // bit for bit
  EXPECT_TRUE(std::isnan(r.real()));
  EXPECT_TRUE(r.flag());
  EXPECT_EQ(r.text(), std::string("a\0b", 3));
  EXPECT_EQ(r.reals(), (std::vector<double>{1.0, 2.5}));
  EXPECT_TRUE(r.done());
  EXPECT_THROW(r.real(), std::logic_error);
}

TEST(ProcessPool, ResultsComeBackInTaskOrderFromSeparateProcesses) {
  for (int workers : {1, 3, 20}) {
    const auto results = runInProcesses(9, workers, [](int task, const TaskProgress&) { return encodeSquare(task); });
    ASSERT_EQ(results.size(), 9u);
    std::set<std::int64_t> pids;
    for (int k = 0; k < 9; ++k) {
      ASSERT_EQ(results[k].status, ProcessTaskResult::Status::Done) << results[k].message;
      ByteReader r(results[k].bytes);
      EXPECT_EQ(r.integer(), k);
      EXPECT_EQ(r.real(), std::sqrt(static_cast<double>(k)));
      EXPECT_EQ(r.text(), "task " + std::to_string(k));
      EXPECT_EQ(r.reals().size(), static_cast<std::size_t>(k));
      pids.insert(r.integer());
      EXPECT_TRUE(r.done());
    }
    EXPECT_EQ(pids.size(), 9u);  // one child per task
    EXPECT_EQ(pids.count(::getpid()), 0u);
  }
}

TEST(ProcessPool, LargeResultsArriveWhole) {
  const auto results = runInProcesses(
      2, 2, [](int task, const TaskProgress&) { return std::string(3'000'000 + task, static_cast<char>('a' + task)); });
  EXPECT_EQ(results[0].bytes, std::string(3'000'000, 'a'));
  EXPECT_EQ(results[1].bytes, std::string(3'000'001, 'b'));
}

TEST(ProcessPool, EachFailureStaysWithItsTask) {
  const auto results = runInProcesses(4, 2, [](int task, const TaskProgress&) -> std::string {
    if (task == 1) throw InputError("bad field /x: got 3, expected 1..2");
    if (task == 2) throw std::runtime_error("solver blew up");
    if (task == 3) std::abort();
    return "fine";
  });
  EXPECT_EQ(results[0].status, ProcessTaskResult::Status::Done);
  EXPECT_EQ(results[0].bytes, "fine");
  EXPECT_EQ(results[1].status, ProcessTaskResult::Status::InputError);
  EXPECT_EQ(results[1].message, "bad field /x: got 3, expected 1..2");
  EXPECT_EQ(results[2].status, ProcessTaskResult::Status::Failed);
  EXPECT_EQ(results[2].message, "solver blew up");
  EXPECT_EQ(results[3].status, ProcessTaskResult::Status::Failed);
  EXPECT_NE(results[3].message.find("signal 6"), std::string::npos) << results[3].message;
}

TEST(ProcessPool, ProgressComesFromTheChildren) {
  std::vector<double> last(3, -1.0);
  runInProcesses(
      3, 2,
      [](int, const TaskProgress& progress) {
        for (int i = 0; i <= 10; ++i) progress(i / 10.0);
        return std::string();
      },
      [&](int task, double f) {
        EXPECT_GE(f, last[task]);
        last[task] = f;
      });
  EXPECT_EQ(last, (std::vector<double>{1.0, 1.0, 1.0}));
}

TEST(ProcessPool, ACancelKillsTheRunningTasksAndStartsNoMore) {
  std::atomic<bool> cancel{false};
  // Task 0 finishes at once and cancels; task 1 would never end.
  const auto results = runInProcesses(
      5, 2,
      [](int task, const TaskProgress& progress) -> std::string {
        if (task == 0) {
          progress(1.0);
          return "done";
        }
        for (;;) ::pause();
      },
      [&](int task, double) {
        if (task == 0) cancel = true;
      },
      &cancel);
  // Task 0 may be killed before its result is read: either is right.
  EXPECT_NE(results[0].status, ProcessTaskResult::Status::Failed);
  for (int k = 1; k < 5; ++k) EXPECT_EQ(results[k].status, ProcessTaskResult::Status::NotRun) << k;
}

// The queue form: a finished task may queue more, which start while the
// others still run; ids come back with their results.
TEST(ProcessPool, AQueueTakesTasksFoundAsResultsComeIn) {
  std::deque<int> queue{1, 2, 3};
  std::map<int, std::string> finished;
  runProcessQueue(
      2,
      [&]() -> std::optional<QueuedTask> {
        if (queue.empty()) return std::nullopt;
        const int id = queue.front();
        queue.pop_front();
        return QueuedTask{id, [id](const TaskProgress&) { return "result " + std::to_string(id); }};
      },
      [&](int id, ProcessTaskResult r) {
        ASSERT_EQ(r.status, ProcessTaskResult::Status::Done);
        finished[id] = r.bytes;
        if (id < 10) queue.push_front(id * 10);  // each first-round task queues a follow-up
      });
  ASSERT_EQ(finished.size(), 6u);
  for (int id : {1, 2, 3, 10, 20, 30}) EXPECT_EQ(finished[id], "result " + std::to_string(id));
}

// A run's folder lock (flock) lasts while any process holds its descriptor:
// a child that kept it would block the next run after a killed one. The
// children hold none of the parent's files.
TEST(ProcessPool, ChildrenHoldNoneOfTheParentsFiles) {
  test::TempDir dir;
  const FolderLock lock(dir.path(), "test", "--out");
  std::vector<int> open_in_parent;
  for (int fd = 3; fd < 64; ++fd)
    if (::fcntl(fd, F_GETFD) != -1) open_in_parent.push_back(fd);
  ASSERT_FALSE(open_in_parent.empty());  // the lock at least
  const auto results = runInProcesses(2, 2, [&](int, const TaskProgress&) {
    ByteWriter w;
    int still_open = 0;
    for (int fd : open_in_parent) still_open += ::fcntl(fd, F_GETFD) != -1;
    w.put(still_open);
    return w.bytes();
  });
  for (const ProcessTaskResult& r : results) {
    ASSERT_EQ(r.status, ProcessTaskResult::Status::Done) << r.message;
    ByteReader reader(r.bytes);
    EXPECT_EQ(reader.integer(), 0);  // its own result pipe is not among the parent's files
  }
}

TEST(ProcessPool, AvailableCoresIsAtLeastOne) {
  EXPECT_GE(availableCores(), 1);
}

}  // namespace
}  // namespace stewart
