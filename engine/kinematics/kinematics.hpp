#pragma once
// Kinematics of all three families on the common leg-closure model of
// engine/model/model.hpp: inverse and forward kinematics with limit reports,
// Jacobians and singularity measures, and actuator rates from pose motion.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace stewart {

// Small vectors/matrices sized by the leg count (3 or 6) without heap allocation.
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
using MatN6 = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 8, 6>;

struct LimitViolation {
  enum class Kind {
    Unreachable,      // the leg cannot close at all (rotary: rod too short/long)
    Stroke,           // prismatic leg length outside [min, max]
    ActuatorAngle,    // rotary crank/arm angle outside [min, max]
    LowerCone,        // lower joint (base U joint / crank-tip ball) cone angle
    UpperCone,        // platform joint cone angle
    FixedCoordinate,  // a coordinate the family cannot move is not at zero
    SerialAxisRange,  // serial axis angle outside [min, max]
    PoseRange,        // offset of a pose coordinate from home outside MotionLimits [min, max]
    ConditionNumber,  // the Jacobian's condition number above MotionLimits::max_condition_number
  };
  static constexpr int kKindCount = 9;
  Kind kind;
  int index;                     // 0-based leg, serial axis (Serial*) or pose coordinate (FixedCoordinate,
                                 // PoseRange); 0 for ConditionNumber
  double value;                  // SI: m or rad (PoseRange: the offset from home; ConditionNumber: 1)
  double limit;                  // the bound that was crossed, SI
  std::string describe() const;  // e.g. "leg 3 stroke 0.7123 m above max 0.7000 m"
};
const char* violationKindName(LimitViolation::Kind kind);  // "stroke", "lower_cone", ...

struct IkResult {
  VecN actuators;                   // leg lengths [m] or crank angles [rad]; NaN where unreachable
  std::vector<double> axis_angles;  // serial axes [rad], as given
  bool reachable = true;            // every leg closes geometrically (limits aside)
  std::vector<LimitViolation> violations;
  bool withinLimits() const { return reachable && violations.empty(); }
};

// Pose -> actuator coordinates with every violated limit (stroke or angle range,
// joint cones, fixed coordinates, serial axis ranges, and the pose range and
// condition bound of the model's motion limits).
IkResult inverseKinematics(const Model& model, const Pose& pose, std::span<const double> axis_angles = {});

// The offset of a pose from home, angles wrapped to (-pi, pi]: what
// MotionLimits ranges bound.
Pose offsetFromHome(const Model& model, const Pose& pose);

// Actuator coordinates only, no limit report. Returns false if a leg cannot close.
bool actuatorCoordinates(const Model& model, const Pose& pose, VecN& q);

// The cone angles [rad] of the lower and upper joint of every leg at a pose
// whose actuator coordinates are q.
void jointConeAngles(const Model& model, const Pose& pose, const VecN& q, VecN& lower, VecN& upper);

// Fast 6-UPS inverse kinematics: joint positions as fixed-size columns.
struct HexapodGeometry {
  Eigen::Matrix<double, 3, 6> base;      // b_i, base frame
  Eigen::Matrix<double, 3, 6> platform;  // p_i, platform frame
};
HexapodGeometry hexapodGeometry(const Model& model);  // model must be prismatic with 6 legs

// Leg lengths of one pose.
Vec6 legLengths(const HexapodGeometry& g, const Pose& pose);
// Poses and leg lengths as columns (structure of arrays): the fastest batch
// form, since the loop over poses runs in SIMD lanes without transposing.
struct PoseColumns {
  const double *x, *y, *z, *roll, *pitch, *yaw;  // each `count` long
  std::size_t count;
};
struct LegLengthColumns {
  double* leg[6];  // leg[i][k]: length of leg i at pose k, each `count` long
};
void legLengthsColumns(const HexapodGeometry& g, const PoseColumns& poses, const LegLengthColumns& out);

// Leg lengths of many poses held as Pose vectors: out[k] = legLengths(g, poses[k]).
// Transposes blocks into columns and runs legLengthsColumns on them.
void legLengthsBatch(const HexapodGeometry& g, std::span<const Pose> poses, std::span<Vec6> out);

// --- Forward kinematics ---------------------------------------------------

enum class FkStatus { Converged, MaxIterations, Singular, Unreachable };
const char* fkStatusName(FkStatus s);  // "converged", ...

struct FkOptions {
  int max_iterations = 30;
  // Relative: leg i is closed when its closure error |r_i| <= tolerance *
  // max(1 m, d_i), d_i the length it must reach (the commanded leg length, or
  // the rod of a rotary leg). Converged means every leg is closed at the final
  // iterate; a non-finite error never is.
  double tolerance = 1e-12;
};

