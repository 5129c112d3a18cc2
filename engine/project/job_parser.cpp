#include "engine/project/job_parser.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "engine/core/resource_limits.hpp"
#include "engine/jobs/job_outputs.hpp"
#include "engine/jobs/run.hpp"
#include "engine/project/platform_parser.hpp"
#include "engine/project/pose_table.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart::project_detail {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using JobVariant = decltype(JobSpec::spec);

struct JobContext {
  const Model& model;
  const std::vector<TrajectorySpec>& trajectories;
  const std::vector<Camera>& cameras;
  const std::vector<LoadCase>& load_cases;
  const std::filesystem::path& base_dir;
};

// --- "ik" -------------------------------------------------------------------

void parseInlinePoses(const json& poses, const Location& at, IkJobSpec& spec) {
  requireArray(poses, at, 1, std::numeric_limits<std::size_t>::max(),
               "pose objects {\"t\", \"position\", \"orientation_deg\"}");
  requireWithinLimit(ikPoses(), static_cast<double>(poses.size()), at.place(), "the array",
                     "; longer pose lists belong in a pose table (\"poses_file\")");
  bool timed = false;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ObjectReader p(poses[i], at.child(i));
    const json* t = p.optional("t");
    if (i == 0) timed = t != nullptr;
    if ((t != nullptr) != timed)
      failWithout(p.at("t"), timed ? "missing while earlier poses have times" : "given while the first pose has none",
                  "\"t\" on every pose or on none");
    if (t) {
      const double time = readNumber(*t, p.at("t"), anyNumber("s"));
      if (!spec.times.empty() && !(time > spec.times.back()))
        fail(p.at("t"), "not after the previous pose's time (" + formatNumber(spec.times.back()) + " s)", *t,
             "a number > " + formatNumber(spec.times.back()) + " (s)");
      spec.times.push_back(time);
    }
    Pose pose;
    pose.head<3>() = p.vec3("position", anyNumber("m"));
    pose.tail<3>() = p.vec3("orientation_deg", Vec3::Zero(), closedRange(-360, 360, "deg")) * kDeg;
    p.finish();
    spec.poses.push_back(pose);
  }
}

JobVariant parseIkJob(ObjectReader& job, const JobContext& context) {
  IkJobSpec spec;
  const bool inline_poses = job.has("poses"), from_file = job.has("poses_file");
  if (inline_poses == from_file)
    failWithout(job.at(inline_poses ? "poses_file" : "poses"),
                inline_poses ? "poses and poses_file are alternatives" : "missing required key",
                "exactly one of \"poses\" (inline array) and \"poses_file\" (pose table path)");
  if (inline_poses) {
    parseInlinePoses(*job.optional("poses"), job.at("poses"), spec);
    return spec;
  }
  const std::string file = job.string("poses_file");
  if (file.empty()) fail(job.at("poses_file"), "empty", file, "a path to a pose table");
  spec.source_file = context.base_dir / file;
  try {
    PoseTable table = readPoseTable(spec.source_file);
    spec.times = std::move(table.times);
    spec.poses = std::move(table.poses);
  } catch (const InputError& e) {
    // Keep the pose table's own position and say which job asked for it.
    throw InputError(job.at("poses_file").source + ": " + job.at("poses_file").pointer + ": " + e.what());
  }
  return spec;
}

// --- "workspace" ---------------------------------------------------------------

