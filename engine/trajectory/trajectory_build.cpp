#include "engine/trajectory/trajectory_build.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <system_error>

#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/trajectory/c3d.hpp"
#include "engine/trajectory/conditioning.hpp"
#include "engine/trajectory/cubic_planner.hpp"
#include "engine/trajectory/marker_gaps.hpp"

namespace stewart {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// --- Sources --------------------------------------------------------------------

MarkerRecording readRecording(const MarkerSourceSpec& spec) {
  const bool c3d =
      spec.format == MarkerSourceSpec::Format::C3d || (spec.format == MarkerSourceSpec::Format::Auto && [&] {
        std::string ext = spec.file.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        return ext == ".c3d";
      }());
  if (!c3d) return readMarkerCsv(spec.file, spec.csv);
  C3dFile file = readC3d(spec.file);
  if (spec.rate_hz > 0.0 && std::abs(spec.rate_hz - file.point_rate_hz) > 1e-9 * spec.rate_hz)
    throw InputError(spec.file.string() + ": the file's point rate is " + number(file.point_rate_hz) +
                     " Hz but the trajectory gives rate " + number(spec.rate_hz) +
                     " Hz (leave rate out to use the file's)");
  return std::move(file.markers);
}

std::string gapNote(const MarkerRecording& recording, const GapReport& gaps) {
  int filled = 0, frames = 0;
  for (const GapReport::Gap& g : gaps.gaps) {
    if (!g.filled) continue;
    ++filled;
    frames += g.last_frame - g.first_frame + 1;
  }
  if (filled == 0) return "no marker gaps in the chosen markers";
  std::string text = "interpolated " + std::to_string(filled) + " marker gap" + (filled == 1 ? "" : "s") + " (" +
                     std::to_string(frames) + " frames):";
  int listed = 0;
  for (const GapReport::Gap& g : gaps.gaps) {
    if (!g.filled) continue;
    if (++listed > 5) {
      text += " ...";
      break;
    }
    text += " " + recording.marker_names[g.marker] + " frames " + std::to_string(g.first_frame) + ".." +
            std::to_string(g.last_frame);
  }
  return text;
}

PoseTrajectory fromMarkers(const Model& model, const MarkerSourceSpec& spec, BuiltTrajectory& built) {
  const MarkerRecording recording = readRecording(spec);
  MarkerPoseOptions options = spec.pose;
  options.centre = model.home;
  GapReport gaps;
  PoseTrajectory trajectory = markerPoseTrajectory(recording, options, &gaps);
  built.notes.push_back(std::to_string(recording.frameCount()) + " frames of " +
                        std::to_string(recording.markerCount()) + " markers at " + number(recording.rate_hz) +
                        " Hz from " + spec.file.filename().string());
  built.notes.push_back(gapNote(recording, gaps));
  return trajectory;
}

// FK of commanded actuator values, each sample seeded with the previous pose.
PoseTrajectory posesFromActuators(const Model& model, const ActuatorSignalTable& table, const std::string& origin) {
  PoseTrajectory trajectory;
  trajectory.origin = origin;
  trajectory.times = table.times;
  trajectory.poses.reserve(table.times.size());
  Pose guess = model.home;
  VecN q(table.values.cols());
  for (std::size_t k = 0; k < table.times.size(); ++k) {
    q = table.values.row(static_cast<Eigen::Index>(k)).transpose();
    const FkResult fk = forwardKinematics(model, q, guess);
    if (fk.status != FkStatus::Converged)
      throw InputError(origin + ": the actuator values at t = " + number(table.times[k]) +
                       " s do not assemble (forward kinematics: " + fkStatusName(fk.status) + ", residual " +
                       number(fk.residual) + " m); reduce the amplitude");
    trajectory.poses.push_back(fk.pose);
    guess = fk.pose;
  }
  return trajectory;
}

PoseTrajectory fromTestSignal(const Model& model, const TestSignalSourceSpec& spec) {
  static constexpr const char* kSignalNames[] = {"sine", "chirp", "step"};
  static constexpr const char* kAxisNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const std::string signal = kSignalNames[spec.signal.index()];
  if (spec.target == TestSignalSourceSpec::Target::PoseAxis) {
    PoseTrajectory t = testSignalTrajectory(spec.signal, spec.sampling, spec.index, model.home);
    t.origin = signal + " test signal on " + kAxisNames[spec.index] + " about home";
    return t;
  }
  VecN home_q;
  if (!actuatorCoordinates(model, model.home, home_q)) throw InputError(model.name + ": home pose does not assemble");
  const ActuatorSignalTable table = actuatorTestSignal(spec.signal, spec.index, spec.sampling, Eigen::VectorXd(home_q));
  return posesFromActuators(model, table, signal + " test signal on actuator " + std::to_string(spec.index + 1));
}

PoseTrajectory fromSource(const Model& model, const TrajectorySpec& spec, BuiltTrajectory& built) {
  return std::visit(Overloaded{
                        [&](const BreathingSourceSpec& s) {
                          BreathingModelOptions options = s.options;
                          options.centre = model.home;
                          return breathingTrajectory(options);
                        },
                        [&](const MarkerSourceSpec& s) { return fromMarkers(model, s, built); },
                        [&](const PoseTraceSourceSpec& s) {
                          PoseTraceOptions options = s.options;
                          options.centre = model.home;
                          return readPoseTrace(s.file, options);
                        },
                        [&](const SurrogateSourceSpec& s) {
                          SurrogateOptions options = s.options;
                          options.centre = model.home;
                          return readSurrogate(s.file, options);
                        },
                        [&](const LiftProfileSourceSpec& s) {
                          PoseTrajectory t = sampleLiftProfile(s.profile, s.rate_hz, model.home[kZ]);
                          if (s.loaded) built.notes.push_back("paper 002 loaded test: simulate with the test payload");
                          return t;
                        },
                        [&](const TestSignalSourceSpec& s) { return fromTestSignal(model, s); },
                    },
                    spec.source);
}

// --- Conditioning ------------------------------------------------------------------

PoseTrajectory condition(const Model& model, const PoseTrajectory& in, const ConditioningStep& step,
                         BuiltTrajectory& built) {
  return std::visit(
      Overloaded{
          [&](const ResampleStep& s) { return resample(in, s.rate_hz); },
          [&](const LowPassStep& s) { return lowPassZeroPhase(in, s.cutoff_hz, s.order); },
          [&](const RemoveMeanStep&) { return removeMean(in, model.home); },
          [&](const RemoveTrendStep&) { return removeTrend(in); },
          [&](const CropStep& s) { return crop(in, s.begin, s.end, s.rebase_time); },
          [&](const ScaleToFitStep& s) {
            ScaleToFitResult fit = scaleToFit(model, in, model.home, s.margin);
            built.fit_scale = fit.scale;
            std::string note = "scaled to fit with margin " + number(s.margin) + ": scale " + number(fit.scale);
            built.fit_binding = fit.bindingKind();
            if (!built.fit_binding.empty()) {
              note += ", limited by " + fit.describeBinding() + " at t = " + number(fit.binding_time) + " s";
              note += " (" + built.fit_binding + " limit)";
            }
            built.notes.push_back(note);
            return std::move(fit.trajectory);
          },
      },
      step);
}

// --- Joint plan ----------------------------------------------------------------------

// Indices of the knots: the first sample, then the first sample at least
// `interval` after the previous knot, and always the last sample.
std::vector<std::size_t> knotIndices(const std::vector<double>& times, double interval) {
  std::vector<std::size_t> knots{0};
  for (std::size_t k = 1; k + 1 < times.size(); ++k)
    if (times[k] - times[knots.back()] >= interval * (1.0 - 1e-9)) knots.push_back(k);
  if (times.size() > 1) knots.push_back(times.size() - 1);
  return knots;
}

// The joint plan's errors are ConditioningErrors of the function "joint plan"
// (parameters knot_interval and rate_hz), so buildTrajectory places them.
void planInJointSpace(const Model& model, const JointPlanSpec& plan_spec, BuiltTrajectory& built) {
  const PoseTrajectory& source = built.trajectory;
  if (source.sampleCount() < 2) throw ConditioningError("joint plan", "", source.origin + ": needs at least 2 samples");
  const std::vector<std::size_t> knots = knotIndices(source.times, plan_spec.knot_interval);
  std::vector<double> knot_times;
  Eigen::MatrixXd knot_values(static_cast<Eigen::Index>(knots.size()), model.legCount());
  for (std::size_t j = 0; j < knots.size(); ++j) {
    const std::size_t k = knots[j];
    const IkResult ik = inverseKinematics(model, source.poses[k]);
    if (!ik.reachable) {
      std::string why = ik.violations.empty() ? "a leg cannot close" : ik.violations.front().describe();
      throw ConditioningError(
          "joint plan", "",
          source.origin + ": the knot at t = " + number(source.times[k]) + " s is unreachable: " + why);
    }
    knot_times.push_back(source.times[k]);
    knot_values.row(static_cast<Eigen::Index>(j)) = ik.actuators.transpose();
  }
  const CubicJointPlan plan = CubicJointPlan::fit(knot_times, knot_values);

  ActuatorTrajectory planned;
  const double t0 = plan.startTime(), duration = plan.endTime() - t0;
  if (!trajectorySamples().accepts(duration * plan_spec.rate_hz))
    throw ConditioningError("joint plan", "rate_hz",
                            refusalText(trajectorySamples(), duration * plan_spec.rate_hz,
                                        number(plan_spec.rate_hz) + " Hz over " + number(duration) + " s",
                                        "; a lower rate gives fewer samples"));
  const auto steps = static_cast<std::size_t>(std::floor(duration * plan_spec.rate_hz + 1e-9));
  for (std::size_t k = 0; k <= steps; ++k) planned.time.push_back(t0 + static_cast<double>(k) / plan_spec.rate_hz);
  if (planned.time.back() < plan.endTime() - 1e-9) planned.time.push_back(plan.endTime());
  plan.sample(planned.time, planned.position, planned.velocity, planned.acceleration);

  ActuatorSignalTable table{planned.time, planned.position};
  PoseTrajectory poses = posesFromActuators(model, table, source.origin);
  poses.origin =
      source.origin + " | joint plan " + std::to_string(knots.size()) + " knots, " + number(plan_spec.rate_hz) + " Hz";
  built.notes.push_back("joint plan: " + std::to_string(knots.size()) + " knots every " +
                        number(plan_spec.knot_interval) + " s, sampled at " + number(plan_spec.rate_hz) + " Hz");
  built.trajectory = std::move(poses);
  built.planned = std::move(planned);
}

// The project file's key of a conditioning or joint-plan parameter ("" for
// arguments the file does not set, such as the centre pose).
std::string keyOfParameter(const std::string& parameter) {
  static const std::map<std::string, std::string> keys{{"rate_hz", "rate"},
                                                       {"cutoff_hz", "cutoff"},
                                                       {"order", "order"},
                                                       {"margin", "margin"},
                                                       {"knot_interval", "knot_interval"}};
  const auto key = keys.find(parameter);
  return key == keys.end() ? "" : key->second;
}

// An error of a conditioning step or the joint plan, placed at the field of
// the project file it comes from: "<file>: /trajectories/1/conditioning/0/cutoff: <detail>".
// A specification made in code has no place: "trajectory 'name': <function>: ...".
std::string placedError(const TrajectorySpec& spec, const std::string& step_pointer, const InputError& error) {
  if (spec.defined_in.empty()) return "trajectory '" + spec.name + "': " + error.what();
  const std::string place = spec.defined_in + ": " + spec.pointer + "/" + step_pointer;
  const auto* located = dynamic_cast<const ConditioningError*>(&error);
  if (!located) return place + ": " + error.what();
  const std::string key = keyOfParameter(located->parameter());
  if (!key.empty()) return place + "/" + key + ": " + located->detail();
  return place + ": " + (located->parameter().empty() ? located->detail() : error.what());
}

}  // namespace

