#pragma once
// From a TrajectorySpec to a checked platform motion: read or generate the
// source, apply the conditioning steps, optionally plan in joint space, then
// check every sample against the model's limits. The CLI's `trajectory`
// command and the `trajectory` job kind both run exactly this.

#include <optional>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "engine/trajectory/trajectory_limits.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart {

struct BuiltTrajectory {
  PoseTrajectory trajectory;
  // What happened on the way, one line each: gaps filled, scale used, plan knots.
  std::vector<std::string> notes;
  std::optional<double> fit_scale;  // set by a scale_to_fit step
  // What bound that scale: ScaleToFitResult::bindingKind(); "" if s = 1.
  std::string fit_binding;
  // Exact actuator positions, velocities and accelerations of the joint plan
  // (at trajectory.times); nullopt without a plan.
  std::optional<ActuatorTrajectory> planned;
};

// Builds the trajectory. Throws InputError for unreadable or malformed source
// files (naming file and row or byte), impossible parameters, actuator test
// signals whose values do not assemble (naming the time) and a joint plan
// whose knots are unreachable (naming the time and the violated limit).
BuiltTrajectory buildTrajectory(const Model& model, const TrajectorySpec& spec);

// Why the trajectory cannot be built because its optional source file is
// absent ("<file>: not found (if_missing: skip)"), or nullopt if it can be.
std::optional<std::string> missingOptionalSource(const TrajectorySpec& spec);

struct TrajectoryAnalysis {
  ActuatorTrajectory actuators;  // planned values, or IK + second-order differences
  std::vector<TrajectoryViolation> violations;
  LimitSummary summary;
  Pose minimum = Pose::Zero(), maximum = Pose::Zero();  // per pose coordinate
  double mean_rate_hz = 0.0;                            // (samples - 1) / duration
  bool uniform = false;                                 // every step within 1e-6 of the mean
};

// Limit check (checkPoseTrajectoryLimits) and ranges of a built trajectory with
// at least 3 samples (else InputError naming the trajectory).
TrajectoryAnalysis analyzeTrajectory(const Model& model, const BuiltTrajectory& built,
                                     int max_reports_per_kind_and_actuator = 8);

}  // namespace stewart