WorkspaceGrid parseGrid(ObjectReader g, bool position) {
  const char* lower_key = position ? "lower" : "lower_deg";
  const char* upper_key = position ? "upper" : "upper_deg";
  const NumberRule rule = position ? anyNumber("m") : closedRange(-360, 360, "deg");
  const double scale = position ? 1.0 : kDeg;
  const Vec3 lower = g.vec3(lower_key, rule), upper = g.vec3(upper_key, rule);
  const json& samples = requireArray(g.required("samples", "an array of 3 integers"), g.at("samples"), 3, 3,
                                     "integers (samples along each axis)");
  WorkspaceGrid grid;
  for (int k = 0; k < 3; ++k) {
    grid.counts[k] = readInteger(samples[k], g.at("samples").child(k), 1, 1001);
    grid.lower[k] = lower[k] * scale;
    grid.upper[k] = upper[k] * scale;
    const bool ok = grid.counts[k] == 1 ? upper[k] >= lower[k] : upper[k] > lower[k];
    if (!ok)
      fail(g.at(upper_key).child(k), "must not be below the lower bound (" + formatNumber(lower[k]) + ")", upper[k],
           (grid.counts[k] == 1 ? "a number >= " : "a number > ") + formatNumber(lower[k]));
  }
  g.finish();
  return grid;
}

JobVariant parseEnvelopeJob(ObjectReader& job, const JobContext&) {
  EnvelopeJobSpec spec;
  spec.mechanical = job.boolean("mechanical", false);
  return spec;
}

JobVariant parseWorkspaceJob(ObjectReader& job, const JobContext& context) {
  WorkspaceJobSpec spec;
  static constexpr std::array<std::string_view, 2> kModes{"position", "orientation"};
  const bool position = job.choice("mode", "position", kModes) == "position";
  spec.mode = position ? WorkspaceResult::Mode::Position : WorkspaceResult::Mode::Orientation;
  if (position)
    spec.fixed = job.vec3("orientation_deg", Vec3::Zero(), closedRange(-360, 360, "deg")) * kDeg;
  else
    spec.fixed = job.vec3("position", Vec3(context.model.home.head<3>()), anyNumber("m"));
  if (auto grid = job.optionalObject("grid")) {
    spec.grid = parseGrid(*grid, position);
    if (job.has("samples_per_axis"))
      fail(job.at("samples_per_axis"), "only used for automatic bounds, but a grid is given",
           *job.optional("samples_per_axis"), "either \"grid\" or \"samples_per_axis\"");
  } else {
    spec.samples_per_axis = job.integer("samples_per_axis", 41, 2, 1001);
  }
  const bool automatic = !spec.grid;
  const double points =
      automatic ? automaticGridPoints(context.model, spec.mode, spec.samples_per_axis) : gridPoints(*spec.grid);
  const Location at = job.at(automatic ? "samples_per_axis" : "grid");
  requireWorkspaceWithinLimit(points, at.source + ": " + at.where(),
                              automatic ? "a grid of " + std::to_string(spec.samples_per_axis) + " samples per axis"
                                        : "a grid of " + std::to_string(spec.grid->counts[0]) + " x " +
                                              std::to_string(spec.grid->counts[1]) + " x " +
                                              std::to_string(spec.grid->counts[2]) + " samples");
  return spec;
}

// --- "trajectory" ----------------------------------------------------------------

// The "trajectory" key of a job: the name of one of the project's trajectories.
std::string trajectoryName(ObjectReader& job, const JobContext& context) {
  const std::string name = job.string("trajectory");
  std::string names;
  for (const TrajectorySpec& t : context.trajectories) {
    if (t.name == name) return name;
    names += (names.empty() ? "\"" : ", \"") + t.name + "\"";
  }
  fail(job.at("trajectory"), "no trajectory of that name", name,
       names.empty() ? "a name from \"trajectories\" (the project has none)" : "one of " + names);
}

JobVariant parseTrajectoryJob(ObjectReader& job, const JobContext& context) {
  TrajectoryJobSpec spec;
  spec.trajectory = trajectoryName(job, context);
  spec.max_reports = job.integer("max_reports", spec.max_reports, 1, 100000);
  return spec;
}

// --- "render" -------------------------------------------------------------------

std::string renderFileName(ObjectReader& job, const std::string& job_name) {
  const std::string file = job.string("file", fileStemForJob(job_name) + ".mp4");
  const std::filesystem::path path(file);
  if (file.empty() || path.is_absolute() || path.has_parent_path() || file == "." || file == "..")
    fail(job.at("file"), "not a plain file name", file,
         "a name in the results folder: NAME.mp4, NAME.png (one frame) or NAME (a folder of PNG frames)");
  return file;
}

