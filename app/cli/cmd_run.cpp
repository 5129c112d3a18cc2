// `stewart run PROJECT... --out DIR`: run the projects' jobs and write
// results.json plus each job's files. One project writes into DIR; several
// write DIR/<project-file-stem>/ each and an index DIR/results.json.

#include <fmt/format.h>

#include <memory>
#include <set>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report_markdown.hpp"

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

void writeResults(const ProjectRun& run, const fs::path& out_dir) {
  writeJsonFileAtomically(resultsDocument(run), out_dir / "results.json");
  writeTextFileAtomically(runReportMarkdown(run), out_dir / "report.md");
}

ProjectRun runProject(const PlannedProject& p, const RunOptions& o, int& counter, int total) {
  ProjectRun run;
  run.project_name = p.project.name;
  run.project_file = fs::absolute(p.project.path).lexically_normal();
  run.started_utc = utcTimestampNow();
  run.overrides = o.overrides;
  for (const JobSpec* job : p.jobs) {
    ++counter;
    const std::string label = fmt::format("[{}/{}] {} '{}'", counter, total, job->kind, job->name);
    ProgressLine line(label);
    JobOutcome outcome;
    try {
      outcome = runJob(p.project, *job, p.out_dir, [&line](const std::string&, double f) { line.update(f); });
    } catch (const InputError& e) {
      // Bad input found while running (a malformed recording): keep what the
      // earlier jobs produced in results.json, then stop with exit code 2.
      line.finish();
      outcome.name = job->name;
      outcome.kind = job->kind;
      outcome.status = "failed";
      outcome.message = std::string("bad input: ") + e.what();
      run.jobs.push_back(outcome);
      writeResults(run, p.out_dir);
      throw;
    }
    line.finish();
    if (o.figures) drawJobFigures(outcome, p.out_dir);
    const std::string prefix = p.folder.empty() ? "" : p.folder + ": ";
    fmt::print(stderr, "[{}/{}] {}{} '{}' {} {:.3f} s{}\n", counter, total, prefix, job->kind, job->name,
               outcome.status, outcome.wall_time_s, outcome.message.empty() ? "" : " -- " + outcome.message);
    run.jobs.push_back(outcome);
  }
  writeResults(run, p.out_dir);
  return run;
}

nlohmann::json indexDocument(const std::vector<PlannedProject>& planned, const std::vector<ProjectRun>& runs,
                             const RunOptions& o, const std::string& started) {
  nlohmann::json list = nlohmann::json::array();
  bool ok = true;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    int failed = 0;
    for (const JobOutcome& j : runs[k].jobs) failed += j.ok() ? 0 : 1;
    ok = ok && failed == 0;
    list.push_back({{"project", runs[k].project_name},
                    {"project_file", runs[k].project_file.string()},
                    {"folder", planned[k].folder},
                    {"results", planned[k].folder + "/results.json"},
                    {"status", failed == 0 ? "ok" : "failed"},
                    {"job_count", runs[k].jobs.size()},
                    {"failed_jobs", failed}});
  }
  return {{"software", softwareInfo()},
          {"started_utc", started},
          {"overrides", o.overrides},
          {"status", ok ? "ok" : "failed"},
          {"projects", list}};
}

int runRun(const RunOptions& o) {
  const std::string started = utcTimestampNow();
  const std::vector<PlannedProject> planned = plan(o);
  int total = 0;
  for (const PlannedProject& p : planned) total += static_cast<int>(p.jobs.size());
  for (const PlannedProject& p : planned) makeDirectory(p.out_dir);
  std::vector<ProjectRun> runs;
  int counter = 0;
  int failed = 0;
  for (const PlannedProject& p : planned) {
    runs.push_back(runProject(p, o, counter, total));
    for (const JobOutcome& j : runs.back().jobs) failed += j.ok() ? 0 : 1;
  }
  const fs::path results = fs::path(o.out) / "results.json";
  if (planned.size() > 1) writeJsonFileAtomically(indexDocument(planned, runs, o, started), results);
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
      "MP4 files; several -> DIR/<project-stem>/... and an "
      "index DIR/results.json.\nExit codes: 0 all jobs ok, 1 a job failed, 2 bad usage or bad input.");
  return {app, [options] { return runRun(*options); }};
}

}  // namespace stewart::cli
