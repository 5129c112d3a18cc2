#pragma once
// Rigid-body inverse dynamics of all three families: from the platform's
// motion (pose, twist, twist derivative) and the serial axes' motion to the
// actuator forces or crank/arm torques and the serial axes' joint torques and
// interface wrenches. SI units, base frame, gravity along -z by default.
//
// Method: the principle of virtual work (Tsai, "Solving the inverse dynamics
// of a Stewart-Gough manipulator by the principle of virtual work", J. Mech.
// Des. 122, 2000): every moving body's inertial-minus-gravity wrench is mapped
// to the platform twist through that body's velocity Jacobian and summed; the
// actuator efforts f then solve J^T f = F, with J the actuator Jacobian
// (qdot = J twist). The serial axes on the hexapod are a recursive
// Newton-Euler pass on the moving platform (Luh, Walker, Paul 1980), whose
// base wrench is one of the platform's loads.
//
// Simplifications (stated so that the Bullet cross-check can match them): a
// leg's or rod's spin about its own axis is taken as zero and its inertia
// about that axis is ignored (LegInertia holds the transverse inertia only);
// joints are frictionless; the lift's guidance (x, y, yaw held) does no work;
// a serial axis's motor and gear rotors count through their reflected inertia
// on the relative motion only (their reaction on the parent body is
// neglected, serial_chain.hpp).

#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"

namespace stewart {

// A force and a moment about a stated point, both in the base frame.
struct Wrench {
  Vec3 force = Vec3::Zero();   // N
  Vec3 moment = Vec3::Zero();  // N m
};

// Motion of the platform frame: pose, twist (v of the platform origin, w) and
// its time derivative (a, alpha), base frame (engine/core/pose.hpp).
struct PlatformMotion {
  Pose pose = Pose::Zero();
  Twist twist = Twist::Zero();
  Twist twist_dot = Twist::Zero();
};

// Motion of the serial axes (hexapod only), one entry per axis in model
// order; empty vectors mean every axis at rest at angle 0.
struct SerialAxesMotion {
  std::vector<double> angle;         // rad
  std::vector<double> velocity;      // rad/s, relative to the parent
  std::vector<double> acceleration;  // rad/s^2, relative to the parent
};

struct InverseDynamicsOptions {
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // m/s^2, base frame
  bool include_legs = true;              // false: massless legs (platform, payload and serial axes only)
};

// Loads on one serial axis.
struct SerialAxisLoad {
  // Torque about the joint axis that the drive delivers at the axis side of
  // the gear [N m], including the reflected motor and gear inertia
  // (SerialAxis::reflectedInertia() times the relative acceleration).
  double joint_torque = 0.0;
  // The same at the motor shaft: joint_torque / gear_ratio [N m].
  double motor_torque = 0.0;
  // Wrench the parent body exerts on the axis's moving body through the joint
  // (constraint and drive together), about the joint frame origin, base frame.
  Wrench interface;
  Vec3 joint_origin = Vec3::Zero();  // m, base frame
  Vec3 joint_axis = Vec3::UnitZ();   // unit, base frame
};

struct InverseDynamicsResult {
  bool valid = false;                // false: a leg cannot close or the Jacobian is singular
  std::string failure;               // why not valid, e.g. "leg 2 cannot close"
  VecN actuator_efforts;             // N (prismatic legs) or N m about the crank/arm pivot (rotary), the drive's output
  VecN actuator_positions;           // m or rad, from IK
  VecN actuator_velocities;          // m/s or rad/s
  VecN actuator_accelerations;       // m/s^2 or rad/s^2
  std::vector<SerialAxisLoad> axes;  // one per serial axis
  // Wrench the legs together exert on the platform, about the platform
  // origin, base frame (what a force plate between legs and platform reads).
  Wrench platform_support;
};

// Inverse dynamics at one instant. For the lift only the free coordinates are
// balanced (the guidance takes the rest); for 6-leg families all six.
InverseDynamicsResult inverseDynamics(const Model& model, const PlatformMotion& motion,
                                      const SerialAxesMotion& axes = {}, const InverseDynamicsOptions& options = {});

// Kinetic energy [J] of every moving body (platform, payload, legs, serial
// axes with their reflected drive inertia) and potential energy [J] in the
// gravity field, for the same simplifications as inverseDynamics. Used by the
// power-balance check (sum of effort x rate = dE/dt) and the simulator's
// energy report.
struct MechanicalEnergy {
  double kinetic = 0.0;
  double potential = 0.0;
  double total() const { return kinetic + potential; }
};
MechanicalEnergy mechanicalEnergy(const Model& model, const PlatformMotion& motion, const SerialAxesMotion& axes = {},
                                  const InverseDynamicsOptions& options = {});

// Platform motion from pose coordinates and their first and second derivatives.
PlatformMotion platformMotionFromPoseRates(const Pose& pose, const Vec6& pose_rates, const Vec6& pose_accelerations);

// Inverse dynamics over a sampled trajectory: pose rates and accelerations
// from three-point differences on the time grid (at least 3 samples; angles
// unwrapped), serial axes at rest.
struct InverseDynamicsSeries {
  std::vector<double> time;          // s
  Eigen::MatrixXd actuator_efforts;  // samples x legs, N or N m
  Eigen::MatrixXd axis_torques;      // samples x serial axes, N m at the axis side
  std::vector<int> invalid_samples;  // where a leg could not close
};
InverseDynamicsSeries inverseDynamicsSeries(const Model& model, const std::vector<double>& times,
                                            const std::vector<Pose>& poses, const InverseDynamicsOptions& options = {});

}  // namespace stewart
