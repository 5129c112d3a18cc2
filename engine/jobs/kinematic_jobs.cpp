#include "engine/jobs/kinematic_jobs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"
#include "engine/jobs/job_outputs.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/workspace.hpp"
#include "engine/optimization/combined_envelope.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart {
namespace {

constexpr int kKindCount = LimitViolation::kKindCount;

// The largest |value| of each actuator column (NaN samples skipped) and where it occurs.
struct ColumnPeak {
  double value = 0.0;
  int actuator = -1;         // 0-based; -1 if every sample was NaN
  double worst_ratio = 0.0;  // max |value| / limit over limited actuators
  int worst_ratio_actuator = -1;
};

ColumnPeak peakOf(const Eigen::MatrixXd& samples, const std::vector<double>& limits) {
  ColumnPeak peak;
  for (int c = 0; c < samples.cols(); ++c) {
    double column_max = 0.0;
    bool any = false;
    for (int r = 0; r < samples.rows(); ++r) {
      const double v = std::abs(samples(r, c));
      if (std::isnan(v)) continue;
      any = true;
      column_max = std::max(column_max, v);
    }
    if (!any) continue;
    if (peak.actuator < 0 || column_max > peak.value) {
      peak.value = column_max;
      peak.actuator = c;
    }
    if (limits[c] > 0 && column_max / limits[c] > peak.worst_ratio) {
      peak.worst_ratio = column_max / limits[c];
      peak.worst_ratio_actuator = c;
    }
  }
  return peak;
}

struct IkRun {
  std::vector<IkResult> results;
  std::optional<ActuatorTrajectory> trajectory;  // only with times and >= 3 samples
};

void checkTimes(const std::string& job_name, const IkJobSpec& spec) {
  if (spec.times.empty()) return;
  if (spec.times.size() != spec.poses.size())
    throw InputError("job '" + job_name + "': " + std::to_string(spec.times.size()) + " times for " +
                     std::to_string(spec.poses.size()) + " poses");
  for (std::size_t k = 1; k < spec.times.size(); ++k) {
    if (!(spec.times[k] > spec.times[k - 1]))
      throw InputError("job '" + job_name + "': times must increase strictly, but t[" + std::to_string(k) + "] = " +
                       formatShortest(spec.times[k]) + " s follows " + formatShortest(spec.times[k - 1]) + " s");
  }
}

IkRun solveAll(const JobContext& context, const IkJobSpec& spec) {
  const Model& model = context.project.model;
  IkRun run;
  run.results.reserve(spec.poses.size());
  const std::size_t stride = std::max<std::size_t>(1, spec.poses.size() / 100);
  for (std::size_t k = 0; k < spec.poses.size(); ++k) {
    run.results.push_back(inverseKinematics(model, spec.poses[k]));
    if (k % stride == 0) context.report(0.9 * static_cast<double>(k) / spec.poses.size());
  }
  if (spec.times.size() >= 3) run.trajectory = actuatorTrajectory(model, spec.times, spec.poses);
  return run;
}

std::string violationsText(const IkResult& result) {
  std::string text;
  for (const LimitViolation& v : result.violations) text += (text.empty() ? "" : "; ") + v.describe();
  return text;
}

void writeIkCsv(const Model& model, const IkJobSpec& spec, const IkRun& run, const std::filesystem::path& path) {
  AtomicFile file(path);
  std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
  if (!out) throw InputError("cannot write IK CSV '" + path.string() + "'");
  const int n = model.legCount();
  const bool timed = !spec.times.empty();
  const auto& traj = run.trajectory;
  std::ostringstream header;
  if (timed) header << "t_s,";
  header << "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad";
  for (int i = 1; i <= n; ++i) header << ",q" << i << '_' << actuatorUnitSuffix(model, 0);
  if (traj) {
    for (int i = 1; i <= n; ++i) header << ",qd" << i << '_' << actuatorUnitSuffix(model, 1);
    for (int i = 1; i <= n; ++i) header << ",qdd" << i << '_' << actuatorUnitSuffix(model, 2);
  }
  header << ",reachable,within_limits,violations";
  out << header.str() << '\n';
  for (std::size_t k = 0; k < spec.poses.size(); ++k) {
    const IkResult& r = run.results[k];
    if (timed) out << formatShortest(spec.times[k]) << ',';
    for (int c = 0; c < 6; ++c) out << (c ? "," : "") << formatShortest(spec.poses[k][c]);
    for (int i = 0; i < n; ++i) out << ',' << formatShortest(r.actuators[i]);
    if (traj) {
      for (int i = 0; i < n; ++i) out << ',' << formatShortest(traj->velocity(k, i));
      for (int i = 0; i < n; ++i) out << ',' << formatShortest(traj->acceleration(k, i));
    }
    out << ',' << (r.reachable ? 1 : 0) << ',' << (r.withinLimits() ? 1 : 0) << ',' << csvCell(violationsText(r))
        << '\n';
  }
  out.close();
  if (!out) throw InputError("failed writing IK CSV '" + path.string() + "'");
  file.commit();
}

// Pose counts, the first violation and the actuator range. Returns the number of poses within limits.
std::size_t poseMetrics(const Model& model, const IkJobSpec& spec, const IkRun& run, JobOutcome& outcome) {
  const std::string noun = actuatorNoun(model);
  const std::string unit = actuatorUnitSuffix(model, 0);
  const std::string position_word = model.isRotary() ? "_angle_" : "_length_";
  std::size_t reachable = 0, within = 0;
  std::array<std::int64_t, kKindCount> failing{};
  std::optional<std::size_t> first_violation;
  double q_min = std::numeric_limits<double>::infinity(), q_max = -q_min;
  for (std::size_t k = 0; k < run.results.size(); ++k) {
    const IkResult& r = run.results[k];
    reachable += r.reachable ? 1 : 0;
    within += r.withinLimits() ? 1 : 0;
    if (!r.withinLimits() && !first_violation) first_violation = k;
    std::array<bool, kKindCount> seen{};
    for (const LimitViolation& v : r.violations) seen[static_cast<int>(v.kind)] = true;
    for (int kind = 0; kind < kKindCount; ++kind) failing[kind] += seen[kind] ? 1 : 0;
    for (int i = 0; i < r.actuators.size(); ++i) {
      if (std::isnan(r.actuators[i])) continue;
      q_min = std::min(q_min, r.actuators[i]);
      q_max = std::max(q_max, r.actuators[i]);
    }
  }
  auto& m = outcome.metrics;
  m["pose_count"] = run.results.size();
  m["reachable_count"] = reachable;
  m["within_limits_count"] = within;
  for (int kind = 0; kind < kKindCount; ++kind)
    m[std::string("poses_failing_") + violationKindName(static_cast<LimitViolation::Kind>(kind))] = failing[kind];
  if (q_min <= q_max) {
    const std::string lo = "min_" + noun + position_word + unit, hi = "max_" + noun + position_word + unit;
    m[lo] = q_min;
    m[hi] = q_max;
    outcome.units[lo] = outcome.units[hi] = unitFromSuffix(unit);
  }
  if (first_violation) {
    const std::size_t k = *first_violation;
    m["first_violation_pose_index"] = k;
    if (!spec.times.empty()) {
      m["first_violation_time_s"] = spec.times[k];
      outcome.units["first_violation_time_s"] = "s";
    }
    const IkResult& r = run.results[k];
    m["first_violation_message"] =
        r.violations.empty() ? std::string("a leg cannot close") : r.violations[0].describe();
  }
  return within;
}

// Peak actuator velocity and acceleration and the worst ratio to their limits.
// Returns true if every limited actuator stays within its velocity and acceleration limit.
bool rateMetrics(const Model& model, const ActuatorTrajectory& traj, JobOutcome& outcome) {
  const std::string noun = actuatorNoun(model);
  std::vector<double> v_limits, a_limits;
  for (const ActuatorLimits& l : model.actuator_limits) {
    v_limits.push_back(l.max_velocity);
    a_limits.push_back(l.max_acceleration);
  }
  auto& m = outcome.metrics;
  bool within = true;
  const struct {
    const Eigen::MatrixXd& samples;
    const std::vector<double>& limits;
    const char* word;
    int derivative;
  } rates[] = {{traj.velocity, v_limits, "velocity", 1}, {traj.acceleration, a_limits, "acceleration", 2}};
  for (const auto& rate : rates) {
    const ColumnPeak peak = peakOf(rate.samples, rate.limits);
    if (peak.actuator < 0) continue;
    const std::string suffix = actuatorUnitSuffix(model, rate.derivative);
    const std::string key = "max_" + noun + "_" + rate.word + "_" + suffix;
    m[key] = peak.value;
    outcome.units[key] = unitFromSuffix(suffix);
    m[std::string("max_") + rate.word + "_actuator"] = peak.actuator + 1;
    if (peak.worst_ratio_actuator >= 0) {
      m[std::string("worst_") + rate.word + "_limit_ratio"] = peak.worst_ratio;
      m[std::string("worst_") + rate.word + "_limit_actuator"] = peak.worst_ratio_actuator + 1;
      within = within && peak.worst_ratio <= 1.0;
    }
  }
  m["unreachable_sample_count"] = traj.unreachable_samples.size();
  return within;
}

// An IK job is a report, like `stewart ik`: poses outside the limits are counted
// and named, not a failure (example projects show violations on purpose).
// all_within_limits lets a script treat them as errors.
void summarizeIk(const IkJobSpec& spec, std::size_t within, bool rates_ok, JobOutcome& outcome) {
  const std::size_t count = spec.poses.size();
  auto& m = outcome.metrics;
  m["all_within_limits"] = within == count && rates_ok;
  m["within_rate_limits"] = rates_ok;
  std::string message = std::to_string(within) + " of " + std::to_string(count) + " poses within limits";
  if (within < count) {
    message += "; first violation at pose " + m["first_violation_pose_index"].dump();
    if (m.contains("first_violation_time_s"))
      message += " (t = " + formatShortest(m["first_violation_time_s"].get<double>()) + " s)";
    message += ": " + m["first_violation_message"].get<std::string>();
  }
  if (!rates_ok) message += "; an actuator velocity or acceleration limit is exceeded";
  outcome.message = message;
}

}  // namespace