JobVariant parseRenderJob(ObjectReader& job, const JobContext& context) {
  RenderJobSpec spec;
  spec.trajectory = trajectoryName(job, context);
  spec.file = renderFileName(job, job.string("name"));
  if (const json* size = job.optional("size")) {
    requireArray(*size, job.at("size"), 2, 2, "[width, height] in pixels");
    spec.width = readInteger((*size)[0], job.at("size").child(0), kMinFrameSide, kMaxFrameSide);
    spec.height = readInteger((*size)[1], job.at("size").child(1), kMinFrameSide, kMaxFrameSide);
    requireFrameSize(spec.width, spec.height, kRenderJobMsaa, job.at("size").place());
  }
  spec.fps = job.integer("fps", spec.fps, 1, 240);
  spec.camera = job.string("camera", spec.camera);
  bool known = false;
  std::string names;
  for (const std::string& preset : cameraPresetNames()) {
    known = known || preset == spec.camera;
    names += (names.empty() ? "\"" : ", \"") + preset + "\"";
  }
  for (const Camera& c : context.cameras) {
    known = known || c.name == spec.camera;
    names += ", \"" + c.name + "\"";
  }
  if (!known) fail(job.at("camera"), "unknown camera", spec.camera, "one of " + names);
  if (job.has("from")) spec.from = job.number("from", anyNumber("s"));
  if (job.has("to")) spec.to = job.number("to", anyNumber("s"));
  if (spec.from && spec.to && !(*spec.to >= *spec.from))
    fail(job.at("to"), "must not be before from (" + formatNumber(*spec.from) + " s)", *spec.to,
         "a time >= " + formatNumber(*spec.from) + " (s)");
  std::string extension = std::filesystem::path(spec.file).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool video = extension == ".mp4";
  if (video && (spec.width % 2 != 0 || spec.height % 2 != 0))
    fail(job.at("size"), "odd size for an H.264 video", *job.optional("size"), "an even width and height");
  static constexpr std::array<std::string_view, 4> kColourings{"worst", "position", "velocity", "none"};
  spec.colouring = job.choice("colouring", spec.colouring, kColourings);
  spec.trail = job.number("trail", spec.trail, closedRange(0.0, 1e6, "s"));
  return spec;
}

// --- "simulate" and "lift_study" ---------------------------------------------------

PidGains parseGains(ObjectReader g) {
  PidGains gains;
  gains.kp = g.number("kp", nonNegative("effort per unit error"));
  gains.ki = g.number("ki", 0.0, nonNegative("effort per unit error-second"));
  gains.kd = g.number("kd", 0.0, nonNegative("effort per unit error rate"));
  gains.derivative_cutoff_hz = g.number("derivative_cutoff", 0.0, nonNegative("Hz"));
  gains.back_calculation_gain = g.number("back_calculation", 1.0, nonNegative("1/s"));
  g.finish();
  return gains;
}

// "servo_loop": the cascaded outer loop over hobby servos, whose output is
// the servos' setpoint angle (ControllerSettings::servo_loop).
PidGains parseServoLoopGains(ObjectReader g) {
  PidGains gains;
  gains.kp = g.number("kp", 0.0, closedRange(0.0, 100.0, "rad of setpoint per rad of error"));
  gains.ki = g.number("ki", 0.0, closedRange(0.0, 1e4, "1/s"));
  gains.kd = g.number("kd", 0.0, closedRange(0.0, 10.0, "s"));
  gains.derivative_cutoff_hz = g.number("derivative_cutoff", 0.0, nonNegative("Hz"));
  g.finish();
  return gains;
}