struct FkResult {
  Pose pose = Pose::Zero();
  FkStatus status = FkStatus::MaxIterations;
  int iterations = 0;
  double residual = 0.0;  // m: largest leg-closure error at `pose` (infinity if one is not finite)
};

// Actuator coordinates -> pose by Newton's method on the free pose coordinates,
// starting from `guess` (fixed coordinates are taken as zero).
FkResult forwardKinematics(const Model& model, const VecN& q, const Pose& guess, const FkOptions& options = {});

struct AssemblyModeOptions {
  int seeds = 1500;  // seeded Newton solves
  std::uint64_t random_seed = 1;
  double distance_tolerance = 1e-6;  // poses closer than this (m and rad) are one mode
  double residual_tolerance = 1e-9;  // m
  bool upper_half_only = false;      // keep only poses with the platform above the base (z > 0)
};
struct AssemblyMode {
  Pose pose;
  double residual;     // m
  bool within_limits;  // every limit of inverseKinematics holds
};
// Every real assembly mode found for the actuator coordinates q: many damped
// Newton solves from seeds spread over positions within reach and all
// orientations, de-duplicated; sorted by distance from the model's home pose.
std::vector<AssemblyMode> allAssemblyModes(const Model& model, const VecN& q, const AssemblyModeOptions& options = {});

// --- Jacobian -------------------------------------------------------------

// Actuator rates per unit platform twist (n x 6): qdot = J * twist.
// Rows are NaN-free only at poses where every leg closes.
MatN6 actuatorJacobian(const Model& model, const Pose& pose, const VecN& q);

struct JacobianReport {
  MatN6 jacobian;                 // n x 6, actuator rates from the twist
  Eigen::MatrixXd dof_jacobian;   // n x dof: actuator rates from free pose-coordinate rates
  double condition_number = 0.0;  // of the dimensionally homogenised dof Jacobian
  // 1 = isotropic, 0 = singular. Parallel: inverse condition of the unit
  // leg-direction matrix (platform gains freedom). Serial: smallest |cos| between
  // rod and crank-tip velocity (rotary legs; 1 for prismatic legs).
  double parallel_proximity = 0.0;
  double serial_proximity = 1.0;
};
JacobianReport analyzeJacobian(const Model& model, const Pose& pose);

// analyzeJacobian's condition_number alone (infinity where a leg cannot
// close). For the 6-UPS hexapod it is built straight from the leg directions
// and taken from the eigenvalues of J^T J, a few times faster than the whole
// report: the limit checks evaluate it at every pose.
double jacobianConditionNumber(const Model& model, const Pose& pose);

// Columns of d(twist)/d(pose coordinates) for the model's free coordinates
// (6 x dof): the twist per unit rate of each free coordinate.
using Mat6N = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
Mat6N freeCoordinateBasis(const Model& model, const Pose& pose);

// --- Actuator motion ------------------------------------------------------

// Exact actuator velocities and accelerations from the platform's twist and
// twist derivative (a, alpha). Returns false if a leg cannot close or sits at
// a serial singularity.
bool actuatorMotion(const Model& model, const Pose& pose, const Twist& twist, const Twist& twist_dot, VecN& q, VecN& qd,
                    VecN& qdd);

struct ActuatorTrajectory {
  std::vector<double> time;      // s
  Eigen::MatrixXd position;      // samples x n
  Eigen::MatrixXd velocity;      // samples x n (second-order differences)
  Eigen::MatrixXd acceleration;  // samples x n
  std::vector<int> unreachable_samples;
};
// Actuator coordinates, velocities and accelerations of a sampled pose trajectory
// (times strictly increasing, at least 3 samples) by IK at each sample and
// second-order finite differences on the (possibly non-uniform) time grid.
ActuatorTrajectory actuatorTrajectory(const Model& model, std::span<const double> times, std::span<const Pose> poses);

// Three-point Lagrange weights for the first and second derivative at sample
// k of a (possibly non-uniform) time grid of at least 3 samples: the value at
// k is sum_j w[j] x[centre - 1 + j]; at the ends the nearest interior stencil
// is used (second order for the first derivative, first order for the second).
struct ThreePointWeights {
  int centre = 1;
  double first[3] = {0.0, 0.0, 0.0};
  double second[3] = {0.0, 0.0, 0.0};
};
ThreePointWeights threePointWeights(std::span<const double> times, int k);

}  // namespace stewart
