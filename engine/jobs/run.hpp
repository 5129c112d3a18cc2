#pragma once
// The job runner: runs one job of a project, writes its files and returns an
// outcome with flat metrics. GUI-independent: the CLI and the GUI run this code.
//
// A job never throws for a failed solve: it returns status "failed" and says
// why ("failed" = the job could not produce its result: an empty workspace, a
// solver error). A job whose optional input file is absent (a trajectory with
// "if_missing": "skip") is "skipped" and does not fail the run. An IK job is a report: poses outside the limits are
// counted in its metrics (all_within_limits) and named in its message, and it stays "ok". Only bad input (an output
// file that cannot be written or would overwrite an input, times that do not increase, ...) throws InputError.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/jobs/job_spec.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/project/project.hpp"

namespace stewart {

struct JobOutcome {
  std::string name;
  std::string kind;
  std::string status = "ok";  // "ok" | "skipped" (an optional input is absent) | "failed"
  std::string message;        // one line: what was found, or why it failed
  double wall_time_s = 0.0;
  nlohmann::json metrics = nlohmann::json::object();  // flat; dimensional keys end in a unit suffix
  nlohmann::json units = nlohmann::json::object();    // metric key -> unit ("m/s", "rad^2", ...)
  std::vector<std::string> files;                     // written files, relative to the output folder
  // Charts the job produced, to be drawn as PNG files of these names in the
  // output folder by a program that has a renderer (stewart run does; the
  // names are added to `files` once written).
  std::vector<Figure> figures;
  // Structured results that do not fit flat metrics (the lift study's tables
  // laid out like paper 002's); written to results.json as "tables" when set.
  nlohmann::json tables;

  bool ok() const { return status != "failed"; }  // a skipped job does not fail the run
};

// Called with fractions in [0, 1] while a job runs (from the job's thread).
using ProgressFn = std::function<void(const std::string& job, double fraction)>;

// Runs a job of a kind the engine cannot run itself (it has no renderer):
// fills the outcome's status, message, metrics and files; throws InputError for
// bad input, like the engine's own kinds.
using JobRunner = std::function<void(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                                     const ProgressFn& progress, JobOutcome& outcome)>;

// Registers the runner of a job kind ("render", by the app at start-up). A
// later registration of the same kind replaces the earlier one.
void registerJobRunner(const std::string& kind, JobRunner runner);

// Runs one job and writes its files into out_dir (which must exist). A kind
// with no runner (a render job in a program without the renderer) is an
// InputError naming the job and the kind.
JobOutcome runJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                  const ProgressFn& progress = {});

// The jobs named in `names`, in project order (all jobs if `names` is empty).
// Throws InputError for a name the project does not have, listing its jobs.
std::vector<const JobSpec*> selectJobs(const Project& project, const std::vector<std::string>& names);

// File name stem for a job's outputs: the job name with characters outside
// [A-Za-z0-9._-] replaced by '_'.
std::string fileStemForJob(const std::string& job_name);

// Everything results.json records about one project's run.
struct ProjectRun {
  std::string project_name;
  std::filesystem::path project_file;
  std::string started_utc;
  std::vector<std::string> overrides;
  std::vector<JobOutcome> jobs;

  bool ok() const;
};

// results.json of one project: {project, project_file, software, started_utc,
// overrides, status, jobs: [{name, kind, status, message, wall_time_s, metrics, units, files}]}.
nlohmann::json resultsDocument(const ProjectRun& run);

// One job's entry in results.json.
nlohmann::json outcomeToJson(const JobOutcome& outcome);

// {"name": "stewart", "version": STEWART_VERSION}.
nlohmann::json softwareInfo();

// The current time as ISO 8601 UTC, e.g. "2024-05-01T12:34:56Z".
std::string utcTimestampNow();

// Writes JSON (indent 2, trailing newline) through a temporary file and a
// rename, so a reader never sees half a file. Throws InputError on failure.
void writeJsonFileAtomically(const nlohmann::json& document, const std::filesystem::path& path);

// The same for any text (report.md).
void writeTextFileAtomically(const std::string& text, const std::filesystem::path& path);

}  // namespace stewart