// "gains": one object for every actuator, or an array of one per actuator.
std::vector<PidGains> parseGainList(const json& value, const Location& at, int actuators) {
  if (value.is_object()) return {parseGains(ObjectReader(value, at))};
  const json& list = requireArray(value, at, static_cast<std::size_t>(actuators), static_cast<std::size_t>(actuators),
                                  "gain objects {\"kp\", \"ki\", \"kd\"}, one per actuator (" +
                                      std::to_string(actuators) + "), or one object for all");
  std::vector<PidGains> gains;
  for (std::size_t i = 0; i < list.size(); ++i) gains.push_back(parseGains(ObjectReader(list[i], at.child(i))));
  return gains;
}

// The simulation settings shared by "simulate" and "lift_study": step,
// drift tolerance and the "control" object.
SimulationOptions parseSimulationOptions(ObjectReader& job, const Model& model) {
  SimulationOptions o;
  o.physics.step_s = job.number("step", o.physics.step_s, closedRange(1e-5, 0.01, "s"));
  o.physics.solver_iterations = job.integer("solver_iterations", o.physics.solver_iterations, 1, 1000);
  o.loop_drift_tolerance_m =
      job.number("drift_tolerance", o.loop_drift_tolerance_m, halfOpenRange(0.0, kMaxLoopDriftToleranceM, "m"));
  if (auto control = job.optionalObject("control")) {
    if (const json* gains = control->optional("gains"))
      o.control.gains = parseGainList(*gains, control->at("gains"), model.legCount());
    o.control.feedforward = control->boolean("feedforward", o.control.feedforward);
    static constexpr std::array<std::string_view, 3> kDiscretisations{"auto", "explicit", "stable_pd"};
    o.control.discretisation =
        *feedbackDiscretisationFromName(control->choice("discretisation", "auto", kDiscretisations));
    if (auto loop = control->optionalObject("servo_loop")) {
      if (model.family != Family::Rss6)
        fail(control->at("servo_loop"), "an outer loop over hobby servos, which drive 6-RSS cranks only",
             *control->optional("servo_loop"),
             "no servo_loop on a " + std::string(familyName(model.family)) + " platform");
      o.control.servo_loop = parseServoLoopGains(*loop);
    }
    if (auto axis = control->optionalObject("axis_gains")) {
      if (model.serial_axes.empty())
        fail(control->at("axis_gains"), "the platform has no serial axes", *control->optional("axis_gains"),
             "no axis_gains");
      o.control.axis_gains = parseGains(*axis);
    }
    control->finish();
  }
  return o;
}

// "plant": how the simulated machine differs from the platform the
// controller's model describes (engine/simulation/plant.hpp). Position units
// are the actuators' (m or rad), efforts N or N m.
// An electric cylinder ({"model": "rexroth_emc100"} and single values to
// change), as a simulation plant's drive or an optimize job's leg_drive.
ElectricCylinderParams parseCylinder(ObjectReader& cylinder) {
  static constexpr std::array<std::string_view, 1> kCylinders{"rexroth_emc100"};
  cylinder.choice("model", kCylinders);
  ElectricCylinderParams params = rexrothEmc100Params();
  params.lead_m = cylinder.number("lead", params.lead_m, closedRange(1e-4, 1.0, "m"));
  params.torque_constant_nm_per_a =
      cylinder.number("torque_constant", params.torque_constant_nm_per_a, positive("N m/A"));
  params.max_current_a = cylinder.number("max_current", params.max_current_a, positive("A"));
  params.rotor_inertia_kgm2 = cylinder.number("rotor_inertia", params.rotor_inertia_kgm2, nonNegative("kg m^2"));
  params.screw_inertia_kgm2 = cylinder.number("screw_inertia", params.screw_inertia_kgm2, nonNegative("kg m^2"));
  cylinder.finish();
  return params;
}

