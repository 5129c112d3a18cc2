#pragma once
// results.json and report.md of a project's run, kept true while it runs: the
// run's folder is read first for what an earlier run left there, then both
// files are written with status "running" (every planned job with the files
// it will write), again after each job, and at the end with the final
// status. A run that is killed leaves "running" behind, which the next run
// into the folder reports as interrupted. Files an earlier run wrote that
// this run does not rewrite are listed as stale_files (never deleted:
// nothing saved is ever lost). The caller holds the folder's FolderLock.

#include <filesystem>
#include <string>
#include <vector>

#include "engine/jobs/run.hpp"

namespace stewart {

// What the results.json of an earlier run said.
struct EarlierRun {
  bool present = false;     // false: no results.json, or not one of ours
  std::string started_utc;  // as recorded
  std::string status;       // as recorded; "running" means that run never finished
  long pid = 0;
  std::vector<StaleFile> files;  // every file it listed, planned or listed as stale
};

// Reads an earlier results.json (a project's or an index); anything
// unreadable gives present = false. File names that are absolute or leave
// the folder ("..") are ignored.
EarlierRun readEarlierRun(const std::filesystem::path& results_json);

// The earlier run's files that exist in `folder` and are not in `written`.
std::vector<StaleFile> staleFiles(const EarlierRun& earlier, const std::vector<std::string>& written,
                                  const std::filesystem::path& folder);

// {started_utc, pid, status} of an earlier run for results.json, status
// "interrupted" for one that never finished; null if there was none.
nlohmann::json previousRunJson(const EarlierRun& earlier);

// "note: ..." lines for stderr: an interrupted earlier run, stale files ("" if nothing to say).
std::string interruptedNote(const EarlierRun& earlier, const std::filesystem::path& folder);
std::string staleNote(const std::vector<StaleFile>& stale, const std::filesystem::path& results_json);

class RunRecorder {
 public:
  // Reads the earlier results.json, then writes results.json and report.md
  // with status "running" (which also removes temporary files that killed
  // processes left in out_dir: AtomicFile).
  RunRecorder(std::filesystem::path out_dir, ProjectRun run);

  // Records a finished job and rewrites both files.
  void jobFinished(const JobOutcome& outcome);
  // Writes the final status.
  void finish();

  const ProjectRun& run() const { return run_; }
  const EarlierRun& earlier() const { return earlier_; }

 private:
  void write();

  std::filesystem::path out_dir_;
  ProjectRun run_;
  EarlierRun earlier_;
};

}  // namespace stewart
