#pragma once
// Platform models built directly in C++ for the engine tests (independent of
// the project loader), one per family plus an irregular 6-6 hexapod, and a few
// helpers that recompute kinematic quantities from the model's definition.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"

namespace stewart::test {

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

inline Vec3 onCircle(double radius, double angle_deg, double z = 0.0) {
  return Vec3(radius * std::cos(deg(angle_deg)), radius * std::sin(deg(angle_deg)), z);
}

inline RigidBodyInertia boxInertia(double mass, const Vec3& size, const Vec3& com = Vec3::Zero()) {
  RigidBodyInertia b;
  b.mass = mass;
  b.com = com;
  const double a = size.x(), c = size.y(), e = size.z();
  b.inertia =
      Vec3(mass * (c * c + e * e) / 12.0, mass * (a * a + e * e) / 12.0, mass * (a * a + c * c) / 12.0).asDiagonal();
  return b;
}

inline double maxPlatformRadius(const Model& m) {
  double r = 0.0;
  for (const Leg& leg : m.legs) r = std::max(r, leg.platform.norm());
  return r;
}

// Rotary leg: angle q solving |P - crankTip(q)| = d on the given branch.
// Returns NaN if the leg cannot close.
inline double crankAngle(const Leg& leg, const Vec3& P, int branch) {
  const Vec3 s = P - leg.base;
  const double r = leg.crank_length, d = leg.rod_length;
  const double A = 2.0 * r * s.dot(leg.crank_u);
  const double B = 2.0 * r * s.dot(leg.crank_v);
  const double C = s.squaredNorm() + r * r - d * d;
  const double rho = std::hypot(A, B);
  if (rho == 0.0 || std::abs(C) > rho) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(B, A) + branch * std::acos(C / rho);
}

// Crank frame turned with the crank: (u_q, v_q, u x v).
inline Mat3 crankFrame(const Leg& leg, double q) {
  Mat3 F;
  const Vec3 uq = std::cos(q) * leg.crank_u + std::sin(q) * leg.crank_v;
  const Vec3 vq = -std::sin(q) * leg.crank_u + std::cos(q) * leg.crank_v;
  F.col(0) = uq;
  F.col(1) = vq;
  F.col(2) = leg.crank_u.cross(leg.crank_v);
  return F;
}

// Independent rotary IK on each leg's branch (NaN where a leg cannot close).
inline std::vector<double> rotaryAngles(const Model& m, const Pose& pose) {
  const Mat3 R = rotationOf(pose);
  const Vec3 t = pose.head<3>();
  std::vector<double> q;
  for (const Leg& leg : m.legs) q.push_back(crankAngle(leg, t + R * leg.platform, leg.crank_branch));
  return q;
}

// Independent prismatic IK.
inline std::vector<double> prismaticLengths(const Model& m, const Pose& pose) {
  const Mat3 R = rotationOf(pose);
  const Vec3 t = pose.head<3>();
  std::vector<double> l;
  for (const Leg& leg : m.legs) l.push_back((t + R * leg.platform - leg.base).norm());
  return l;
}

inline std::vector<double> independentIk(const Model& m, const Pose& pose) {
  return m.isRotary() ? rotaryAngles(m, pose) : prismaticLengths(m, pose);
}

inline void fillHexapodCommon(Model& m) {
  m.family = Family::Hexapod;
  m.actuator_kind = ActuatorKind::Prismatic;
  m.home = makePose(0, 0, 2.0, 0, 0, 0);
  m.free_coordinates = {true, true, true, true, true, true};
  m.actuator_limits.assign(6, ActuatorLimits{1.6, 2.6, 0.6, 6.0, 20000.0});
  m.joint_limits = JointLimits{deg(45), deg(45)};
  m.platform = boxInertia(800.0, Vec3(2.0, 2.0, 0.3));
  m.payload = boxInertia(1500.0, Vec3(1.5, 1.5, 1.5), Vec3(0.0, 0.0, 0.9));
  LegInertia li;
  li.lower_mass = 40.0;
  li.lower_com_distance = 0.5;
  li.lower_inertia = 3.5;
  li.upper_mass = 20.0;
  li.upper_com_distance = 0.5;
  li.upper_inertia = 1.8;
  m.leg_inertia.assign(6, li);
  m.serial_axes.clear();
  m.cabin = RigidBodyInertia{};
  m.lift_drive.reset();
  // Joint axes: the leg direction at home, base frame (lower) and platform frame (upper).
  const Mat3 R = rotationOf(m.home);
  for (Leg& leg : m.legs) {
    const Vec3 dir = (m.home.head<3>() + R * leg.platform - leg.base).normalized();
    leg.lower_joint_axis = dir;
    leg.upper_joint_axis = R.transpose() * dir;
  }
  m.characteristic_length = maxPlatformRadius(m);
  checkModelConsistency(m);
}

// (a) Regular 6-UPS hexapod.
inline Model regularHexapod() {
  Model m;
  m.name = "test regular hexapod";
  m.legs.resize(6);
  for (int j = 0; j < 3; ++j) {
    m.legs[2 * j].base = onCircle(1.2, 120.0 * j - 10.0);
    m.legs[2 * j].platform = onCircle(0.9, 120.0 * j - 60.0 + 10.0);
    m.legs[2 * j + 1].base = onCircle(1.2, 120.0 * j + 10.0);
    m.legs[2 * j + 1].platform = onCircle(0.9, 120.0 * j + 60.0 - 10.0);
  }
  fillHexapodCommon(m);
  return m;
}

// (b) Irregular general 6-6 hexapod: (a) with every joint moved by a few cm.
inline Model irregularHexapod() {
  Model m = regularHexapod();
  m.name = "test irregular hexapod";
  for (int i = 0; i < 6; ++i) {
    const double k = i + 1.0;
    m.legs[i].base += Vec3(0.04 * std::sin(1.3 * k), 0.035 * std::cos(2.1 * k), 0.02 * std::sin(0.7 * k));
    m.legs[i].platform += Vec3(0.03 * std::cos(1.7 * k), 0.045 * std::sin(0.9 * k), 0.025 * std::cos(2.9 * k));
  }
  fillHexapodCommon(m);
  return m;
}

// `m` carrying two serial axes with tilted joint frames, off-axis centres of
// mass, full inertia tensors and an off-axis cabin (a harder case than the
// DLR project's), for the dynamics tests.
inline Model withTiltedSerialAxes(Model m) {
  m.name += " with serial axes";
  SerialAxis a7;
  a7.name = "axis 7";
  a7.frame_on_parent.translation() = Vec3(0.05, -0.03, 0.15);
  a7.frame_on_parent.linear() = rotationFromRpy(0.02, -0.03, 0.4);
  a7.moving = boxInertia(400.0, Vec3(1.2, 1.0, 0.8), Vec3(0.04, 0.02, 0.5));
  a7.moving.inertia(0, 1) = a7.moving.inertia(1, 0) = 6.0;
  a7.motor_inertia = 0.01;
  a7.gear_inertia = 0.002;
  a7.gear_ratio = 50.0;
  SerialAxis a8;
  a8.name = "axis 8";
  a8.frame_on_parent.translation() = Vec3(0.0, 0.1, 1.0);
  a8.frame_on_parent.linear() = rotationFromRpy(0.1, std::numbers::pi / 2, 0.2);
  a8.moving = boxInertia(120.0, Vec3(0.5, 0.6, 0.4), Vec3(0.03, -0.05, 0.08));
  a8.moving.inertia(0, 2) = a8.moving.inertia(2, 0) = -1.5;
  a8.motor_inertia = 0.008;
  a8.gear_inertia = 0.0015;
  a8.gear_ratio = 80.0;
  m.serial_axes = {a7, a8};
  m.cabin = boxInertia(300.0, Vec3(1.0, 1.2, 1.4), Vec3(0.12, 0.05, -0.04));
  m.cabin.inertia(1, 2) = m.cabin.inertia(2, 1) = 4.0;
  checkModelConsistency(m);
  return m;
}

// (c) 6-RSS rotary platform after paper 001, Table I.
inline Model rss6() {
  Model m;
  m.name = "test rss6";
  m.family = Family::Rss6;
  m.actuator_kind = ActuatorKind::Rotary;
  const double rb = 0.102, rp = 0.118, r = 0.030, d = 0.110, H = 0.125, q0 = deg(30);
  const double half_b = std::asin(0.082 / (2 * rb)) * 180.0 / std::numbers::pi;
  const double half_p = std::asin(0.060 / (2 * rp)) * 180.0 / std::numbers::pi;
  m.legs.resize(6);
  for (int j = 0; j < 3; ++j) {
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? -1.0 : 1.0;
      Leg& leg = m.legs[2 * j + s];
      const double ab = 120.0 * j + sign * half_b;
      leg.base = onCircle(rb, ab);
      leg.platform = onCircle(rp, 120.0 * j + sign * half_p);
      // Tangent pointing away from the pair centre.
      leg.crank_u = sign * Vec3(-std::sin(deg(ab)), std::cos(deg(ab)), 0.0);
      leg.crank_v = Vec3::UnitZ();
      leg.crank_length = r;
      leg.rod_length = d;
    }
  }
  // Pivot height so that every crank is at q0 at home (all legs are equal by symmetry).
  {
    const Leg& leg = m.legs[0];
    const Vec3 tip = leg.base + r * std::cos(q0) * leg.crank_u;  // horizontal part, z = 0
    const double h = (Vec3(leg.platform.x(), leg.platform.y(), 0.0) - Vec3(tip.x(), tip.y(), 0.0)).norm();
    if (h >= d) throw std::logic_error("rss6 test model: rod too short");
    const double zs = H - r * std::sin(q0) - std::sqrt(d * d - h * h);
    for (Leg& l : m.legs) l.base.z() = zs;
  }
  m.home = makePose(0, 0, H, 0, 0, 0);
  for (Leg& leg : m.legs) {
    const Vec3 P = m.home.head<3>() + leg.platform;
    leg.crank_branch = 1;
    if (std::abs(crankAngle(leg, P, 1) - q0) > 1e-9) leg.crank_branch = -1;
    if (std::abs(crankAngle(leg, P, leg.crank_branch) - q0) > 1e-9)
      throw std::logic_error("rss6 test model: no branch gives the home crank angle");
    const Vec3 rod = (P - crankTip(leg, q0)).normalized();
    leg.lower_joint_axis = crankFrame(leg, q0).transpose() * rod;
    leg.upper_joint_axis = rod;  // platform frame = base frame orientation at home
  }
  m.actuator_limits.assign(6, ActuatorLimits{deg(-60), deg(90), 6.0, 60.0, 1.27});
  m.joint_limits = JointLimits{deg(40), deg(40)};
  m.platform = boxInertia(0.35, Vec3(0.26, 0.26, 0.006));
  m.payload = boxInertia(0.2, Vec3(0.1, 0.1, 0.05), Vec3(0, 0, 0.03));
  LegInertia li;
  li.lower_mass = 0.01;
  li.lower_com_distance = 0.015;
  li.lower_inertia = 0.01 * r * r / 12.0;
  li.upper_mass = 0.015;
  li.upper_com_distance = 0.055;
  li.upper_inertia = 0.015 * d * d / 12.0;
  m.leg_inertia.assign(6, li);
  m.characteristic_length = maxPlatformRadius(m);
  checkModelConsistency(m);
  return m;
}