Plant parsePlant(ObjectReader p, const Model& model, double step_s, bool servo_loop) {
  const std::string position = model.isRotary() ? "rad" : "m";
  const std::string effort = model.isRotary() ? "N m" : "N";
  Plant plant;
  if (const json* note = p.optional("note")) plant.note = readString(*note, p.at("note"));
  if (auto payload = p.optionalObject("payload")) {
    if (payload->has("mass")) plant.payload_mass = payload->number("mass", nonNegative("kg"));
    if (payload->has("com")) plant.payload_com = payload->vec3("com", closedRange(-1e3, 1e3, "m"));
    payload->finish();
  }
  if (auto friction = p.optionalObject("friction")) {
    plant.coulomb_friction = friction->number("coulomb", 0.0, nonNegative(effort));
    plant.viscous_friction =
        friction->number("viscous", 0.0, nonNegative(effort + (model.isRotary() ? " s/rad" : " s/m")));
    friction->finish();
  }
  plant.backlash = p.number("backlash", 0.0, nonNegative(position));
  plant.dead_band = p.number("dead_band", 0.0, nonNegative("controller-side command units"));
  if (auto sensor = p.optionalObject("sensor")) {
    static constexpr std::array<std::string_view, 2> kSides{"joint", "drive"};
    plant.sensor.side = sensor->choice("at", "joint", kSides) == "drive" ? SensorSide::Drive : SensorSide::Joint;
    plant.sensor.resolution = sensor->number("resolution", 0.0, nonNegative(position));
    plant.sensor.noise_rms = sensor->number("noise", 0.0, nonNegative(position + " RMS"));
    plant.sensor.velocity_filter_hz =
        sensor->number("velocity_filter", plant.sensor.velocity_filter_hz, halfOpenRange(0.0, 0.5 / step_s, "Hz"));
    sensor->finish();
  }
  plant.delay_s = p.number("delay", 0.0, closedRange(0.0, 1.0, "s"));
  if (auto servo = p.optionalObject("servo")) {
    static constexpr std::array<std::string_view, 1> kServos{"mg995"};
    servo->choice("model", kServos);
    HobbyServoParams params = mg995ServoParams();
    params.dead_band_us = servo->number("dead_band_us", params.dead_band_us, closedRange(0.0, 100.0, "us"));
    params.pwm_resolution_us =
        servo->number("pwm_resolution_us", params.pwm_resolution_us, closedRange(0.0, 100.0, "us"));
    params.frame_period_s = servo->number("frame_period", params.frame_period_s, closedRange(1e-4, 0.1, "s"));
    params.stall_torque_nm = servo->number("stall_torque", params.stall_torque_nm, positive("N m"));
    params.no_load_speed_rad_s =
        servo->angleDeg("no_load_speed_deg", params.no_load_speed_rad_s * 180.0 / std::numbers::pi, positive("deg/s"));
    params.proportional_band_rad =
        servo->angleDeg("proportional_band_deg", params.proportional_band_rad * 180.0 / std::numbers::pi,
                        closedRange(0.01, 90.0, "deg"));
    params.travel_rad =
        servo->angleDeg("travel_deg", params.travel_rad * 180.0 / std::numbers::pi, closedRange(1.0, 360.0, "deg"));
    params.gear_ratio = servo->number("gear_ratio", params.gear_ratio, closedRange(1.0, 1e5, ""));
    params.rotor_inertia_kgm2 = servo->number("rotor_inertia", params.rotor_inertia_kgm2, nonNegative("kg m^2"));
    servo->finish();
    plant.servo = params;
  }
  if (auto cylinder = p.optionalObject("cylinder")) plant.cylinder = parseCylinder(*cylinder);
  plant.seed = static_cast<std::uint64_t>(p.integer("seed", 1, 0, std::numeric_limits<int>::max()));
  p.finish();
  try {
    validatePlant(model, plant, step_s, servo_loop);
  } catch (const InputError& e) {
    throw InputError(p.location().place() + ": " + e.what());
  }
  return plant;
}

