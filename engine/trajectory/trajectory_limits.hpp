#pragma once
// Limit checks of sampled actuator and pose trajectories against the model:
// actuator range (stroke or angle), velocity and acceleration limits, joint
// cones, and legs that cannot close. A limit is reported once per contiguous
// interval of violating samples (its first time and its worst value), not once
// per sample, so a long excursion is one line of a report.
//
// Margin convention, for every kind: the distance from the value to the nearer
// bound, positive inside the limits and negative outside, in the value's unit:
//   Position:          min(q - min, max - q)
//   Velocity:          max_velocity - |qd|
//   Acceleration:      max_acceleration - |qdd|
//   LowerCone/Upper:   cone_max - angle
//   Unreachable:       minus the number of samples in the interval (no distance is measured)
//   PoseRange:         min(o - min, max - o), o the offset from home (MotionLimits)
//   PoseVelocity/Acc.: max - |twist component| (MotionLimits)
//   ConditionNumber:   bound - condition number (MotionLimits)
// So a violation's margin is minus the amount by which the limit was exceeded.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"

namespace stewart {

struct TrajectoryViolation {
  enum class Kind {
    Position,
    Velocity,
    Acceleration,
    LowerCone,
    UpperCone,
    Unreachable,
    // The model's motion limits (the Cartesian envelope); `actuator` holds
    // the pose coordinate 0..5 (0 for ConditionNumber).
    PoseRange,
    PoseVelocity,
    PoseAcceleration,
    ConditionNumber,
  };
  static constexpr int kKindCount = 10;
  static bool isMotionLimit(Kind kind) { return kind >= Kind::PoseRange; }

  double time = 0.0;  // s: first violating sample of the interval
  int actuator = 0;   // 0-based leg; pose coordinate for the motion-limit kinds
  Kind kind = Kind::Position;
  double value = 0.0;     // the worst value in the interval (signed q, qd, qdd; cone angle); Unreachable: samples
  double limit = 0.0;     // the bound crossed: min or max, -max or +max for rates, the cone maximum; Unreachable: 0
  double margin = 0.0;    // < 0: see the convention above
  double end_time = 0.0;  // s: last violating sample of the interval
  int samples = 0;        // violating samples in the interval
  std::string unit;       // unit of value, limit and margin ("m/s", "rad", "samples", ...)

  // Legs are numbered from 1 in the text (actuator + 1), as everywhere a user reads them,
  // e.g. "leg 2 velocity 0.7123 m/s beyond 0.6000 m/s (margin -0.1123 m/s) at t = 1.250 s (to 1.500 s, 11 samples)";
  // motion limits by coordinate: "yaw pose_velocity 0.61 rad/s beyond 0.6 rad/s ..."
  std::string describe() const;
  // "leg 2", or the coordinate ("yaw") or "condition number" for the motion limits.
  std::string subject() const;
};
// "position", "velocity", "acceleration", "lower_cone", "upper_cone", "unreachable",
// "pose_range", "pose_velocity", "pose_acceleration", "condition_number".
const char* trajectoryViolationKindName(TrajectoryViolation::Kind kind);

// Worst margin per actuator and kind over a whole trajectory, violated or not:
// how close a trajectory comes to each limit, for reports.
struct LimitSummary {
  struct Entry {
    bool checked = false;                                     // the kind is limited in the model and had data
    double margin = std::numeric_limits<double>::infinity();  // smallest margin seen
    double time = std::numeric_limits<double>::quiet_NaN();   // s, where it was seen
    double value = std::numeric_limits<double>::quiet_NaN();  // the value there
    int violating_samples = 0;
    int intervals = 0;  // violated intervals, reported or not
  };
  // Per actuator: the actuator kinds (Position .. Unreachable).
  std::vector<std::array<Entry, TrajectoryViolation::kKindCount>> actuators;
  // Per pose coordinate: PoseRange, PoseVelocity, PoseAcceleration.
  std::array<std::array<Entry, TrajectoryViolation::kKindCount>, 6> coordinates{};
  Entry condition;  // ConditionNumber

