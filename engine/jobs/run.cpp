#include "engine/jobs/run.hpp"

#include <chrono>
#include <ctime>
#include <map>
#include <new>

#include "engine/core/error.hpp"
#include "engine/core/out_of_memory.hpp"
#include "engine/jobs/kinematic_jobs.hpp"
#include "engine/jobs/optimize_job.hpp"
#include "engine/jobs/simulation_jobs.hpp"

namespace stewart {

namespace {

std::map<std::string, JobRunner>& jobRunners() {
  static std::map<std::string, JobRunner> runners;
  return runners;
}

}  // namespace

void registerJobRunner(const std::string& kind, JobRunner runner) {
  jobRunners()[kind] = std::move(runner);
}

JobOutcome runJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                  const ProgressFn& progress) {
  JobOutcome outcome;
  outcome.name = job.name;
  outcome.kind = job.kind;
  const auto start = std::chrono::steady_clock::now();
  const JobContext context{project, job, out_dir, progress};
  try {
    if (const auto* ik = std::get_if<IkJobSpec>(&job.spec)) {
      runIkJob(context, *ik, outcome);
    } else if (const auto* ws = std::get_if<WorkspaceJobSpec>(&job.spec)) {
      runWorkspaceJob(context, *ws, outcome);
    } else if (const auto* envelope = std::get_if<EnvelopeJobSpec>(&job.spec)) {
      runEnvelopeJob(context, *envelope, outcome);
    } else if (const auto* trajectory = std::get_if<TrajectoryJobSpec>(&job.spec)) {
      runTrajectoryJob(context, *trajectory, outcome);
    } else if (const auto* simulate = std::get_if<SimulateJobSpec>(&job.spec)) {
      runSimulateJob(context, *simulate, outcome);
    } else if (const auto* study = std::get_if<LiftStudyJobSpec>(&job.spec)) {
      runLiftStudyJob(context, *study, outcome);
    } else if (const auto* tune = std::get_if<TuneJobSpec>(&job.spec)) {
      runTuneJob(context, *tune, outcome);
    } else if (const auto* optimize = std::get_if<OptimizeJobSpec>(&job.spec)) {
      runOptimizeJob(context, *optimize, outcome);
    } else if (const auto runner = jobRunners().find(job.kind); runner != jobRunners().end()) {
      runner->second(project, job, out_dir, progress, outcome);
    } else {
      throw InputError("job '" + job.name + "': kind '" + job.kind + "' cannot be run by this program");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    outcome.status = "failed";
    outcome.message = "error: " + outOfMemoryMessage("job '" + job.name + "'");
  } catch (const std::exception& e) {
    // A solver bug or resource failure: report it as this job's failure so the
    // other jobs of the run still produce their results.
    outcome.status = "failed";
    outcome.message = std::string("error: ") + e.what();
  }
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::vector<const JobSpec*> selectJobs(const Project& project, const std::vector<std::string>& names) {
  std::vector<const JobSpec*> selected;
  for (const std::string& name : names) {
    bool found = false;
    for (const JobSpec& job : project.jobs) found = found || job.name == name;
    if (!found) {
      std::string list;
      for (const JobSpec& job : project.jobs) list += (list.empty() ? "" : ", ") + job.name;
      throw InputError("project '" + project.path.string() + "' has no job '" + name +
                       "'; its jobs are: " + (list.empty() ? "(none)" : list));
    }
  }
  for (const JobSpec& job : project.jobs) {
    bool wanted = names.empty();
    for (const std::string& name : names) wanted = wanted || job.name == name;
    if (wanted) selected.push_back(&job);
  }
  return selected;
}

std::string fileStemForJob(const std::string& job_name) {
  std::string stem = job_name;
  for (char& c : stem) {
    const bool safe =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!safe) c = '_';
  }
  if (stem.empty() || stem[0] == '.') stem.insert(stem.begin(), '_');
  return stem;
}

bool ProjectRun::ok() const {
  for (const JobOutcome& job : jobs)
    if (!job.ok()) return false;
  return true;
}

std::string ProjectRun::status() const {
  if (!finished) return "running";
  return ok() ? "ok" : "failed";
}

nlohmann::json outcomeToJson(const JobOutcome& o) {
  nlohmann::json entry{{"name", o.name},
                       {"kind", o.kind},
                       {"status", o.status},
                       {"message", o.message},
                       {"wall_time_s", o.wall_time_s},
                       {"metrics", o.metrics},
                       {"units", o.units},
                       {"files", o.files}};
  if (!o.tables.is_null()) entry["tables"] = o.tables;
  return entry;
}

namespace {

// The planned jobs that have not finished: the first is running, the others wait.
nlohmann::json unfinishedJobs(const ProjectRun& run) {
  nlohmann::json list = nlohmann::json::array();
  for (const PlannedJob& planned : run.planned) {
    bool done = false;
    for (const JobOutcome& o : run.jobs) done = done || o.name == planned.name;
    if (done) continue;
    list.push_back({{"name", planned.name},
                    {"kind", planned.kind},
                    {"status", list.empty() ? "running" : "pending"},
                    {"planned_files", planned.files}});
  }
  return list;
}

}  // namespace

nlohmann::json resultsDocument(const ProjectRun& run) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const JobOutcome& o : run.jobs) jobs.push_back(outcomeToJson(o));
  if (!run.finished)
    for (nlohmann::json& unfinished : unfinishedJobs(run)) jobs.push_back(std::move(unfinished));
  nlohmann::json stale = nlohmann::json::array();
  for (const StaleFile& f : run.stale_files)
    stale.push_back({{"file", f.file}, {"job", f.job}, {"run_started_utc", f.run_started_utc}});
  nlohmann::json doc;
  doc["project"] = run.project_name;
  doc["project_file"] = run.project_file.string();
  doc["software"] = softwareInfo();
  doc["started_utc"] = run.started_utc;
  if (run.finished && !run.finished_utc.empty()) doc["finished_utc"] = run.finished_utc;
  if (run.pid > 0) doc["pid"] = run.pid;
  doc["overrides"] = run.overrides;
  doc["status"] = run.status();
  doc["jobs"] = jobs;
  doc["stale_files"] = stale;
  if (!run.previous_run.is_null()) doc["previous_run"] = run.previous_run;
  return doc;
}

nlohmann::json softwareInfo() {
  return nlohmann::json{{"name", "stewart"}, {"version", STEWART_VERSION}};
}

std::string utcTimestampNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

void writeJsonFileAtomically(const nlohmann::json& document, const std::filesystem::path& path) {
  writeTextFileAtomically(document.dump(2) + "\n", path);
}

}  // namespace stewart