JobVariant parseSimulateJob(ObjectReader& job, const JobContext& context) {
  SimulateJobSpec spec;
  spec.trajectory = trajectoryName(job, context);
  spec.options = parseSimulationOptions(job, context.model);
  const bool servo_loop = spec.options.control.servo_loop.has_value();
  if (auto plant = job.optionalObject("plant"))
    spec.options.plant = parsePlant(*plant, context.model, spec.options.physics.step_s, servo_loop);
  if (servo_loop && !spec.options.plant.servo)
    failWithout(job.at("control").child("servo_loop"), "an outer loop over hobby servos without servos",
                "a \"plant\" with a \"servo\" (e.g. {\"servo\": {\"model\": \"mg995\"}})");
  spec.compare_ideal = job.boolean("compare_ideal", spec.compare_ideal);
  if (auto payload = job.optionalObject("payload"))
    spec.payload = parseRigidBody(*payload, context.model.characteristic_length);
  spec.metrics_from = job.number("metrics_from", 0.0, nonNegative("s"));
  spec.csv_rate_hz = job.number("csv_rate", spec.csv_rate_hz, nonNegative("Hz"));
  if (const json* r2 = job.optional("reference_r2")) {
    requireArray(*r2, job.at("reference_r2"), 3, 3, "R^2 of x, y and z (numbers <= 1)");
    std::array<double, 3> values{};
    for (int c = 0; c < 3; ++c)
      values[c] = readNumber((*r2)[c], job.at("reference_r2").child(c), closedRange(-1e9, 1.0));
    spec.reference_r_squared = values;
  }
  return spec;
}

const LiftProfileSourceSpec* paper002Source(const TrajectorySpec& t) {
  const auto* lift = std::get_if<LiftProfileSourceSpec>(&t.source);
  return lift && lift->paper002_test > 0 ? lift : nullptr;
}

JobVariant parseLiftStudyJob(ObjectReader& job, const JobContext& context) {
  if (context.model.family != Family::Rss3Lift)
    failWithout(job.at("kind"), "paper 002's study runs on the 3-RSS lift only", "a platform of family \"rss3_lift\"");
  LiftStudyJobSpec spec;
  if (const json* names = job.optional("trajectories")) {
    requireArray(*names, job.at("trajectories"), 1, 1000, "names of lift_test trajectories");
    for (std::size_t i = 0; i < names->size(); ++i) {
      const Location at = job.at("trajectories").child(i);
      const std::string name = readString((*names)[i], at);
      const TrajectorySpec* found = nullptr;
      for (const TrajectorySpec& t : context.trajectories) found = t.name == name ? &t : found;
      if (!found) fail(at, "no trajectory of that name", name, "a lift_test trajectory of this project");
      if (!paper002Source(*found)) fail(at, "not a lift_test trajectory", name, "a trajectory of type lift_test");
      spec.trajectories.push_back(name);
    }
  } else {
    for (const TrajectorySpec& t : context.trajectories)
      if (paper002Source(t)) spec.trajectories.push_back(t.name);
    if (spec.trajectories.empty())
      failWithout(job.at("trajectories"), "the project has no lift_test trajectories", "lift_test trajectories");
  }
  spec.test_payload = context.model.payload;
  spec.test_payload.mass = 40.3;  // paper 002's test load
  if (auto payload = job.optionalObject("test_payload"))
    spec.test_payload = parseRigidBody(*payload, context.model.characteristic_length);
  spec.options = parseSimulationOptions(job, context.model);
  spec.csv_rate_hz = job.number("csv_rate", spec.csv_rate_hz, nonNegative("Hz"));
  return spec;
}

