// `stewart simulate PROJECT [--source NAME] [--out FILE.csv] [--json] ...`:
// simulates the platform following one of the project's trajectories (Bullet,
// PID per actuator, inverse-dynamics feed-forward, actuator models) and prints
// tracking and effort figures: the `simulate` job without a results folder.
// The plant (engine/simulation/plant.hpp) is the model unless --plant-of JOB
// or a plant option says how the machine differs; --compare-ideal runs the
// ideal plant too and prints its figures beside.
// Exit 1 when the simulation diverges.

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <variant>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report.hpp"
#include "engine/jobs/simulation_report.hpp"
#include "engine/simulation/plant.hpp"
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
  // The plant (engine/simulation/plant.hpp): a simulate job's "plant", then
  // single values on top; negative = not given.
  std::string plant_of;
  bool ideal_plant = false, compare_ideal = false;
  double plant_payload_mass = -1.0;
  std::string plant_payload_com, friction;
  double backlash = -1.0, dead_band = -1.0, sensor_resolution = -1.0, sensor_noise = -1.0, velocity_filter = -1.0,
         delay = -1.0;
  std::string sensor_at;
  std::string servo, cylinder;
  std::string servo_loop;  // "kp,ki,kd" of the outer loop over the servos
  int seed = -1;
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

const SimulateJobSpec& simulateJob(const Project& project, const std::string& name) {
  for (const JobSpec& job : project.jobs)
    if (job.name == name) {
      if (const auto* spec = std::get_if<SimulateJobSpec>(&job.spec)) return *spec;
      throw InputError(
          fmt::format("--plant-of {}: job '{}' is a \"{}\" job, expected a \"simulate\" job", name, name, job.kind));
    }
  std::string names;
  for (const JobSpec& job : project.jobs)
    if (std::holds_alternative<SimulateJobSpec>(job.spec)) names += (names.empty() ? "" : ", ") + job.name;
  throw InputError(fmt::format("--plant-of {}: the project has no job of that name (simulate jobs: {})", name,
                               names.empty() ? "none" : names));
}

// The outer loop over hobby servos: --servo-loop, else the --plant-of job's
// (its crank sensors serve that loop only).
std::optional<PidGains> servoLoopOption(const SimulateOptions& o, const Project& project) {
  if (o.servo_loop.empty())
    return o.plant_of.empty() ? std::nullopt : simulateJob(project, o.plant_of).options.control.servo_loop;
  const std::vector<double> g =
      parseNumbers(o.servo_loop, "--servo-loop", 3, "kp [rad/rad], ki [1/s], kd [s] of the outer loop");
  for (double v : g)
    if (!(v >= 0.0)) throw InputError(fmt::format("--servo-loop {}: gains must be >= 0", o.servo_loop));
  PidGains gains;
  gains.kp = g[0];
  gains.ki = g[1];
  gains.kd = g[2];
  return gains;
}

