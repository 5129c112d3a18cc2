#pragma once
// Long work off the GUI thread: a simulation, an optimisation or a render runs
// on a thread of its own with a progress fraction, a status line and a cancel
// flag; the GUI polls it once per frame and applies its result on the GUI
// thread (finish callbacks never run on the worker).
//
//   jobs.start("simulate heave", [=](JobControl& c) { ...c.setProgress(0.5)...; return [=](AppState& s){...}; });

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace stewart::workbench {

struct AppState;

// What the worker sees: report progress, read the cancel flag.
class JobControl {
 public:
  void setProgress(double fraction) { progress_.store(fraction); }
  void setStatus(std::string text);
  bool cancelled() const { return cancel_.load(); }
  const std::atomic<bool>* cancelFlag() const { return &cancel_; }

 private:
  friend class BackgroundJobs;
  std::atomic<double> progress_{0.0};
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::string status_;
};

// Applied on the GUI thread when the job ends (null: nothing to apply).
using JobFinish = std::function<void(AppState&)>;
// The work itself. An exception becomes an error in the log; the finish
// function it returns is applied otherwise.
using JobWork = std::function<JobFinish(JobControl&)>;

struct JobInfo {
  int id = 0;
  std::string name;
  double progress = 0.0;
  std::string status;
  bool cancel_requested = false;
  bool finished = false;  // the work has returned; poll() applies its result
};

class BackgroundJobs {
 public:
  BackgroundJobs() = default;
  ~BackgroundJobs();  // cancels and joins every job
  BackgroundJobs(const BackgroundJobs&) = delete;
  BackgroundJobs& operator=(const BackgroundJobs&) = delete;

  // Starts `work` on a new thread; returns its id.
  int start(const std::string& name, JobWork work);
  void cancel(int id);
  void cancelAll();
  // The running jobs (and finished ones poll() has not applied yet), for the
  // status bar, the panels and the script player's waits.
  std::vector<JobInfo> running() const;
  bool isRunning(const std::string& name) const;
  bool anyRunning() const;
  // Joins finished jobs and applies their results (or logs their errors) on
  // the calling (GUI) thread. Returns how many finished.
  int poll(AppState& state);
  // Blocks until every job has finished (tests, quitting).
  void waitAll();
  // Another document was opened: cancels every running job, and drops their
  // results when they end (they belong to the old document).
  void startNewGeneration();

 private:
  struct Job;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Job>> jobs_;
  int next_id_ = 1;
  int generation_ = 0;
};

}  // namespace stewart::workbench
