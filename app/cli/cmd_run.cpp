// `stewart run PROJECT... --out DIR`: run the projects' jobs and write
// results.json plus each job's files. One project writes into DIR; several
// write DIR/<project-file-stem>/ each and an index DIR/results.json.

#include <fmt/format.h>
#include <unistd.h>

#include <memory>
#include <optional>
#include <set>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/core/folder_lock.hpp"
#include "engine/jobs/job_outputs.hpp"
#include "engine/jobs/run_record.hpp"

namespace stewart::cli {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::vector<std::string> projects;
  std::string out;
  std::vector<std::string> overrides;
  std::vector<std::string> jobs;
  bool figures = true;
};

struct PlannedProject {
  Project project;
  std::vector<const JobSpec*> jobs;
  fs::path out_dir;
  std::string folder;  // relative to --out ("" for a single project)
};

// With several projects a job name only has to exist in one of them; a project
// without it simply skips it. With one project every name must exist.
void checkJobNames(const std::vector<Project>& projects, const std::vector<std::string>& names) {
  if (projects.size() == 1) {
    selectJobs(projects[0], names);
    return;
  }
  for (const std::string& name : names) {
    bool found = false;
    std::string listing;
    for (const Project& p : projects) {
      std::string list;
      for (const JobSpec& j : p.jobs) {
        found = found || j.name == name;
        list += (list.empty() ? "" : ", ") + j.name;
      }
      listing += fmt::format("; {}: {}", p.path.string(), list.empty() ? "(none)" : list);
    }
    if (!found) throw InputError(fmt::format("--jobs: no project has a job '{}'{}", name, listing));
  }
}

std::vector<const JobSpec*> jobsOf(const Project& project, const std::vector<std::string>& names) {
  std::vector<std::string> present;
  for (const std::string& name : names)
    for (const JobSpec& j : project.jobs)
      if (j.name == name) present.push_back(name);
  if (!names.empty() && present.empty()) return {};
  return selectJobs(project, present);
}

// Folder names from the project file stems, made unique with "-2", "-3", ...
std::vector<std::string> folderNames(const std::vector<Project>& projects) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (const Project& p : projects) {
    const std::string stem = fileStemForJob(p.path.stem().string());
    std::string name = stem;
    for (int k = 2; used.count(name); ++k) name = fmt::format("{}-{}", stem, k);
    used.insert(name);
    names.push_back(name);
  }
  return names;
}

void makeDirectory(const fs::path& dir) {
  checkOutputFolder(dir, "--out");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(
        fmt::format("--out: cannot create folder '{}': {}", dir.string(), ec ? ec.message() : "not a directory"));
}

std::vector<PlannedProject> plan(const RunOptions& o) {
  std::vector<Project> projects;
  for (const std::string& file : o.projects) projects.push_back(loadProjectChecked(file, o.overrides));
  checkJobNames(projects, o.jobs);
  const bool several = projects.size() > 1;
  const std::vector<std::string> folders = folderNames(projects);
  std::vector<PlannedProject> planned;
  for (std::size_t k = 0; k < projects.size(); ++k) {
    PlannedProject p{std::move(projects[k]), {}, fs::path(o.out), ""};
    p.jobs = jobsOf(p.project, o.jobs);
    if (several) {
      p.folder = folders[k];
      p.out_dir /= p.folder;
    }
    planned.push_back(std::move(p));
  }
  return planned;
}

ProjectRun newRun(const PlannedProject& p, const RunOptions& o, const std::string& started) {
  ProjectRun run;
  run.project_name = p.project.name;
  run.project_file = fs::absolute(p.project.path).lexically_normal();
  run.started_utc = started;
  run.overrides = o.overrides;
  for (const JobSpec* job : p.jobs)
    run.planned.push_back({job->name, job->kind, plannedOutputFiles(*job, p.project.model, p.project.trajectories)});
  return run;
}

void printNote(const std::string& note) {
  if (!note.empty()) fmt::print(stderr, "{}\n", note);
}

ProjectRun runProject(const PlannedProject& p, const RunOptions& o, const std::string& started, int& counter,
                      int total) {
  RunRecorder recorder(p.out_dir, newRun(p, o, started));
  printNote(interruptedNote(recorder.earlier(), p.out_dir));
  for (const JobSpec* job : p.jobs) {
    ++counter;
    const std::string label = fmt::format("[{}/{}] {} '{}'", counter, total, job->kind, job->name);
    ProgressLine line(label);
    // Bad input found while running (a malformed recording) keeps what the
    // earlier jobs produced in results.json, then stops the run with exit code 2.
    JobOutcome outcome = runRecordedJob(p.project, *job, p.out_dir, recorder, line);
    line.finish();
    if (o.figures) drawJobFigures(outcome, p.out_dir);
    const std::string prefix = p.folder.empty() ? "" : p.folder + ": ";
    fmt::print(stderr, "[{}/{}] {}{} '{}' {} {:.3f} s{}\n", counter, total, prefix, job->kind, job->name,
               outcome.status, outcome.wall_time_s, outcome.message.empty() ? "" : " -- " + outcome.message);
    recorder.jobFinished(outcome);
  }
  recorder.finish();
  printNote(staleNote(recorder.run().stale_files, p.out_dir / "results.json"));
  return recorder.run();
}

// DIR/results.json of several projects, rewritten as they finish: status
// "running" until the last one has, like a project's results.json.
class IndexRecorder {
 public:
  IndexRecorder(const std::vector<PlannedProject>& planned, const RunOptions& o, std::string started)
      : planned_(planned), options_(o), started_(std::move(started)), file_(fs::path(o.out) / "results.json") {
    earlier_ = readEarlierRun(file_);
    printNote(interruptedNote(earlier_, o.out));
    write(false);
  }
  void projectFinished(ProjectRun run) {
    runs_.push_back(std::move(run));
    write(false);
  }
  void finish() {
    write(true);
    printNote(staleNote(stale_, file_));
  }