// The plant of --plant-of JOB (or ideal), with the single-value options on
// top, validated for this model and step.
Plant plantOptions(const SimulateOptions& o, const Project& project, bool servo_loop) {
  Plant plant;
  if (!o.plant_of.empty()) plant = simulateJob(project, o.plant_of).options.plant;
  if (o.plant_payload_mass >= 0.0) plant.payload_mass = o.plant_payload_mass;
  if (!o.plant_payload_com.empty()) {
    const std::vector<double> c = parseNumbers(o.plant_payload_com, "--plant-payload-com", 3, "x,y,z [m]");
    plant.payload_com = Vec3(c[0], c[1], c[2]);
  }
  if (!o.friction.empty()) {
    const std::vector<double> f = parseNumbers(o.friction, "--friction", 2, "coulomb,viscous");
    plant.coulomb_friction = f[0];
    plant.viscous_friction = f[1];
  }
  if (o.backlash >= 0.0) plant.backlash = o.backlash;
  if (o.dead_band >= 0.0) plant.dead_band = o.dead_band;
  if (o.sensor_resolution >= 0.0) plant.sensor.resolution = o.sensor_resolution;
  if (o.sensor_noise >= 0.0) plant.sensor.noise_rms = o.sensor_noise;
  if (o.velocity_filter >= 0.0) plant.sensor.velocity_filter_hz = o.velocity_filter;
  if (!o.sensor_at.empty()) plant.sensor.side = o.sensor_at == "drive" ? SensorSide::Drive : SensorSide::Joint;
  if (o.delay >= 0.0) plant.delay_s = o.delay;
  if (o.seed >= 0) plant.seed = static_cast<std::uint64_t>(o.seed);
  if (o.servo == "mg995") plant.servo = mg995ServoParams();
  if (o.cylinder == "rexroth_emc100") plant.cylinder = rexrothEmc100Params();
  if (o.ideal_plant) {
    if (!plant.ideal())
      throw InputError("--ideal-plant cannot be combined with --plant-of or the plant options (it means none of them)");
  }
  if (servo_loop && !plant.servo)
    throw InputError(
        "--servo-loop: an outer loop over hobby servos needs servos (--servo mg995, or --plant-of a job "
        "with a \"servo\" plant)");
  validatePlant(project.model, plant, o.step, servo_loop);
  return plant;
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
  const std::string feedback = m["feedback"].get<std::string>();
  text += fmt::format("  feedback   {}\n", feedback == "stable_pd"
                                               ? "stable PD (Tan et al. 2011; README, Forward simulation)"
                                           : feedback == "hobby_servo" ? "the hobby servos' own loops (pulse commands)"
                                           : feedback == "servo_cascade"
                                               ? "cascaded: a PID on the measured cranks sets the servos' setpoints"
                                               : "explicit PID");
  if (s.contains("plant")) text += fmt::format("  plant      {}\n", s["plant"].get<std::string>());
  const bool compared = s.contains("ideal_plant");
  text += compared ? "  pose       axis    RMS error   max error  unit        R^2   ideal plant: RMS error   R^2\n"
                   : "  pose       axis    RMS error   max error  unit        R^2\n";
  static const char* const kNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int c = 0; c < 6; ++c) {
    if (!model.free_coordinates[c]) continue;
    const bool angle = c >= kRoll;
    const std::string key = std::string(kNames[c]) + (angle ? "_rad" : "_m");
    const double scale = angle ? kRadToDeg : 1000.0;
    text += fmt::format("             {:<5} {} {}  {:<4} {}", kNames[c], number(m["rms_error_" + key], scale),
                        number(m["max_error_" + key], scale), angle ? "deg" : "mm",
                        number(m["r2_" + std::string(kNames[c])], 1.0));
    if (compared) {
      const nlohmann::json& ideal = s["ideal_plant"];
      text += fmt::format("              {} {}", number(ideal["rms_error_" + key], scale),
                          number(ideal["r2_" + std::string(kNames[c])], 1.0));
    }
    text += "\n";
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
  if (compared) {
    const std::string worst = "max_rms_error_" + p;
    text += fmt::format("  ideal plant worst {} RMS error {} {} (this plant {} {})\n", noun,
                        number(s["ideal_plant"][worst], rotary ? kRadToDeg : 1000.0, "{:.4g}"), unit,
                        number(m[worst], rotary ? kRadToDeg : 1000.0, "{:.4g}"), unit);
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
  SimulationOptions options = simulationOptions(o);
  options.control.servo_loop = servoLoopOption(o, project);
  options.plant = plantOptions(o, project, options.control.servo_loop.has_value());
  if (o.compare_ideal && options.plant.ideal())
    throw InputError("--compare-ideal needs a plant that differs from the model (--plant-of JOB or a plant option)");
  ProgressLine line("simulate '" + spec.name + "'");
  const BuiltTrajectory built = buildTrajectory(model, spec);
  const double share = o.compare_ideal ? 0.5 : 1.0;
  const SimulationResult run =
      simulateTrajectory(model, built.trajectory, options, [&](double f) { line.update(share * f); });
  std::optional<SimulationResult> ideal;
  if (o.compare_ideal) {
    const SimulationOptions ideal_options = onIdealPlant(options);
    ideal = simulateTrajectory(model, built.trajectory, ideal_options, [&](double f) { line.update(0.5 + 0.5 * f); });
  }
  line.finish();
  const TrackingMetrics metrics = trackingMetrics(model, run, o.metrics_from);
  nlohmann::json summary = {{"project", project.name},
                            {"family", familyName(model.family)},
                            {"trajectory", spec.name},
                            {"message", simulationSummary(model, run, metrics)},
                            {"metrics", nlohmann::json::object()},
                            {"units", nlohmann::json::object()}};
  simulationMetrics(model, run, metrics, summary["metrics"], summary["units"]);
  if (!options.plant.ideal()) summary["plant"] = plantSummary(model, options.plant);
  if (ideal) {
    const TrackingMetrics ideal_metrics = trackingMetrics(model, *ideal, o.metrics_from);
    nlohmann::json units;
    simulationMetrics(model, *ideal, ideal_metrics, summary["ideal_plant"], units);
  }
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
  app->add_option("--plant-of", options->plant_of,
                  "Simulate the plant of this simulate job of the project (its \"plant\": payload, friction, "
                  "backlash, dead band, sensor, delay); the options below change single values")
      ->type_name("JOB");
  app->add_flag("--ideal-plant", options->ideal_plant,
                "The plant is the model itself (the default without plant options)");
  app->add_flag("--compare-ideal", options->compare_ideal,
                "Also run the ideal plant and print its tracking beside (twice the time)");
  app->add_option("--plant-payload-mass", options->plant_payload_mass,
                  "The plant's payload mass [kg] (the controller keeps the project's)")
      ->check(realIn(0.0, 1e6, "kg"))
      ->type_name("KG");
  app->add_option("--plant-payload-com", options->plant_payload_com,
                  "The plant's payload centre of mass in the platform frame [m]")
      ->type_name("X,Y,Z");
  app->add_option("--friction", options->friction,
                  "Joint friction of the plant at every actuator: Coulomb [N or N m], viscous [N s/m or N m s/rad]")
      ->type_name("C,V");
  app->add_option("--backlash", options->backlash, "Total play of every actuator's transmission [m or rad]")
      ->check(realIn(0.0, 1.0, "m or rad"))
      ->type_name("B");
  app->add_option("--dead-band", options->dead_band,
                  "Command dead band of every drive (controller-side units: N, N m, or motor N m for the lift)")
      ->check(realIn(0.0, 1e9, "N or N m"))
      ->type_name("D");
  app->add_option("--sensor-at", options->sensor_at, "Where the position sensor sits: joint (load side) or drive")
      ->check(CLI::IsMember({"joint", "drive"}));
  app->add_option("--sensor-resolution", options->sensor_resolution, "Position sensor quantum [m or rad]")
      ->check(realIn(0.0, 1.0, "m or rad"))
      ->type_name("Q");
  app->add_option("--sensor-noise", options->sensor_noise, "Position sensor noise, RMS [m or rad]")
      ->check(realIn(0.0, 1.0, "m or rad"))
      ->type_name("N");
  app->add_option("--velocity-filter", options->velocity_filter,
                  "Cut-off of the rate estimate from a quantised or noisy sensor [Hz] (default 100)")
      ->check(realIn(0.0, 1e6, "Hz"))
      ->type_name("HZ");
  app->add_option("--delay", options->delay, "Command delay [s], a whole number of steps")
      ->check(realIn(0.0, 1.0, "s"))
      ->type_name("S");
  app->add_option("--seed", options->seed, "Seed of the sensor noise")->check(CLI::Range(0, 2147483647));
  app->add_option("--servo", options->servo,
                  "Drive every crank of a 6-RSS platform by a hobby servo (its own position loop; pulse commands)")
      ->check(CLI::IsMember({"mg995"}));
  app->add_option("--servo-loop", options->servo_loop,
                  "Paper 001's cascaded scheme over the servos: a PID on the measured crank angle whose output is "
                  "the servo's setpoint, kp [rad/rad], ki [1/s], kd [s] (default: the --plant-of job's, else none: "
                  "the pulse of the commanded angle)")
      ->type_name("KP,KI,KD");
  app->add_option("--cylinder", options->cylinder,
                  "Drive every leg of a hexapod by an electric cylinder (current and speed limits, the rotor and "
                  "screw's reflected mass)")
      ->check(CLI::IsMember({"rexroth_emc100"}));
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
