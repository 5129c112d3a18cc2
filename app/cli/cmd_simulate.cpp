// `stewart simulate PROJECT [--source NAME] [--out FILE.csv] [--json] ...`:
// simulates the platform following one of the project's trajectories (Bullet,
// PID per actuator, inverse-dynamics feed-forward, actuator models) and prints
// tracking and effort figures: the `simulate` job without a results folder.
// Exit 1 when the simulation diverges.

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report.hpp"
#include "engine/jobs/simulation_report.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart::cli {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct SimulateOptions {
  std::string project;
  std::string source;
  std::string out;
  std::string gains;  // "kp,ki,kd"
  double step = 1e-3;
  double drift_tolerance = 1e-3;
  double payload_mass = -1.0;  // < 0: the project's
  double metrics_from = 0.0;
  double csv_rate = 100.0;
  bool no_feedforward = false;
  std::string discretisation = "auto";
  bool json = false;
  std::vector<std::string> overrides;
};

const TrajectorySpec& chooseSource(const Project& project, const std::string& name) {
  if (!name.empty()) return findTrajectory(project, name);
  if (!project.trajectories.empty()) return project.trajectories.front();
  throw InputError(fmt::format("{}: the project has no trajectories to simulate", project.path.string()));
}

SimulationOptions simulationOptions(const SimulateOptions& o) {
  SimulationOptions s;
  s.physics.step_s = o.step;
  s.loop_drift_tolerance_m = o.drift_tolerance;
  s.control.feedforward = !o.no_feedforward;
  s.control.discretisation = *feedbackDiscretisationFromName(o.discretisation);
  if (!o.gains.empty()) {
    const std::vector<double> g = parseNumbers(o.gains, "--gains", 3, "kp, ki, kd (effort per unit error, ...)");
    for (double v : g)
      if (v < 0.0) throw InputError(fmt::format("--gains {}: gains must be >= 0", o.gains));
    PidGains gains;
    gains.kp = g[0];
    gains.ki = g[1];
    gains.kd = g[2];
    s.control.gains = {gains};
  }
  return s;
}

std::string number(const nlohmann::json& v, double scale, const char* format = "{:>10.4g}") {
  return v.is_number() ? fmt::format(fmt::runtime(format), v.get<double>() * scale) : fmt::format("{:>10}", "-");
}

std::string textSummary(const Model& model, const nlohmann::json& s) {
  const nlohmann::json& m = s["metrics"];
  std::string text =
      fmt::format("simulation of '{}' on '{}'\n", s["trajectory"].get<std::string>(), s["project"].get<std::string>());
  text += fmt::format("  status     {}\n", s["message"].get<std::string>());
  text += fmt::format("  drift      max loop drift {:.3g} mm\n", m["max_loop_drift_m"].get<double>() * 1000.0);
  text += fmt::format("  feedback   {}\n", m["feedback"].get<std::string>() == "stable_pd"
                                               ? "stable PD (Tan et al. 2011; README, Forward simulation)"
                                               : "explicit PID");
  text += "  pose       axis    RMS error   max error  unit        R^2\n";
  static const char* const kNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int c = 0; c < 6; ++c) {
    if (!model.free_coordinates[c]) continue;
    const bool angle = c >= kRoll;
    const std::string key = std::string(kNames[c]) + (angle ? "_rad" : "_m");
    const double scale = angle ? kRadToDeg : 1000.0;
    text += fmt::format("             {:<5} {} {}  {:<4} {}\n", kNames[c], number(m["rms_error_" + key], scale),
                        number(m["max_error_" + key], scale), angle ? "deg" : "mm",
                        number(m["r2_" + std::string(kNames[c])], 1.0));
  }
  const bool rotary = model.isRotary();
  const std::string unit = rotary ? "deg" : "mm", effort = rotary ? "N m" : "N";
  const std::string p = actuatorUnitSuffix(model, 0), e = rotary ? "N_m" : "N", noun = actuatorNoun(model);
  text += fmt::format("  actuators  #   RMS err [{0}] max err [{0}] peak effort [{1}] peak power [W] saturated\n", unit,
                      effort);
  for (int i = 1; i <= model.legCount(); ++i) {
    const std::string a = noun + std::to_string(i);
    text += fmt::format("             {:<3} {}    {}      {}       {}     {:.1f} %\n", i,
                        number(m["rms_error_" + a + "_" + p], rotary ? kRadToDeg : 1000.0),
                        number(m["max_error_" + a + "_" + p], rotary ? kRadToDeg : 1000.0),
                        number(m["peak_effort_" + a + "_" + e], 1.0), number(m["peak_power_" + a + "_W"], 1.0),
                        100.0 * m["saturated_fraction_" + a].get<double>());
  }
  if (s.contains("out")) text += fmt::format("  wrote      {}\n", s["out"].get<std::string>());
  return text;
}