 private:
  void write(bool finished) {
    nlohmann::json list = nlohmann::json::array();
    bool ok = true;
    std::vector<std::string> folders;
    for (std::size_t k = 0; k < planned_.size(); ++k) {
      folders.push_back(planned_[k].folder);
      nlohmann::json entry{{"project", planned_[k].project.name},
                           {"project_file", fs::absolute(planned_[k].project.path).lexically_normal().string()},
                           {"folder", planned_[k].folder},
                           {"results", planned_[k].folder + "/results.json"}};
      if (k < runs_.size()) {
        int failed = 0;
        for (const JobOutcome& j : runs_[k].jobs) failed += j.ok() ? 0 : 1;
        ok = ok && failed == 0;
        entry["status"] = failed == 0 ? "ok" : "failed";
        entry["job_count"] = runs_[k].jobs.size();
        entry["failed_jobs"] = failed;
      } else {
        // Unfinished at the end: bad input stopped the run in the current project.
        const bool current = k == runs_.size();
        entry["status"] = finished ? (current ? "failed" : "not run") : (current ? "running" : "pending");
        ok = ok && !finished;
      }
      list.push_back(std::move(entry));
    }
    stale_ = staleFiles(earlier_, folders, options_.out);
    nlohmann::json stale = nlohmann::json::array();
    for (const StaleFile& f : stale_)
      stale.push_back({{"file", f.file}, {"job", f.job}, {"run_started_utc", f.run_started_utc}});
    nlohmann::json doc{{"software", softwareInfo()},
                       {"started_utc", started_},
                       {"pid", static_cast<long>(::getpid())},
                       {"overrides", options_.overrides},
                       {"status", !finished ? "running"
                                  : ok      ? "ok"
                                            : "failed"},
                       {"projects", list},
                       {"stale_files", stale}};
    if (finished) doc["finished_utc"] = utcTimestampNow();
    if (const nlohmann::json previous = previousRunJson(earlier_); !previous.is_null()) doc["previous_run"] = previous;
    writeJsonFileAtomically(doc, file_);
  }

  const std::vector<PlannedProject>& planned_;
  const RunOptions& options_;
  std::string started_;
  fs::path file_;
  EarlierRun earlier_;
  std::vector<ProjectRun> runs_;
  std::vector<StaleFile> stale_;
};

// One lock per folder written: --out, and each project's folder inside it
// (which a single-project run may name as its own --out).
std::vector<std::unique_ptr<FolderLock>> lockFolders(const std::vector<PlannedProject>& planned, const RunOptions& o,
                                                     const std::string& started) {
  const std::string owner = folderLockOwner("stewart run", started);
  std::vector<std::unique_ptr<FolderLock>> locks;
  locks.push_back(std::make_unique<FolderLock>(o.out, owner, "--out"));
  if (planned.size() > 1)
    for (const PlannedProject& p : planned) locks.push_back(std::make_unique<FolderLock>(p.out_dir, owner, "--out"));
  return locks;
}

int runRun(const RunOptions& o) {
  const std::string started = utcTimestampNow();
  const std::vector<PlannedProject> planned = plan(o);
  int total = 0;
  for (const PlannedProject& p : planned) total += static_cast<int>(p.jobs.size());
  makeDirectory(o.out);
  for (const PlannedProject& p : planned) makeDirectory(p.out_dir);
  const auto locks = lockFolders(planned, o, started);
  std::optional<IndexRecorder> index;
  if (planned.size() > 1) index.emplace(planned, o, started);
  int counter = 0;
  int failed = 0;
  for (const PlannedProject& p : planned) {
    ProjectRun run;
    try {
      run = runProject(p, o, started, counter, total);
    } catch (const InputError&) {
      if (index) index->finish();
      throw;
    }
    for (const JobOutcome& j : run.jobs) failed += j.ok() ? 0 : 1;
    if (index) index->projectFinished(std::move(run));
  }
  if (index) index->finish();
  const fs::path results = fs::path(o.out) / "results.json";
  fmt::print(stderr, "wrote {} ({} job{}, {} failed)\n", results.string(), total, total == 1 ? "" : "s", failed);
  return failed > 0 ? kExitFailed : kExitOk;
}

}  // namespace

Command addRunCommand(CLI::App& root) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* app = root.add_subcommand("run", "Run the jobs of project files and write results.json plus CSV files");
  app->add_option("projects", options->projects, "Project files (.json)")->required()->type_name("PROJECT");
  app->add_option("--out", options->out, "Output folder (created if needed)")->required()->type_name("DIR");
  app->add_option("--jobs", options->jobs, "Run only these jobs (comma-separated names); default: all")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("NAME,...");
  app->add_flag("--figures,!--no-figures", options->figures,
                "Draw the jobs' charts (actuator positions, rates, platform motion) to PNG files (default on)");
  addOverrideOption(*app, options->overrides);
  app->footer(
      "Layout: one project -> DIR/results.json, DIR/report.md (Markdown with the figures) and the jobs' CSV, PNG and "
      "MP4 files; several -> DIR/<project-stem>/... and an index DIR/results.json. results.json says \"running\" "
      "until the run ends; files of an earlier run that this one does not write are listed as stale_files. While it "
      "runs, DIR is locked (DIR/.stewart-run.lock): a second run into it exits 2 at once.\nExit codes: 0 all jobs "
      "ok, 1 a job failed, 2 bad usage or bad input (also: DIR in use by another run).");
  return {app, [options] { return runRun(*options); }};
}

}  // namespace stewart::cli
