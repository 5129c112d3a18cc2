#pragma once
// The compiled platform model: immutable, built once from a project file by
// engine/project and read by every solver. SI units throughout (m, rad, kg,
// N, N m, s). Mutable per-run data (poses, solver state) lives elsewhere.
//
// All three families are described as n legs. Leg i closes the loop
//     | P_i(pose) - c_i(q_i) | = d_i(q_i),   P_i = t + R p_i,
// where q_i is the actuator coordinate:
//   prismatic (6-UPS):  c_i = b_i,                       d_i = q_i (leg length)
//   rotary (6-RSS, 3-RSS lift):
//                       c_i = b_i + r (cos q u_i + sin q v_i)   (crank or arm tip)
//                       d_i = rod length (constant)
// b_i is the base joint (prismatic) or the crank/arm pivot (rotary); the crank
// turns about axis u_i x v_i and q_i is its angle from u_i towards v_i.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"

namespace stewart {

enum class Family { Hexapod, Rss6, Rss3Lift };
enum class ActuatorKind { Prismatic, Rotary };

const char* familyName(Family f);  // "hexapod", "rss6", "rss3_lift"

// Mass properties of one rigid body, in the body's own frame.
struct RigidBodyInertia {
  double mass = 0.0;            // kg
  Vec3 com = Vec3::Zero();      // m, centre of mass in the body frame
  Mat3 inertia = Mat3::Zero();  // kg m^2, about the centre of mass, body axes
};

struct Leg {
  Vec3 base = Vec3::Zero();      // base frame: base joint centre or crank pivot
  Vec3 platform = Vec3::Zero();  // platform frame: platform joint centre
  // Rotary legs only: orthonormal crank-plane directions in the base frame.
  Vec3 crank_u = Vec3::UnitX();
  Vec3 crank_v = Vec3::UnitZ();
  double crank_length = 0.0;  // m (r)
  double rod_length = 0.0;    // m (d)
  // Which of the two crank solutions of the IK is the assembly branch: +1 or -1.
  int crank_branch = 1;
  // Neutral directions of the joints at both ends of the leg (prismatic) or of
  // the rod (rotary), unit vectors. Lower joint: in the base frame (prismatic),
  // or in the crank frame that turns with the crank, with axes
  // (cos q u + sin q v, -sin q u + cos q v, u x v) (rotary). Upper joint: in the
  // platform frame. A joint's cone angle is the angle between this axis and the
  // leg/rod direction pointing from its lower end to its upper end.
  Vec3 lower_joint_axis = Vec3::UnitZ();
  Vec3 upper_joint_axis = Vec3::UnitZ();
};

struct ActuatorLimits {
  double min = 0.0;  // stroke [m] (prismatic) or angle [rad] (rotary)
  double max = 0.0;
  double max_velocity = 0.0;      // m/s or rad/s; 0 = not limited
  double max_acceleration = 0.0;  // m/s^2 or rad/s^2; 0 = not limited
  double max_force = 0.0;         // N or N m at the actuator; 0 = not limited
};

// The Cartesian envelope (platform.motion_limits): what the platform may do,
// as a motion-system vendor or a safety case states it, apart from what its
// actuators allow. Per pose coordinate c (x y z roll pitch yaw): the range of
// the offset from home, pose[c] - home[c] (angles wrapped to (-pi, pi]), and
// the largest magnitude of the platform's velocity and acceleration
// component c: of the twist (v, w) and its derivative (a, alpha), base frame,
// so roll is the angular velocity about the base x axis. And a bound on the
// condition number of the homogenised Jacobian (analyzeJacobian), a distance
// to singularity. Unset ranges are infinite; unset rates and bound are 0.
struct MotionLimits {
  std::array<double, 6> min{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  std::array<double, 6> max{HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
  std::array<double, 6> max_velocity{};      // m/s or rad/s; 0 = not limited
  std::array<double, 6> max_acceleration{};  // m/s^2 or rad/s^2; 0 = not limited
  double max_condition_number = 0.0;         // 0 = not limited

  bool rangeLimited(int c) const { return std::isfinite(min[c]) || std::isfinite(max[c]); }
  // What a relative excess of range c is measured against: the range's
  // width, or for a one-sided range its bound's distance from home (at least
  // 1 mm or 1 mrad).
  double rangeScale(int c) const {
    if (std::isfinite(max[c] - min[c])) return max[c] - min[c];
    return std::max(std::isfinite(min[c]) ? -min[c] : max[c], 1e-3);
  }
  bool anyRange() const;
  bool anyRate() const;  // a velocity or acceleration limit
  bool any() const { return anyRange() || anyRate() || max_condition_number > 0.0; }
};

struct JointLimits {
  double lower_cone_max = 0.0;  // rad; 0 = not limited
  double upper_cone_max = 0.0;  // rad; 0 = not limited
};

// Inertia of one leg's moving parts. Prismatic: cylinder (moves with the base
// joint) and piston (moves with the platform joint), each with its centre of
// mass at a distance along the leg from its own joint. Rotary: crank and rod.
struct LegInertia {
  double lower_mass = 0.0;          // kg: cylinder, crank or arm
  double lower_com_distance = 0.0;  // m from the lower joint / pivot along the part
  double lower_inertia = 0.0;       // kg m^2 about its com, transverse
  // Rotary legs: the drive's rotating parts reflected to the crank axis (J N^2
  // of a geared motor), kg m^2, added to the crank's inertia about that axis
  // only. Set by a plant's drive (engine/simulation/plant.hpp); 0 in a project.
  double drive_inertia = 0.0;
  double upper_mass = 0.0;          // kg: piston or rod
  double upper_com_distance = 0.0;  // m from the upper (platform) joint along the part
  double upper_inertia = 0.0;       // kg m^2 about its com, transverse
};

// A motor's catalogue data, motor side: torques in N m, speeds in rad/s. The
// torque-speed curves bound |torque| at |speed| (all four quadrants alike),
// linearly between points and 0 beyond the last: continuous (S1) and
// intermittent or peak (S3). Without a curve in the project, each is a
// rectangle: the rated (peak) torque up to the maximum speed.
struct MotorCurvePoint {
  double speed = 0.0;   // rad/s
  double torque = 0.0;  // N m
};
struct MotorData {
  std::string name;
  double rated_torque = 0.0;  // S1 at standstill
  double peak_torque = 0.0;
  double max_speed = 0.0;
  double brake_torque = 0.0;                              // holding brake; 0 = none
  std::vector<MotorCurvePoint> continuous, intermittent;  // speeds increasing from 0
};

// A serial rotary axis carried by the hexapod (axis 7: yaw turntable on the
// platform; axis 8: roll axis on axis 7's support). Its joint frame is fixed on
// the parent (platform or previous axis); the joint turns about the local z axis.
struct SerialAxis {
  std::string name;
  Eigen::Isometry3d frame_on_parent = Eigen::Isometry3d::Identity();
  RigidBodyInertia moving;     // what turns with the axis (excluding children), joint frame
  double motor_inertia = 0.0;  // kg m^2 at the motor shaft
  double gear_inertia = 0.0;   // kg m^2 at the motor shaft
  double gear_ratio = 1.0;     // motor turns per axis turn
  bool endless = true;
  double min = 0.0, max = 0.0;    // rad, only if !endless
  double max_velocity = 0.0;      // rad/s at the axis
  double max_acceleration = 0.0;  // rad/s^2 at the axis
  double max_torque = 0.0;        // N m at the motor; 0 = not sized yet
  // Gear efficiency with power flowing from the motor to the axis (driving),
  // and from the axis back to the motor (back-driven), in (0, 1].
  double gear_efficiency = 1.0;
  double gear_efficiency_back_driven = 1.0;
  std::optional<MotorData> motor;  // the chosen motor, for the sizing check

  // Motor and gear inertia reflected to the axis side: ratio^2 * (motor + gear).
  double reflectedInertia() const { return gear_ratio * gear_ratio * (motor_inertia + gear_inertia); }
};

// Drive of the 3-RSS lift (paper 002, eqs. 3-8).
struct LiftDrive {
  double gear_ratio = 1.0;            // k_p
  double efficiency = 1.0;            // eta, 0 < eta <= 1
  double motor_viscous = 0.0;         // D_w [N m s/rad] at the motor
  double arm_viscous = 0.0;           // D_R [N m s/rad] at the arm
  double breakaway_torque = 0.0;      // M_0 [N m] at the arm at standstill
  double breakaway_decay_time = 0.0;  // s over which M_0 decays after motion starts
  double motor_max_speed = 0.0;       // rad/s at the motor; 0 = not limited
  double motor_max_torque = 0.0;      // N m at the motor; 0 = not limited
};

struct Model {
  std::string name;
  Family family = Family::Hexapod;
  ActuatorKind actuator_kind = ActuatorKind::Prismatic;
  std::vector<Leg> legs;
  std::vector<ActuatorLimits> actuator_limits;  // one per leg
  JointLimits joint_limits;
  MotionLimits motion_limits;
  Pose home = Pose::Zero();
  // Which pose coordinates are free. The lift (paper 002) moves in z, roll and
  // pitch only; x, y and yaw are held at zero by its guidance.
  std::array<bool, 6> free_coordinates{true, true, true, true, true, true};

  RigidBodyInertia platform;            // platform frame
  RigidBodyInertia payload;             // platform frame (com offset = payload.com)
  std::vector<LegInertia> leg_inertia;  // one per leg
  std::vector<SerialAxis> serial_axes;  // hexapod only: 0, 1 or 2 axes, parent to child
  RigidBodyInertia cabin;               // on the last serial axis, its joint frame
  std::optional<LiftDrive> lift_drive;  // rss3_lift only

  // Length scale that makes the Jacobian dimensionally homogeneous: the largest
  // platform joint radius [m].
  double characteristic_length = 1.0;

  int legCount() const { return static_cast<int>(legs.size()); }
  int dof() const;  // number of free pose coordinates
  std::vector<int> freeCoordinateIndices() const;
  bool isRotary() const { return actuator_kind == ActuatorKind::Rotary; }
  // "m" for prismatic actuators, "rad" for rotary.
  const char* actuatorUnit() const { return isRotary() ? "rad" : "m"; }
};

// Crank/arm tip position for rotary leg i at angle q (base frame).
inline Vec3 crankTip(const Leg& leg, double q) {
  return leg.base + leg.crank_length * (std::cos(q) * leg.crank_u + std::sin(q) * leg.crank_v);
}

// Checks internal consistency (leg counts, unit axes, positive lengths); throws
// std::logic_error naming the first inconsistency. The project loader calls it
// after building a model, so a model that reaches a solver is always coherent.
void checkModelConsistency(const Model& model);

// Pose of the frame of serial axis k (0-based) at the given axis angles, relative
// to the base frame, for a platform at `pose`.
Eigen::Isometry3d serialAxisFrame(const Model& model, const Pose& pose, const std::vector<double>& axis_angles, int k);

}  // namespace stewart