// Arm angle of the lift at home.
inline constexpr double kLiftHomeArmDeg = -40.0;

// (d) 3-RSS lift after paper 002.
inline Model lift() {
  Model m;
  m.name = "test lift";
  m.family = Family::Rss3Lift;
  m.actuator_kind = ActuatorKind::Rotary;
  const double rb = 0.35, r = 0.30, d = 0.55, rp = 0.25, q0 = deg(kLiftHomeArmDeg);
  m.legs.resize(3);
  for (int i = 0; i < 3; ++i) {
    Leg& leg = m.legs[i];
    const Vec3 radial = onCircle(1.0, 120.0 * i);
    leg.base = rb * radial;
    leg.platform = rp * radial;
    leg.crank_u = -radial;
    leg.crank_v = Vec3::UnitZ();
    leg.crank_length = r;
    leg.rod_length = d;
  }
  // Home height: arm at q0, platform joint above the arm tip.
  const Leg& l0 = m.legs[0];
  const Vec3 tip0 = crankTip(l0, q0);
  const double h = (Vec3(l0.platform.x(), l0.platform.y(), 0) - Vec3(tip0.x(), tip0.y(), 0)).norm();
  m.home = makePose(0, 0, tip0.z() + std::sqrt(d * d - h * h), 0, 0, 0);
  for (Leg& leg : m.legs) {
    const Vec3 P = m.home.head<3>() + leg.platform;
    leg.crank_branch = 1;
    if (std::abs(crankAngle(leg, P, 1) - q0) > 1e-9) leg.crank_branch = -1;
    if (std::abs(crankAngle(leg, P, leg.crank_branch) - q0) > 1e-9)
      throw std::logic_error("lift test model: no branch gives the home arm angle");
    const Vec3 rod = (P - crankTip(leg, q0)).normalized();
    leg.lower_joint_axis = crankFrame(leg, q0).transpose() * rod;
    leg.upper_joint_axis = rod;
  }
  m.free_coordinates = {false, false, true, true, true, false};
  m.actuator_limits.assign(3, ActuatorLimits{deg(-60), deg(75), 1.5, 10.0, 900.0});
  m.joint_limits = JointLimits{0.0, 0.0};  // ball joints of the lift: not limited
  m.platform = boxInertia(30.0, Vec3(0.7, 0.7, 0.05));
  m.payload = boxInertia(40.3, Vec3(0.4, 0.4, 0.3), Vec3(0.02, -0.01, 0.15));
  LegInertia li;
  li.lower_mass = 10.0;
  li.lower_com_distance = 0.15;
  li.lower_inertia = 10.0 * r * r / 12.0;
  li.upper_mass = 5.0;
  li.upper_com_distance = 0.275;
  li.upper_inertia = 5.0 * d * d / 12.0;
  m.leg_inertia.assign(3, li);
  LiftDrive drive;
  drive.gear_ratio = 80.0;
  drive.efficiency = 0.85;
  drive.motor_viscous = 2e-4;
  drive.arm_viscous = 0.8;
  drive.breakaway_torque = 12.0;
  drive.breakaway_decay_time = 0.05;
  drive.motor_max_speed = 314.0;
  drive.motor_max_torque = 3.2;
  m.lift_drive = drive;
  m.characteristic_length = maxPlatformRadius(m);
  checkModelConsistency(m);
  return m;
}

