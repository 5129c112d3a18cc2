#include "engine/project/geometry_generators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace stewart::project_detail {

namespace {

constexpr double kThird = 2.0 * std::numbers::pi / 3.0;  // 120 deg

Vec3 onCircle(double radius, double angle, double z) {
  return Vec3(radius * std::cos(angle), radius * std::sin(angle), z);
}

// Unit horizontal tangent at `angle`, pointing towards increasing angle.
Vec3 tangent(double angle) {
  return Vec3(-std::sin(angle), std::cos(angle), 0.0);
}

}  // namespace

std::vector<Leg> hexapodLegs(const HexapodLayout& g) {
  std::vector<Leg> legs(6);
  const double third = kThird, sixth = kThird / 2.0;
  for (int j = 0; j < 3; ++j) {
    const double centre = j * third;
    Leg& first = legs[2 * j];
    Leg& second = legs[2 * j + 1];
    first.base = onCircle(g.base_radius, centre - g.base_pair_angle / 2 + g.base_rotation, g.base_joint_height);
    second.base = onCircle(g.base_radius, centre + g.base_pair_angle / 2 + g.base_rotation, g.base_joint_height);
    first.platform = onCircle(g.platform_radius, centre - sixth + g.platform_pair_angle / 2 + g.platform_rotation,
                              g.platform_joint_height);
    second.platform = onCircle(g.platform_radius, centre + sixth - g.platform_pair_angle / 2 + g.platform_rotation,
                               g.platform_joint_height);
  }
  return legs;
}

std::optional<double> crankAngle(const Leg& leg, const Vec3& P, int branch) {
  // |s - r (cos q u + sin q v)| = d  <=>  A cos q + B sin q = C
  const Vec3 s = P - leg.base;
  const double r = leg.crank_length, d = leg.rod_length;
  const double A = 2.0 * r * s.dot(leg.crank_u);
  const double B = 2.0 * r * s.dot(leg.crank_v);
  const double C = s.squaredNorm() + r * r - d * d;
  const double rho = std::hypot(A, B);
  if (rho == 0.0 || !(std::abs(C) <= rho)) return std::nullopt;
  return std::remainder(std::atan2(B, A) + branch * std::acos(C / rho), 2.0 * std::numbers::pi);
}

Rss6Geometry rss6Legs(const Rss6Layout& g) {
  Rss6Geometry out;
  out.legs.resize(6);
  const double base_half = std::asin(g.base_side_length / (2.0 * g.base_radius));
  const double platform_half = std::asin(g.platform_side_length / (2.0 * g.platform_radius));
  const Vec3 home_offset(0.0, 0.0, g.home_height);
  const double r = g.crank_length, q0 = g.home_crank_angle;
  for (int i = 0; i < 6; ++i) {
    const double side = (i % 2 == 0) ? -1.0 : 1.0;  // first leg of a pair sits at the smaller angle
    const double centre = (i / 2) * kThird;
    const double base_angle = centre + side * base_half;
    Leg& leg = out.legs[i];
    leg.base = onCircle(g.base_radius, base_angle, 0.0);
    leg.platform = onCircle(g.platform_radius, centre + side * platform_half + g.platform_rotation, 0.0);
    leg.crank_u = side * tangent(base_angle);  // away from the pair centre
    leg.crank_v = Vec3::UnitZ();
    leg.crank_length = r;
    leg.rod_length = g.rod_length;
    const Vec3 tip = leg.base + r * std::cos(q0) * leg.crank_u;
    const Vec3 joint = leg.platform + home_offset;
    out.horizontal_reach = std::max(out.horizontal_reach, std::hypot(joint.x() - tip.x(), joint.y() - tip.y()));
  }
  // By symmetry every leg needs the same servo height; the widest reach decides.
  const double d = g.rod_length, h = out.horizontal_reach;
  out.rod_reaches = d >= h;
  if (!out.rod_reaches) return out;
  out.servo_height = g.home_height - r * std::sin(q0) - std::sqrt(d * d - h * h);
  for (Leg& leg : out.legs) {
    leg.base.z() = out.servo_height;
    const Vec3 joint = leg.platform + home_offset;
    // Pick the branch whose IK reproduces the home crank angle.
    const auto miss = [&](int branch) {
      const auto q = crankAngle(leg, joint, branch);
      return q ? std::abs(std::remainder(*q - q0, 2 * std::numbers::pi)) : std::numeric_limits<double>::infinity();
    };
    leg.crank_branch = miss(1) <= miss(-1) ? 1 : -1;
  }
  return out;
}

std::vector<Leg> liftLegs(const LiftLayout& g) {
  std::vector<Leg> legs(3);
  for (int i = 0; i < 3; ++i) {
    const double angle = i * kThird;
    Leg& leg = legs[i];
    leg.base = onCircle(g.pivot_radius, angle, g.pivot_height);
    leg.platform = onCircle(g.platform_radius, angle, g.platform_joint_height);
    const Vec3 radial(std::cos(angle), std::sin(angle), 0.0);
    leg.crank_u = g.arms_inward ? Vec3(-radial) : radial;
    leg.crank_v = Vec3::UnitZ();
    leg.crank_length = g.arm_length;
    leg.rod_length = g.rod_length;
  }
  return legs;
}

void setNeutralJointAxes(Leg& leg, bool rotary, const Pose& home, double q_home) {
  const Mat3 R = rotationOf(home);
  const Vec3 upper = home.head<3>() + R * leg.platform;
  if (!rotary) {
    const Vec3 dir = (upper - leg.base).normalized();
    leg.lower_joint_axis = dir;
    leg.upper_joint_axis = R.transpose() * dir;
    return;
  }
  const Vec3 dir = (upper - crankTip(leg, q_home)).normalized();
  // The crank frame (u, v, u x v) turned by q_home about u x v.
  const double c = std::cos(q_home), s = std::sin(q_home);
  const Vec3 u = c * leg.crank_u + s * leg.crank_v;
  const Vec3 v = -s * leg.crank_u + c * leg.crank_v;
  const Vec3 w = leg.crank_u.cross(leg.crank_v);
  leg.lower_joint_axis = Vec3(dir.dot(u), dir.dot(v), dir.dot(w)).normalized();
  leg.upper_joint_axis = R.transpose() * dir;
}

std::optional<double> actuatorAt(const Leg& leg, bool rotary, const Pose& pose) {
  const Vec3 P = pose.head<3>() + rotationOf(pose) * leg.platform;
  if (!rotary) return (P - leg.base).norm();
  return crankAngle(leg, P, leg.crank_branch);
}

}  // namespace stewart::project_detail