std::filesystem::path JobContext::outputFile(const std::string& file_name) const {
  const std::vector<std::string> planned = plannedOutputFiles(job, project.model, project.trajectories);
  if (std::find(planned.begin(), planned.end(), file_name) == planned.end())
    throw std::logic_error("job '" + job.name + "' writes '" + file_name +
                           "', a name plannedOutputFiles does not list (engine/jobs/job_outputs.cpp)");
  const std::filesystem::path path = out_dir / file_name;
  checkOutputPath(project, path, "job '" + job.name + "'");
  return path;
}

const TrajectorySpec* JobContext::trajectoryToRun(const std::string& name, JobOutcome& outcome) const {
  const TrajectorySpec& trajectory = findTrajectory(project, name);
  if (const auto missing = missingOptionalSource(trajectory)) {
    outcome.status = "skipped";
    outcome.message = "trajectory '" + trajectory.name + "': " + *missing;
    return nullptr;
  }
  return &trajectory;
}

void runIkJob(const JobContext& context, const IkJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  checkTimes(context.job.name, spec);
  const std::string file_name = fileStemForJob(context.job.name) + "_ik.csv";
  const std::filesystem::path csv = context.outputFile(file_name);
  const IkRun run = solveAll(context, spec);
  writeIkCsv(model, spec, run, csv);
  outcome.files.push_back(file_name);
  const std::size_t within = poseMetrics(model, spec, run, outcome);
  const bool rates_ok = run.trajectory ? rateMetrics(model, *run.trajectory, outcome) : true;
  summarizeIk(spec, within, rates_ok, outcome);
  context.report(1.0);
}

