// `stewart optimize PROJECT --objective axis7|axis8|load:NAME --out DIR ...`:
// paper 000's worst case (engine/optimization/worst_case.hpp) run as one
// "optimize" job built from the flags: the motion of all motors that maximises
// a serial axis's torque or a load case, both signs, K starts each. Writes
// what `stewart run` writes for that job (results.json, report.md, CSVs,
// PNG figures) and prints the peaks beside the static estimate.
// Exit 1 when a sign has no converged start or no feasible motion.

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/core/folder_lock.hpp"
#include "engine/jobs/job_outputs.hpp"
#include "engine/jobs/run_record.hpp"
#include "engine/optimization/load_case.hpp"

namespace stewart::cli {
namespace {

namespace fs = std::filesystem;

struct OptimizeOptions {
  std::string project;
  std::string objective;
  int control_points = 30;
  double t_end = 5.0;
  int starts = 1;
  long long seed = 1;
  std::string sign = "both";
  std::vector<std::string> move;  // empty: every motor
  int max_iterations = 1000;
  int stall_iterations = 50;
  int workers = 0;
  int screening_starts = 0;
  bool ignore_leg_forces = false;
  std::string out;
  bool json = false;
  std::vector<std::string> overrides;
};

std::vector<int> signsOf(const std::string& text) {
  if (text == "both") return {1, -1};
  if (text == "positive") return {1};
  if (text == "negative") return {-1};
  throw InputError(fmt::format("--sign {}: expected both, positive or negative", text));
}

// --move names "hexapod" and serial axis ids ("axis7", "axis8"); empty moves all.
void applyMove(const Model& model, const std::vector<std::string>& names, WorstCaseOptions& options) {
  const int axes = static_cast<int>(model.serial_axes.size());
  options.move_axes.assign(axes, names.empty());
  options.move_hexapod = names.empty();
  if (names.empty()) return;
  std::string choices = "hexapod";
  for (int k = 0; k < axes; ++k) choices += ", " + serialAxisId(k);
  for (const std::string& name : names) {
    bool known = name == "hexapod";
    if (known) options.move_hexapod = true;
    for (int k = 0; k < axes; ++k) {
      if (name != serialAxisId(k)) continue;
      options.move_axes[k] = true;
      known = true;
    }
    if (!known) throw InputError(fmt::format("--move {}: unknown motor group; expected some of: {}", name, choices));
  }
}

std::string jobNameFor(const std::string& objective) {
  std::string name = "optimize_";
  for (char c : objective) name += c == ':' ? '_' : c;
  return name;
}

JobSpec jobFromOptions(const Project& project, const OptimizeOptions& o) {
  OptimizeJobSpec spec;
  spec.objective = o.objective;
  spec.resolved = parseWorstCaseObjective(project.model, project.load_cases, o.objective, "--objective");
  spec.options.control_points = o.control_points;
  spec.options.t_end = o.t_end;
  spec.options.starts = o.starts;
  spec.options.seed = static_cast<std::uint64_t>(o.seed);
  spec.options.signs = signsOf(o.sign);
  spec.options.max_iterations = o.max_iterations;
  spec.options.stall_iterations = o.stall_iterations;
  spec.options.workers = o.workers;
  spec.options.screening_starts = o.screening_starts;
  spec.options.limit_leg_forces = !o.ignore_leg_forces;
  if (o.screening_starts != 0 && o.screening_starts < o.starts)
    throw InputError(fmt::format("--screening-starts {}: fewer than --starts {}; expected 0 (off) or at least {}",
                                 o.screening_starts, o.starts, o.starts));
  applyMove(project.model, o.move, spec.options);
  return {jobNameFor(o.objective), "optimize", spec};
}

void makeOutputFolder(const Project& project, const fs::path& dir) {
  if (isProjectInput(project, dir))
    throw InputError(fmt::format("--out {}: is an input of this run; choose a folder", dir.string()));
  checkOutputFolder(dir, "--out");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(
        fmt::format("--out {}: cannot create the folder: {}", dir.string(), ec ? ec.message() : "not a directory"));
}

// Per-sign sums over the job's "runs" table (one object per Ipopt solve).
struct SignTotals {
  long long iterations = 0;
  long long evaluations = 0;  // objective evaluations
  double time_s = 0.0;
};

int signOfRun(const nlohmann::json& run) {
  const nlohmann::json& s = run.value("sign", nlohmann::json());
  if (s.is_number()) return s.get<int>() < 0 ? -1 : 1;
  if (s.is_string()) return s.get<std::string>() == "negative" || s.get<std::string>() == "-" ? -1 : 1;
  return 0;
}

SignTotals totalsOf(const nlohmann::json& tables, int sign) {
  SignTotals totals;
  if (!tables.is_object() || !tables.contains("runs")) return totals;
  for (const nlohmann::json& run : tables["runs"]) {
    if (signOfRun(run) != sign) continue;
    totals.iterations += run.value("iterations", 0LL);
    totals.evaluations += run.value("objective_evaluations", 0LL);
    totals.time_s += run.value("wall_time_s", 0.0);
  }
  return totals;
}

std::string cell(const nlohmann::json& metrics, const std::string& key, const char* format) {
  const nlohmann::json v = metrics.value(key, nlohmann::json());
  if (v.is_number()) return fmt::format(fmt::runtime(format), v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return "-";
}

const char* signWord(int sign) {
  return sign > 0 ? "positive" : "negative";
}

std::string textSummary(const Project& project, const JobSpec& job, const JobOutcome& outcome,
                        const fs::path& results) {
  const auto& spec = std::get<OptimizeJobSpec>(job.spec);
  const std::string unit = spec.resolved.unit();
  const std::string suffix = unit == "N" ? "N" : "N_m";
  const WorstCaseOptions& w = spec.options;
  std::string text = fmt::format("worst case '{}' on '{}': N = {}, t_end = {} s, {} start{} per sign\n", spec.objective,
                                 project.name, w.control_points, w.t_end, w.starts, w.starts == 1 ? "" : "s");
  const nlohmann::json& m = outcome.metrics;
  const std::string static_key =
      m.contains("static_estimate_" + suffix) ? "static_estimate_" + suffix : "static_value_" + suffix;
  text += fmt::format("  sign      {:>14} {:>9} {:>14} {:>7}  {:<24} {:>10} {:>11} {:>9}\n",
                      fmt::format("peak [{}]", unit), "at [s]", fmt::format("static [{}]", unit), "ratio",
                      "ipopt status", "iterations", "evaluations", "time [s]");
  for (int sign : w.signs) {
    const std::string s = signWord(sign);
    const SignTotals totals = totalsOf(outcome.tables, sign);
    text += fmt::format("  {:<9} {:>14} {:>9} {:>14} {:>7}  {:<24} {:>10} {:>11} {:>9.2f}\n", s,
                        cell(m, s + "_peak_" + suffix, "{:.6g}"), cell(m, s + "_peak_time_s", "{:.3f}"),
                        cell(m, static_key, "{:.6g}"), cell(m, s + "_ratio_to_static", "{:.3f}"),
                        cell(m, s + "_ipopt_status", "{}"), totals.iterations, totals.evaluations, totals.time_s);
  }
  text += fmt::format("  status    {}{}\n", outcome.status, outcome.message.empty() ? "" : " -- " + outcome.message);
  text += fmt::format("  wrote     {} ({} files beside it)\n", results.string(), outcome.files.size());
  return text;
}

int runOptimize(const OptimizeOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  const JobSpec job = jobFromOptions(project, o);
  const fs::path out_dir(o.out);
  makeOutputFolder(project, out_dir);
  ProjectRun run;
  run.project_name = project.name;
  run.project_file = fs::absolute(project.path).lexically_normal();
  run.started_utc = utcTimestampNow();
  run.overrides = o.overrides;
  run.planned.push_back({job.name, job.kind, plannedOutputFiles(job, project.model, project.trajectories)});
  // The same folder rules as `stewart run`: locked while written, results.json "running" until the end.
  const FolderLock lock(out_dir, folderLockOwner("stewart optimize", run.started_utc), "--out");
  RunRecorder recorder(out_dir, std::move(run));
  ProgressLine line(fmt::format("optimize '{}'", job.name));
  JobOutcome outcome = runRecordedJob(project, job, out_dir, recorder, line);
  line.finish();
  drawJobFigures(outcome, out_dir);
  fmt::print(stderr, "{} '{}' {} {:.3f} s{}\n", job.kind, job.name, outcome.status, outcome.wall_time_s,
             outcome.message.empty() ? "" : " -- " + outcome.message);
  recorder.jobFinished(outcome);
  recorder.finish();
  const fs::path results = out_dir / "results.json";
  if (o.json)
    printJson(outcomeToJson(outcome));
  else
    fmt::print("{}", textSummary(project, job, outcome, results));
  return outcome.ok() ? kExitOk : kExitFailed;
}

}  // namespace

Command addOptimizeCommand(CLI::App& root) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* app = root.add_subcommand(
      "optimize",
      "Worst-case motor torque or load case by trajectory optimisation (paper 000, Ipopt), beside the static "
      "estimate");
  app->add_option("project", options->project, "Project file (.json) with serial axes")
      ->required()
      ->type_name("PROJECT");
  app->add_option("--objective", options->objective,
                  "What to maximise: axis7 or axis8 (the axis's motor torque, N m) or load:NAME (a load case of "
                  "the project's \"load_cases\", N or N m)")
      ->required()
      ->type_name("axis7|axis8|load:NAME");
  app->add_option("--N,--control-points", options->control_points,
                  "Cubic B-spline control points per motor, spread evenly over [0, t_end]; 7..200 (default 30, "
                  "paper 000)")
      ->check(wholeIn(7, 200, "control points per motor; three are fixed at each end"))
      ->type_name("N");
  app->add_option("--t-end", options->t_end,
                  "Duration of the motion [s], > 0 (default 5; paper 000: 5 for axis 7, 3 "
                  "for axis 8)")
      ->check(realAbove(0.0, 1e6, "s"))
      ->type_name("S");
  app->add_option("--starts", options->starts,
                  "Starts per sign (multi-start over peak instants and motions); "
                  "1..100 (default 1)")
      ->check(wholeIn(1, 100, "starts per sign"))
      ->type_name("K");
  app->add_option(
         "--seed", options->seed,
         "Seed of the random starting motions and of the shift of the peak instants' quasi-random sequence, >= 0 "
         "(default 1)")
      ->check(wholeIn(0, 9'007'199'254'740'992LL))  // 2^53: every integer up to it is exact in the text check
      ->type_name("S");
  app->add_option("--sign", options->sign, "Maximise the value, its negative or both (default both)")
      ->type_name("both|positive|negative");
  app->add_option("--move", options->move,
                  "Motors free to move, comma-separated: hexapod (the six legs) and serial axes (axis7, axis8); "
                  "the others stay at neutral (default: all)")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("hexapod,axis7,axis8");
  app->add_option("--max-iterations", options->max_iterations, "Ipopt iterations per solve, 1..100000 (default 1000)")
      ->check(wholeIn(1, 100000, "Ipopt iterations per solve"))
      ->type_name("N");
  app->add_option("--stall-iterations", options->stall_iterations,
                  "Stop a solve once its best feasible value has gained under 1e-5 (relative) over this many "
                  "iterations and no iterate went beyond it (status STALLED); 0 = off (default 50)")
      ->check(wholeIn(0, 100000, "iterations"))
      ->type_name("N");
  app->add_option("--screening-starts", options->screening_starts,
                  "Screen this many starts per sign for 30 iterations each and solve the best --starts of them to "
                  "the end; 0 = off, else at least --starts (default 0)")
      ->check(wholeIn(0, 1000, "starts"))
      ->type_name("S");
  app->add_option("--workers", options->workers,
                  "Solves at once, each start and sign in its own process, 0..256; 0 = one per available core "
                  "(default 0). The results do not depend on it")
      ->check(wholeIn(0, 256, "processes"))
      ->type_name("N");
  app->add_flag("--ignore-leg-forces", options->ignore_leg_forces,
                "Do not bound the legs' forces by the actuators' max_force and force-speed derating (paper 000's "
                "problem bounds only stroke, velocity and acceleration)");
  app->add_option("--out", options->out, "Output folder (created if needed)")->required()->type_name("DIR");
  app->add_flag("--json", options->json, "Print the job's results.json entry instead of the table");
  addOverrideOption(*app, options->overrides);
  app->footer(
      "Writes DIR/results.json and DIR/report.md (as `stewart run` does for an \"optimize\" job named "
      "optimize_<objective>), the trajectory, runs and history CSVs and the figures (PNG). Peaks are the largest "
      "values on a dense verification grid; the static estimate is alpha I + M_L (paper 000, eq. 1).\n"
      "Exit codes: 0 every sign has a converged start (its best feasible motion is reported, converged or not), 1 "
      "a sign has no converged start or no feasible motion (files still written), 2 bad input.");
  return {app, [options] { return runOptimize(*options); }};
}

}  // namespace stewart::cli