BuiltTrajectory buildTrajectory(const Model& model, const TrajectorySpec& spec) {
  BuiltTrajectory built;
  try {
    built.trajectory = fromSource(model, spec, built);
  } catch (const InputError& e) {
    throw InputError("trajectory '" + spec.name + "': " + e.what());
  }
  for (std::size_t k = 0; k < spec.conditioning.size(); ++k) {
    try {
      built.trajectory = condition(model, built.trajectory, spec.conditioning[k], built);
    } catch (const InputError& e) {
      throw InputError(placedError(spec, "conditioning/" + std::to_string(k), e));
    }
  }
  try {
    if (spec.joint_plan) planInJointSpace(model, *spec.joint_plan, built);
  } catch (const InputError& e) {
    throw InputError(placedError(spec, "joint_plan", e));
  }
  return built;
}

std::optional<std::string> missingOptionalSource(const TrajectorySpec& spec) {
  if (!spec.skip_if_missing) return std::nullopt;
  const std::filesystem::path& file = trajectorySourceFile(spec);
  std::error_code ec;
  if (file.empty() || std::filesystem::exists(file, ec)) return std::nullopt;
  return file.string() + ": not found (if_missing: skip)";
}

TrajectoryAnalysis analyzeTrajectory(const Model& model, const BuiltTrajectory& built,
                                     int max_reports_per_kind_and_actuator) {
  const PoseTrajectory& t = built.trajectory;
  if (t.sampleCount() < 3)
    throw InputError(t.origin + ": " + std::to_string(t.sampleCount()) +
                     " samples; a limit check needs at least 3 (velocities and accelerations)");
  TrajectoryAnalysis analysis;
  analysis.actuators = built.planned ? *built.planned : actuatorTrajectory(model, t.times, t.poses);
  analysis.violations =
      checkPoseTrajectoryLimits(model, t.times, t.poses, max_reports_per_kind_and_actuator, &analysis.summary);
  analysis.minimum = analysis.maximum = t.poses.front();
  for (const Pose& p : t.poses) {
    analysis.minimum = analysis.minimum.cwiseMin(p);
    analysis.maximum = analysis.maximum.cwiseMax(p);
  }
  const double step = t.duration() / (t.sampleCount() - 1);
  analysis.mean_rate_hz = 1.0 / step;
  analysis.uniform = true;
  for (std::size_t k = 1; k < t.times.size(); ++k)
    analysis.uniform = analysis.uniform && std::abs(t.times[k] - t.times[k - 1] - step) <= 1e-6 * step;
  return analysis;
}

