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

#include "engine/core/output_file.hpp"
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

// A job a run will run, with every file it may write (plannedOutputFiles).
struct PlannedJob {
  std::string name;
  std::string kind;
  std::vector<std::string> files;
};

// A file in a results folder that an earlier run wrote (or was writing) and
// that this run has not written: listed, never deleted.
struct StaleFile {
  std::string file;             // relative to the results folder
  std::string job;              // the earlier job that wrote or planned it ("" if unknown)
  std::string run_started_utc;  // when that earlier run started
};

// Everything results.json records about one project's run.
struct ProjectRun {
  std::string project_name;
  std::filesystem::path project_file;
  std::string started_utc;
  std::vector<std::string> overrides;
  std::vector<JobOutcome> jobs;  // finished jobs, in order
  // While the run goes on (finished false), results.json says "running" and
  // lists the planned jobs not in `jobs` as "running" (the first) or "pending".
  std::vector<PlannedJob> planned;
  bool finished = true;
  std::string finished_utc;
  long pid = 0;  // the process writing it (0: not recorded)
  std::vector<StaleFile> stale_files;
  // {started_utc, status} of the results.json this run replaced; status
  // "interrupted" when that run never finished. Null if there was none.
  nlohmann::json previous_run;

  bool ok() const;
  std::string status() const;  // "running", "ok" or "failed"
};

// results.json of one project: {project, project_file, software, started_utc,
// finished_utc, pid, overrides, status, jobs: [{name, kind, status, message,
// wall_time_s, metrics, units, files} or, not finished yet, {name, kind,
// status: "running"|"pending", planned_files}], stale_files: [{file, job,
// run_started_utc}], previous_run}.
nlohmann::json resultsDocument(const ProjectRun& run);

// One job's entry in results.json.
nlohmann::json outcomeToJson(const JobOutcome& outcome);

// {"name": "stewart", "version": STEWART_VERSION}.
nlohmann::json softwareInfo();

// The current time as ISO 8601 UTC, e.g. "2024-05-01T12:34:56Z".
std::string utcTimestampNow();

// Writes JSON (indent 2, trailing newline) atomically (writeTextFileAtomically
// of engine/core/output_file.hpp), so a reader never sees half a file. Throws
// InputError on failure.
void writeJsonFileAtomically(const nlohmann::json& document, const std::filesystem::path& path);

}  // namespace stewart