void runEnvelopeJob(const JobContext& context, const EnvelopeJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  const std::string file_name = fileStemForJob(context.job.name) + "_envelope.csv";
  const std::filesystem::path csv = context.outputFile(file_name);
  MotionEnvelope envelope = motionEnvelope(model, 1e-7, spec.mechanical);
  context.report(0.1);
  addCombinedExcursions(model, spec.mechanical, envelope);
  writeEnvelopeCsv(envelope, csv);
  outcome.files.push_back(file_name);
  envelopeMetrics(envelope, outcome.metrics, outcome.units);
  outcome.tables = {{"envelope", envelopeDofsJson(envelope)}};
  std::ostringstream message;
  message.precision(4);
  message << (spec.mechanical ? "mechanical excursions about home" : "excursions about home");
  for (const DofEnvelope& d : envelope.dofs) {
    const bool angle = d.coordinate >= 3;
    const double scale = angle ? 180.0 / std::numbers::pi : 1000.0;
    message << (d.coordinate == envelope.dofs.front().coordinate ? " " : ", ") << poseCoordinateName(d.coordinate)
            << ' ' << d.min * scale << ".." << d.max * scale << (angle ? " deg" : " mm");
    if (envelope.combined_available)
      message << " (combined " << d.combined_min * scale << ".." << d.combined_max * scale << ")";
  }
  message << "; condition number at home " << envelope.condition_number;
  outcome.message = message.str();
  context.report(1.0);
}