  // The entry of one kind: of actuator `index`, of pose coordinate `index`
  // (PoseRange, PoseVelocity, PoseAcceleration) or the condition entry.
  const Entry& at(int index, TrajectoryViolation::Kind kind) const;
  Entry& at(int index, TrajectoryViolation::Kind kind);
  // Smallest margin of one kind over all actuators (+inf if never checked).
  double worstMargin(TrajectoryViolation::Kind kind) const;
  bool withinLimits() const;  // no violating sample of any kind
  int intervals() const;      // violated intervals of every kind, reported or not
};

// Checks sampled actuator positions, velocities and accelerations (samples x n
// each, rows at `times`) against model.actuator_limits. A range with max <= min
// and a rate limit of 0 are not limited; an empty qd or qdd matrix skips that
// kind; NaN samples are skipped. At most max_reports_per_kind_and_actuator
// intervals are returned for each actuator and kind (the summary counts all).
// Throws InputError on mismatched sizes. Violations are sorted by time.
std::vector<TrajectoryViolation> checkActuatorLimits(const Model& model, std::span<const double> times,
                                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                                                     const Eigen::MatrixXd& qdd,
                                                     int max_reports_per_kind_and_actuator = 8,
                                                     LimitSummary* summary = nullptr);

// Checks a sampled pose trajectory (times strictly increasing, at least 3
// samples): IK at each sample for legs that cannot close (Unreachable) and the
// joint cones, then the actuator checks on the positions, velocities and
// accelerations of actuatorTrajectory (second-order differences), then the
// model's motion limits: the offset from home, the platform's twist and twist
// derivative (platformMotionAt) and the Jacobian's condition number.
std::vector<TrajectoryViolation> checkPoseTrajectoryLimits(const Model& model, std::span<const double> times,
                                                           std::span<const Pose> poses,
                                                           int max_reports_per_kind_and_actuator = 8,
                                                           LimitSummary* summary = nullptr);

// The model's motion limits alone (pose range, platform velocity and
// acceleration, condition bound) over a sampled pose trajectory (times
// strictly increasing, at least 3 samples), e.g. the motion a simulation
// delivered. Empty without motion limits.
std::vector<TrajectoryViolation> checkMotionLimits(const Model& model, std::span<const double> times,
                                                   std::span<const Pose> poses,
                                                   int max_reports_per_kind_and_actuator = 8,
                                                   LimitSummary* summary = nullptr);

// The platform's twist (v, w) and its derivative (a, alpha), base frame, at
// sample k of a sampled pose trajectory, from the three-point differences of
// the pose coordinates (threePointWeights; angles unwrapped across the
// stencil) through twistFromPoseRates / twistDotFromPoseRates. pose_at(j)
// returns sample j.
template <class PoseAt>
void platformMotionAt(std::span<const double> times, int k, const PoseAt& pose_at, Twist& twist, Twist& twist_dot);

// Samples x 6 offsets from home, twists and twist derivatives (rows as
// platformMotionAt) of a whole trajectory of at least 3 samples.
struct PlatformMotionSamples {
  Eigen::MatrixXd offset, velocity, acceleration;
};
PlatformMotionSamples platformMotionSamples(const Model& model, std::span<const double> times,
                                            std::span<const Pose> poses);

// The same on three stencil poses a, b, c (at the stencil's samples centre-1,
// centre, centre+1) for the sample `at` (one of them).
void platformMotionFromStencil(const ThreePointWeights& w, const Pose& a, const Pose& b, const Pose& c, const Pose& at,
                               Twist& twist, Twist& twist_dot);

template <class PoseAt>
void platformMotionAt(std::span<const double> times, int k, const PoseAt& pose_at, Twist& twist, Twist& twist_dot) {
  const ThreePointWeights w = threePointWeights(times, k);
  platformMotionFromStencil(w, pose_at(w.centre - 1), pose_at(w.centre), pose_at(w.centre + 1), pose_at(k), twist,
                            twist_dot);
}

}  // namespace stewart
