#pragma once
// Shared pieces of the `stewart` subcommands: registration, number parsing,
// JSON output, progress lines. Exit codes: 0 success, 1 a job failed or FK did
// not converge, 2 bad usage or bad input.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/jobs/run.hpp"
#include "engine/jobs/run_record.hpp"
#include "engine/project/project.hpp"

namespace stewart::cli {

class ProgressLine;

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

// A registered subcommand and what to run once the command line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command addValidateCommand(CLI::App& root);
Command addDescribeCommand(CLI::App& root);
Command addIkCommand(CLI::App& root);
Command addFkCommand(CLI::App& root);
Command addWorkspaceCommand(CLI::App& root);
Command addEnvelopeCommand(CLI::App& root);
Command addRunCommand(CLI::App& root);
Command addTrajectoryCommand(CLI::App& root);
Command addRenderCommand(CLI::App& root);
Command addSimulateCommand(CLI::App& root);
Command addOptimizeCommand(CLI::App& root);
Command addGuiCommand(CLI::App& root);

// Draws the charts a job produced (JobOutcome::figures) into PNG files in
// out_dir and appends their names to its files. A figure that cannot be drawn
// (no offscreen context, no font) fails the job with the reason.
void drawJobFigures(JobOutcome& outcome, const std::filesystem::path& out_dir);

// Runs one job of `run` or `optimize` (runJob) with its progress on `line`.
// Bad input found while it runs (a malformed recording) is recorded as the
// job's failure and the final results.json written before the InputError goes
// on to exit 2, so the folder never keeps a "running" results.json of a run
// that ended.
JobOutcome runRecordedJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                          RunRecorder& recorder, ProgressLine& line);

// Adds the repeatable `--set PATH=VALUE` option.
void addOverrideOption(CLI::App& app, std::vector<std::string>& overrides);

// Loads a project with overrides; a missing file is an InputError naming it.
Project loadProjectChecked(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// Checks of numeric options, the same for every subcommand (CLI11's own
// conversion takes "nan", "inf", hex and octal): the text must be a finite
// decimal number with nothing after it, within the range. A refusal is a
// usage error (exit 2) that reads
//   --trail: got "nan", expected a decimal number in [0, 1e+06] (s)
// Whole numbers are plain digits: 1000, not 1e3, 2.5, 010 (octal to CLI11) or 0x10.
CLI::Validator realIn(double lower, double upper, const std::string& unit = "");
CLI::Validator realAbove(double lower_open, double upper, const std::string& unit = "");  // (lower, upper]
CLI::Validator wholeIn(long long lower, long long upper, const std::string& unit = "");

// WIDTHxHEIGHT in pixels (plain digits, e.g. 1280x720), each side in
// [16, 8192] and the frame within framePixels(msaa) (engine/core/resource_limits.hpp).
// Throws InputError naming `option`, the text and what is expected.
std::pair<int, int> parseFrameSize(const std::string& text, const std::string& option, int msaa);

// Parses `expected` numbers separated by spaces or commas from an option value:
// finite decimal numbers only (no hex, NaN or infinity).
// Throws InputError naming the option, what was expected and what was given.
std::vector<double> parseNumbers(const std::string& text, const std::string& option, std::size_t expected,
                                 const std::string& meaning);

// Serial-axis angles from --axes ("q7 q8"), one per serial axis of the model;
// empty text gives zeros.
std::vector<double> parseAxisAngles(const Model& model, const std::string& text, bool degrees);

// JSON with a two-space indent; arrays of scalars stay on one line.
std::string prettyJson(const nlohmann::json& document);

// Prints prettyJson(document) and a newline on stdout.
void printJson(const nlohmann::json& document);

double degToRad(double degrees);

// Progress on stderr as a self-overwriting "\r<label> 42%" line, only when
// stderr is a terminal and only once a job has run for a moment, so that
// scripts and tests see clean output. finish() ends the line.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label);
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool tty_;
  bool shown_ = false;
  int last_percent_ = -1;
  double started_;
};

}  // namespace stewart::cli