void runWorkspaceJob(const JobContext& context, const WorkspaceJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  const bool position = spec.mode == WorkspaceResult::Mode::Position;
  const std::string file_name = fileStemForJob(context.job.name) + "_workspace.csv";
  const std::filesystem::path csv = context.outputFile(file_name);
  const auto start = std::chrono::steady_clock::now();
  WorkspaceGrid grid;
  if (spec.grid) {
    grid = *spec.grid;
  } else {
    grid = position ? automaticPositionGrid(model, spec.fixed, spec.samples_per_axis)
                    : automaticOrientationGrid(model, spec.fixed, spec.samples_per_axis);
  }
  const WorkspaceProgress progress = [&context](double fraction) { context.report(fraction); };
  const WorkspaceResult result = position ? positionWorkspace(model, spec.fixed, grid, progress)
                                          : orientationWorkspace(model, spec.fixed, grid, progress);
  const double solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeWorkspaceCsv(result, csv);
  outcome.files.push_back(file_name);
  workspaceMetrics(result, outcome.metrics, outcome.units);
  outcome.metrics["grid_automatic"] = !spec.grid.has_value();
  const auto names = workspaceAxisNames(result.mode);
  const std::string unit = position ? "m" : "rad";
  for (int a = 0; a < 3; ++a) {
    const std::string base = std::string("grid_") + names[a];
    outcome.metrics[base + "_samples"] = result.grid.counts[a];
    outcome.metrics[base + "_lower_" + unit] = result.grid.lower[a];
    outcome.metrics[base + "_upper_" + unit] = result.grid.upper[a];
    outcome.units[base + "_lower_" + unit] = outcome.units[base + "_upper_" + unit] = unit;
  }
  outcome.metrics["solve_time_s"] = solve_time;
  outcome.units["solve_time_s"] = "s";
  const std::string measure_key = workspaceMeasureKey(result);
  if (result.reachable_count == 0) {
    outcome.status = "failed";
    outcome.message = "no reachable grid point: check the grid bounds and the fixed " +
                      std::string(position ? "orientation" : "position");
  } else {
    outcome.message = std::to_string(result.reachable_count) + " of " + outcome.metrics["grid_points"].dump() +
                      " grid points reachable, " + measure_key + " = " + formatShortest(result.measure);
  }
}

}  // namespace stewart