const std::filesystem::path& trajectorySourceFile(const TrajectorySpec& spec) {
  static const std::filesystem::path kNone;
  return std::visit(Overloaded{
                        [](const MarkerSourceSpec& s) -> const std::filesystem::path& { return s.file; },
                        [](const PoseTraceSourceSpec& s) -> const std::filesystem::path& { return s.file; },
                        [](const SurrogateSourceSpec& s) -> const std::filesystem::path& { return s.file; },
                        [](const auto&) -> const std::filesystem::path& { return kNone; },
                    },
                    spec.source);
}

std::string describeConditioningStep(const ConditioningStep& step) {
  return std::visit(Overloaded{
                        [](const ResampleStep& s) { return "resample " + number(s.rate_hz) + " Hz"; },
                        [](const LowPassStep& s) {
                          return "low_pass " + number(s.cutoff_hz) + " Hz order " + std::to_string(s.order);
                        },
                        [](const RemoveMeanStep&) { return std::string("remove_mean (to home)"); },
                        [](const RemoveTrendStep&) { return std::string("remove_trend"); },
                        [](const CropStep& s) {
                          return "crop " + number(s.begin) + ".." + number(s.end) + " s" +
                                 (s.rebase_time ? " (rebased to t = 0)" : "");
                        },
                        [](const ScaleToFitStep& s) { return "scale_to_fit margin " + number(s.margin); },
                    },
                    step);
}

}  // namespace stewart