JobVariant parseTuneJob(ObjectReader& job, const JobContext& context) {
  TuneJobSpec spec;
  spec.trajectory = trajectoryName(job, context);
  spec.actuator = job.integer("actuator", 1, 1, context.model.legCount()) - 1;
  spec.options = parseSimulationOptions(job, context.model);
  if (spec.options.control.gains.size() > 1)
    fail(job.at("control").child("gains"), "tuning starts from one gain set for every actuator",
         *job.optionalObject("control")->optional("gains"), "one gain object");
  if (const json* compare = job.optional("compare")) {
    requireArray(*compare, job.at("compare"), 0, 20, "gain sets {\"name\", \"kp\", \"ki\", \"kd\"}");
    for (std::size_t i = 0; i < compare->size(); ++i) {
      json gains = (*compare)[i];
      const Location at = job.at("compare").child(i);
      ObjectReader named(gains, at);
      TuneJobSpec::GainSet set;
      set.name = named.string("name");
      if (set.name.empty()) fail(named.at("name"), "empty", set.name, "a name for the gain set");
      gains.erase("name");
      set.gains = parseGains(ObjectReader(gains, at));
      spec.compare.push_back(std::move(set));
    }
  }
  spec.relay = job.boolean("relay", spec.relay);
  spec.optimise = job.boolean("optimise", spec.optimise);
  spec.max_evaluations = job.integer("max_evaluations", spec.max_evaluations, 1, 1000);
  spec.window = job.number("window", spec.window, nonNegative("s"));
  return spec;
}

// --- "optimize" -------------------------------------------------------------------

// A non-negative integer of any size (a random seed).
std::uint64_t readSeed(ObjectReader& job, std::uint64_t fallback) {
  const json* v = job.optional("seed");
  if (!v) return fallback;
  const bool non_negative = v->is_number_unsigned() || (v->is_number_integer() && v->get<std::int64_t>() >= 0);
  if (!non_negative) fail(job.at("seed"), "not a non-negative integer", *v, "an integer >= 0");
  return v->get<std::uint64_t>();
}

std::vector<int> parseSigns(ObjectReader& job) {
  static constexpr std::array<std::string_view, 3> kSigns{"both", "positive", "negative"};
  const std::string signs = job.choice("signs", "both", kSigns);
  if (signs == "positive") return {1};
  if (signs == "negative") return {-1};
  return {1, -1};
}

// Instants t* of the first starts, each strictly inside (0, t_end); no more of
// them than starts, since the rest would be silently unused.
std::vector<double> parsePeakTimes(ObjectReader& job, double t_end, int starts) {
  const json* times = job.optional("peak_times");
  if (!times) return {};
  const Location at = job.at("peak_times");
  requireArray(*times, at, 0, static_cast<std::size_t>(starts),
               "instants in (0, t_end) (s), at most one per start (starts = " + std::to_string(starts) + ")");
  const NumberRule inside{0.0, t_end, true, true, "s"};
  std::vector<double> result;
  for (std::size_t k = 0; k < times->size(); ++k) result.push_back(readNumber((*times)[k], at.child(k), inside));
  return result;
}

// "move": "hexapod" and the model's axis ids, each at most once; at least one.
void parseMove(ObjectReader& job, const Model& model, WorstCaseOptions& options) {
  const json* move = job.optional("move");
  if (!move) return;
  const Location at = job.at("move");
  std::string choices = "\"hexapod\"";
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
    choices += ", \"" + serialAxisId(static_cast<int>(k)) + "\"";
  requireArray(*move, at, 1, 1 + model.serial_axes.size(), "motor groups that move: " + choices);
  options.move_hexapod = false;
  options.move_axes.assign(model.serial_axes.size(), false);
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < move->size(); ++i) {
    const std::string id = readString((*move)[i], at.child(i));
    if (const auto [it, inserted] = seen.emplace(id, i); !inserted)
      fail(at.child(i), "listed twice (also at " + at.child(it->second).where() + ")", id, "each group once");
    if (id == "hexapod") {
      options.move_hexapod = true;
      continue;
    }
    bool known = false;
    for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
      if (id == serialAxisId(static_cast<int>(k))) {
        options.move_axes[k] = true;
        known = true;
      }
    if (!known) fail(at.child(i), "not a motor group of the platform", id, "one of " + choices);
  }
}