int runSimulate(const SimulateOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  const TrajectorySpec& spec = chooseSource(project, o.source);
  if (!o.out.empty()) checkOutputPath(project, o.out, "--out");
  if (const auto missing = missingOptionalSource(spec))
    throw InputError(fmt::format("trajectory '{}': {}", spec.name, *missing));
  Model model = project.model;
  if (o.payload_mass >= 0.0) model.payload.mass = o.payload_mass;
  const SimulationOptions options = simulationOptions(o);
  ProgressLine line("simulate '" + spec.name + "'");
  const BuiltTrajectory built = buildTrajectory(model, spec);
  const SimulationResult run = simulateTrajectory(model, built.trajectory, options, [&](double f) { line.update(f); });
  line.finish();
  const TrackingMetrics metrics = trackingMetrics(model, run, o.metrics_from);
  nlohmann::json summary = {{"project", project.name},
                            {"family", familyName(model.family)},
                            {"trajectory", spec.name},
                            {"message", simulationSummary(model, run, metrics)},
                            {"metrics", nlohmann::json::object()},
                            {"units", nlohmann::json::object()}};
  simulationMetrics(model, run, metrics, summary["metrics"], summary["units"]);
  if (!o.out.empty()) {
    writeSimulationCsv(model, run, o.csv_rate, o.out);
    summary["out"] = o.out;
  }
  if (o.json)
    printJson(summary);
  else
    fmt::print("{}", textSummary(model, summary));
  return run.completed() ? kExitOk : kExitFailed;
}

}  // namespace

Command addSimulateCommand(CLI::App& root) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* app = root.add_subcommand(
      "simulate", "Simulate following a project trajectory (Bullet, PID, feed-forward), print tracking figures");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_option("--source", options->source, "Trajectory name in the project (default: the first)")
      ->type_name("NAME");
  app->add_option("--out", options->out, "Write the time series (the simulate job's CSV columns) to this file")
      ->type_name("FILE.csv");
  app->add_option("--step", options->step, "Physics and control step [s]")
      ->check(realIn(1e-5, 1e-2, "s"))
      ->type_name("S");
  app->add_option("--drift-tolerance", options->drift_tolerance,
                  "Largest gap [m] at a closing joint before the run counts as diverged")
      ->check(realAbove(0.0, kMaxLoopDriftToleranceM, "m"))
      ->type_name("M");
  app->add_option("--gains", options->gains,
                  "PID gains for every actuator: kp,ki,kd (N/m... or N m/rad...; default: the project family's)")
      ->type_name("KP,KI,KD");
  app->add_flag("--no-feedforward", options->no_feedforward, "Switch off the inverse-dynamics feed-forward");
  app->add_option("--discretisation", options->discretisation,
                  "Feedback discretisation: auto (stable_pd where Kd dt exceeds half an actuator's inertia), "
                  "explicit (the PID on the measured state) or stable_pd (Tan et al. 2011; README)")
      ->check(CLI::IsMember({"auto", "explicit", "stable_pd"}))
      ->capture_default_str();
  app->add_option("--payload-mass", options->payload_mass, "Payload mass [kg] for this run (com as in the project)")
      ->check(realIn(0.0, 1e6, "kg"))
      ->type_name("KG");
  app->add_option("--metrics-from", options->metrics_from, "Metrics ignore the start-up before this time [s]")
      ->check(realIn(0.0, 1e9, "s"))
      ->type_name("S");
  app->add_option("--csv-rate", options->csv_rate, "Rows per second in --out (0 = every step)")
      ->check(realIn(0.0, 1e6, "Hz"))
      ->type_name("HZ");
  app->add_flag("--json", options->json, "Print the summary as JSON (the simulate job's metrics)");
  addOverrideOption(*app, options->overrides);
  app->footer("Exit codes: 0 completed, 1 the simulation diverged (the message says when), 2 bad input.");
  return {app, [options] { return runSimulate(*options); }};
}

}  // namespace stewart::cli