// Test-name suffix of allFamilies()[i].
inline std::string familyTestName(int i) {
  static const char* const names[] = {"RegularHexapod", "IrregularHexapod", "Rss6", "Lift"};
  return names[i];
}

inline std::vector<Model> allFamilies() {
  return {regularHexapod(), irregularHexapod(), rss6(), lift()};
}

// Pose with only the model's free coordinates taken from `pose`.
inline Pose restrictToFree(const Model& m, Pose pose) {
  for (int i = 0; i < 6; ++i)
    if (!m.free_coordinates[i]) pose[i] = 0.0;
  return pose;
}

// Typical motion amplitudes per family (m, rad) for random poses around home.
inline Vec6 motionAmplitude(const Model& m) {
  switch (m.family) {
    case Family::Hexapod: {
      Vec6 a;
      a << 0.3, 0.3, 0.25, deg(12), deg(12), deg(15);
      return a;
    }
    case Family::Rss6: {
      Vec6 a;
      a << 0.015, 0.015, 0.012, deg(6), deg(6), deg(8);
      return a;
    }
    case Family::Rss3Lift: {
      Vec6 a;
      a << 0, 0, 0.12, deg(6), deg(6), 0;
      return a;
    }
  }
  return Vec6::Zero();
}

// Random pose around home, each free coordinate uniform in +-scale*amplitude.
inline Pose randomPoseNearHome(const Model& m, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec6 a = motionAmplitude(m);
  Pose p = m.home;
  for (int i = 0; i < 6; ++i) p[i] += scale * a[i] * u(rng);
  return restrictToFree(m, p);
}

}  // namespace stewart::test