JobVariant parseOptimizeJob(ObjectReader& job, const JobContext& context) {
  OptimizeJobSpec spec;
  spec.objective = job.string("objective");
  const Location objective_at = job.at("objective");
  spec.resolved = parseWorstCaseObjective(context.model, context.load_cases, spec.objective,
                                          objective_at.source + ": " + objective_at.where());
  WorstCaseOptions& o = spec.options;
  o.control_points = job.integer("control_points", o.control_points, 7, 200);
  o.t_end = job.number("t_end", o.t_end, halfOpenRange(0.0, 1e6, "s"));
  o.starts = job.integer("starts", o.starts, 1, 100);
  o.seed = readSeed(job, o.seed);
  o.signs = parseSigns(job);
  o.peak_times = parsePeakTimes(job, o.t_end, o.starts);
  parseMove(job, context.model, o);
  o.constraint_samples_per_span = job.integer("constraint_samples_per_span", o.constraint_samples_per_span, 1, 50);
  o.max_iterations = job.integer("max_iterations", o.max_iterations, 1, 100000);
  o.tolerance = job.number("tolerance", o.tolerance, positive());
  o.max_wall_time_s = job.number("max_wall_time_s", o.max_wall_time_s, nonNegative("s"));
  o.stall_iterations = job.integer("stall_iterations", o.stall_iterations, 0, 100000);
  o.stall_tolerance = job.number("stall_tolerance", o.stall_tolerance, closedRange(1e-12, 0.1, ""));
  o.workers = job.integer("workers", o.workers, 0, 256);
  o.screening_starts = job.integer("screening_starts", o.screening_starts, 0, 1000);
  if (o.screening_starts != 0 && o.screening_starts < o.starts)
    fail(job.at("screening_starts"), "fewer than the starts solved to the end", o.screening_starts,
         "0 (no screening) or at least starts (" + std::to_string(o.starts) + ")");
  o.screening_iterations = job.integer("screening_iterations", o.screening_iterations, 1, 10000);
  o.limit_leg_forces = job.boolean("limit_leg_forces", o.limit_leg_forces);
  spec.simulate = job.boolean("simulate", spec.simulate);
  if (auto drive = job.optionalObject("leg_drive")) spec.leg_drive = parseCylinder(*drive);
  return spec;
}

// --- Registry --------------------------------------------------------------------

using JobKindParser = JobVariant (*)(ObjectReader&, const JobContext&);

const std::map<std::string, JobKindParser>& jobKinds() {
  static const std::map<std::string, JobKindParser> kinds{{"ik", parseIkJob},
                                                          {"workspace", parseWorkspaceJob},
                                                          {"envelope", parseEnvelopeJob},
                                                          {"trajectory", parseTrajectoryJob},
                                                          {"render", parseRenderJob},
                                                          {"simulate", parseSimulateJob},
                                                          {"lift_study", parseLiftStudyJob},
                                                          {"tune", parseTuneJob},
                                                          {"optimize", parseOptimizeJob}};
  return kinds;
}

}  // namespace

std::vector<JobSpec> parseJobs(const json& jobs, const Location& at, const Model& model,
                               const std::vector<TrajectorySpec>& trajectories, const std::vector<Camera>& cameras,
                               const std::vector<LoadCase>& load_cases, const std::filesystem::path& base_dir) {
  requireArray(jobs, at, 0, std::numeric_limits<std::size_t>::max(), "job objects {\"name\", \"kind\", ...}");
  const JobContext context{model, trajectories, cameras, load_cases, base_dir};
  std::vector<JobSpec> specs;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ObjectReader job(jobs[i], at.child(i));
    JobSpec spec;
    spec.name = readUniqueName(job, at, i, names, "job");
    spec.kind = job.string("kind");
    const auto parser = jobKinds().find(spec.kind);
    if (parser == jobKinds().end()) fail(job.at("kind"), "unknown job kind", spec.kind, oneOfKeys(jobKinds()));
    spec.spec = parser->second(job, context);
    job.finish();
    specs.push_back(std::move(spec));
  }
  // At load, so that a run never finds out halfway that two jobs overwrite each other.
  checkOutputNames(specs, model, trajectories, at.source, at.pointer);
  return specs;
}

}  // namespace stewart::project_detail
