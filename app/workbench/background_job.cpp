#include "app/workbench/background_job.hpp"

#include <chrono>

#include "app/workbench/app_state.hpp"

namespace stewart::workbench {

void JobControl::setStatus(std::string text) {
  std::lock_guard lock(mutex_);
  status_ = std::move(text);
}

struct BackgroundJobs::Job {
  int id = 0;
  std::string name;
  JobControl control;
  std::thread thread;
  std::atomic<bool> done{false};
  JobFinish finish;
  std::string error;
  int generation = 0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

BackgroundJobs::~BackgroundJobs() {
  cancelAll();
  waitAll();
}

int BackgroundJobs::start(const std::string& name, JobWork work) {
  auto job = std::make_shared<Job>();
  job->name = name;
  {
    std::lock_guard lock(mutex_);
    job->id = next_id_++;
    job->generation = generation_;
    jobs_.push_back(job);
  }
  Job* raw = job.get();
  job->thread = std::thread([raw, work = std::move(work)] {
    try {
      raw->finish = work(raw->control);
    } catch (const std::exception& e) {
      raw->error = e.what();
    } catch (...) {
      raw->error = "unknown error";
    }
    raw->done.store(true);
  });
  return job->id;
}

void BackgroundJobs::cancel(int id) {
  std::lock_guard lock(mutex_);
  for (auto& job : jobs_)
    if (job->id == id) job->control.cancel_.store(true);
}

void BackgroundJobs::cancelAll() {
  std::lock_guard lock(mutex_);
  for (auto& job : jobs_) job->control.cancel_.store(true);
}

std::vector<JobInfo> BackgroundJobs::running() const {
  std::lock_guard lock(mutex_);
  std::vector<JobInfo> out;
  for (const auto& job : jobs_) {
    JobInfo info{job->id, job->name, job->control.progress_.load(), {}, job->control.cancel_.load(), job->done.load()};
    {
      std::lock_guard status_lock(job->control.mutex_);
      info.status = job->control.status_;
    }
    out.push_back(std::move(info));
  }
  return out;
}

bool BackgroundJobs::isRunning(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const auto& job : jobs_)
    if (job->name == name) return true;
  return false;
}

bool BackgroundJobs::anyRunning() const {
  std::lock_guard lock(mutex_);
  return !jobs_.empty();
}

int BackgroundJobs::poll(AppState& state) {
  std::vector<std::shared_ptr<Job>> finished;
  {
    std::lock_guard lock(mutex_);
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      if ((*it)->done.load()) {
        finished.push_back(*it);
        it = jobs_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& job : finished) {
    if (job->thread.joinable()) job->thread.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job->started).count();
    if (job->generation != generation_) {
      state.log.info(job->name + ": result dropped (another project was opened meanwhile)");
      continue;
    }
    if (!job->error.empty()) {
      state.log.error(job->name + ": " + job->error);
      continue;
    }
    try {
      if (job->finish) job->finish(state);
      state.log.info(job->name + ": finished in " + std::to_string(seconds).substr(0, 5) + " s" +
                     (job->control.cancel_.load() ? " (cancelled)" : ""));
    } catch (const std::exception& e) {
      state.log.error(job->name + ": " + e.what());
    }
  }
  return static_cast<int>(finished.size());
}

void BackgroundJobs::startNewGeneration() {
  cancelAll();
  std::lock_guard lock(mutex_);
  ++generation_;
}

void BackgroundJobs::waitAll() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::lock_guard lock(mutex_);
      for (auto& j : jobs_)
        if (j->thread.joinable()) {
          job = j;
          break;
        }
    }
    if (!job) return;
    job->thread.join();
  }
}

}  // namespace stewart::workbench
