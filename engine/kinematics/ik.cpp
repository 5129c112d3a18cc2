// Inverse kinematics with limit reports.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/leg_closure.hpp"

namespace stewart {

namespace {

constexpr const char* kCoordinateNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

// Fixed coordinates must be zero to this tolerance (m or rad).
constexpr double kFixedCoordinateTolerance = 1e-12;

std::string formatValue(double v, bool angle) {
  char buf[64];
  if (angle)
    std::snprintf(buf, sizeof buf, "%.4f rad (%.3f deg)", v, v * 180.0 / std::numbers::pi);
  else
    std::snprintf(buf, sizeof buf, "%.6f m", v);
  return buf;
}

double coneAngle(const Vec3& direction, const Vec3& axis) {
  return std::acos(std::clamp(direction.dot(axis), -1.0, 1.0));
}

void checkRange(LimitViolation::Kind kind, int index, double value, double lo, double hi,
                std::vector<LimitViolation>& out) {
  if (value < lo) out.push_back({kind, index, value, lo});
  if (value > hi) out.push_back({kind, index, value, hi});
}

}  // namespace

const char* violationKindName(LimitViolation::Kind kind) {
  switch (kind) {
    case LimitViolation::Kind::Unreachable:
      return "unreachable";
    case LimitViolation::Kind::Stroke:
      return "stroke";
    case LimitViolation::Kind::ActuatorAngle:
      return "actuator_angle";
    case LimitViolation::Kind::LowerCone:
      return "lower_cone";
    case LimitViolation::Kind::UpperCone:
      return "upper_cone";
    case LimitViolation::Kind::FixedCoordinate:
      return "fixed_coordinate";
    case LimitViolation::Kind::SerialAxisRange:
      return "serial_axis_range";
    case LimitViolation::Kind::PoseRange:
      return "pose_range";
    case LimitViolation::Kind::ConditionNumber:
      return "condition_number";
  }
  return "?";
}

std::string LimitViolation::describe() const {
  const bool above = value > limit;
  switch (kind) {
    case Kind::Unreachable:
      return "leg " + std::to_string(index + 1) + " cannot close: the platform joint is " + formatValue(value, false) +
             " from the " + (above ? "nearest" : "farthest") + " crank-tip position, " + (above ? "more" : "less") +
             " than the rod length " + formatValue(limit, false);
    case Kind::Stroke:
      return "leg " + std::to_string(index + 1) + " stroke " + formatValue(value, false) +
             (above ? " above max " : " below min ") + formatValue(limit, false);
    case Kind::ActuatorAngle:
      return "leg " + std::to_string(index + 1) + " crank angle " + formatValue(value, true) +
             (above ? " above max " : " below min ") + formatValue(limit, true);
    case Kind::LowerCone:
      return "leg " + std::to_string(index + 1) + " lower joint cone angle " + formatValue(value, true) +
             " above max " + formatValue(limit, true);
    case Kind::UpperCone:
      return "leg " + std::to_string(index + 1) + " upper joint cone angle " + formatValue(value, true) +
             " above max " + formatValue(limit, true);
    case Kind::FixedCoordinate:
      return std::string("coordinate ") + kCoordinateNames[index] + " = " + formatValue(value, index >= 3) +
             " but this platform cannot move it (must be 0)";
    case Kind::SerialAxisRange:
      return "serial axis " + std::to_string(index + 1) + " angle " + formatValue(value, true) +
             (above ? " above max " : " below min ") + formatValue(limit, true);
    case Kind::PoseRange:
      return std::string(kCoordinateNames[index]) + " " + formatValue(value, index >= 3) + " from home" +
             (above ? " above the motion limit max " : " below the motion limit min ") + formatValue(limit, index >= 3);
    case Kind::ConditionNumber: {
      char buf[128];
      std::snprintf(buf, sizeof buf, "Jacobian condition number %.4g above the motion limit %.4g", value, limit);
      return buf;
    }
  }
  return "?";
}

Pose offsetFromHome(const Model& model, const Pose& pose) {
  Pose offset = pose - model.home;
  for (int c = 3; c < 6; ++c) offset[c] = wrapAngle(offset[c]);
  return offset;
}

bool actuatorCoordinates(const Model& model, const Pose& pose, VecN& q) {
  const Mat3 R = rotationOf(pose);
  const Vec3 t = pose.head<3>();
  q.resize(model.legCount());
  bool ok = true;
  for (int i = 0; i < model.legCount(); ++i) {
    const Leg& leg = model.legs[i];
    ok = detail::solveLeg(model, leg, t + R * leg.platform, q[i]) && ok;
  }
  return ok;
}

void jointConeAngles(const Model& model, const Pose& pose, const VecN& q, VecN& lower, VecN& upper) {
  const Mat3 R = rotationOf(pose);
  const Vec3 t = pose.head<3>();
  const int n = model.legCount();
  lower.resize(n);
  upper.resize(n);
  for (int i = 0; i < n; ++i) {
    const Leg& leg = model.legs[i];
    if (std::isnan(q[i])) {
      lower[i] = upper[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const Vec3 dir = (t + R * leg.platform - detail::lowerJoint(model, leg, q[i])).normalized();
    lower[i] = coneAngle(dir, detail::lowerAxisInBase(model, leg, q[i]));
    upper[i] = coneAngle(dir, R * leg.upper_joint_axis);
  }
}

namespace {

// A rotary leg fails to close when the rod length lies outside the range of
// distances from the platform joint to the crank-tip circle. Reports the
// violated end of that range as the value and the rod length as the limit.
void addUnreachable(const Model& model, const Pose& pose, int i, std::vector<LimitViolation>& out) {
  const Leg& leg = model.legs[i];
  const Vec3 s = pose.head<3>() + rotationOf(pose) * leg.platform - leg.base;
  const double in_plane = std::hypot(s.dot(leg.crank_u), s.dot(leg.crank_v));
  const double out_of_plane = s.dot(leg.crank_u.cross(leg.crank_v));
  const double nearest = std::hypot(in_plane - leg.crank_length, out_of_plane);
  const double farthest = std::hypot(in_plane + leg.crank_length, out_of_plane);
  const double value = nearest > leg.rod_length ? nearest : farthest;
  out.push_back({LimitViolation::Kind::Unreachable, i, value, leg.rod_length});
}

}  // namespace

namespace detail {

void appendLimitViolations(const Model& model, const Pose& pose, const VecN& q, std::vector<LimitViolation>& out) {
  for (int c = 0; c < 6; ++c) {
    if (!model.free_coordinates[c] && std::abs(pose[c]) > kFixedCoordinateTolerance)
      out.push_back({LimitViolation::Kind::FixedCoordinate, c, pose[c], 0.0});
  }
  VecN lower, upper;
  jointConeAngles(model, pose, q, lower, upper);
  const auto range_kind = model.isRotary() ? LimitViolation::Kind::ActuatorAngle : LimitViolation::Kind::Stroke;
  for (int i = 0; i < model.legCount(); ++i) {
    if (std::isnan(q[i])) {
      addUnreachable(model, pose, i, out);
      continue;
    }
    const ActuatorLimits& lim = model.actuator_limits[i];
    checkRange(range_kind, i, q[i], lim.min, lim.max, out);
    if (model.joint_limits.lower_cone_max > 0 && lower[i] > model.joint_limits.lower_cone_max)
      out.push_back({LimitViolation::Kind::LowerCone, i, lower[i], model.joint_limits.lower_cone_max});
    if (model.joint_limits.upper_cone_max > 0 && upper[i] > model.joint_limits.upper_cone_max)
      out.push_back({LimitViolation::Kind::UpperCone, i, upper[i], model.joint_limits.upper_cone_max});
  }
  appendMotionLimitViolations(model, pose, out);
}

void appendMotionLimitViolations(const Model& model, const Pose& pose, std::vector<LimitViolation>& out) {
  const MotionLimits& ml = model.motion_limits;
  if (ml.anyRange()) {
    const Pose offset = offsetFromHome(model, pose);
    for (int c = 0; c < 6; ++c)
      if (ml.rangeLimited(c)) checkRange(LimitViolation::Kind::PoseRange, c, offset[c], ml.min[c], ml.max[c], out);
  }
  if (ml.max_condition_number > 0.0) {
    const double condition = jacobianConditionNumber(model, pose);
    // A pose where a leg cannot close has an infinite condition number; its
    // Unreachable violation already says so.
    if (std::isfinite(condition) && condition > ml.max_condition_number)
      out.push_back({LimitViolation::Kind::ConditionNumber, 0, condition, ml.max_condition_number});
  }
}

}  // namespace detail

IkResult inverseKinematics(const Model& model, const Pose& pose, std::span<const double> axis_angles) {
  IkResult result;
  result.reachable = actuatorCoordinates(model, pose, result.actuators);
  detail::appendLimitViolations(model, pose, result.actuators, result.violations);
  result.axis_angles.assign(axis_angles.begin(), axis_angles.end());
  for (size_t k = 0; k < axis_angles.size() && k < model.serial_axes.size(); ++k) {
    const SerialAxis& axis = model.serial_axes[k];
    if (!axis.endless)
      checkRange(LimitViolation::Kind::SerialAxisRange, static_cast<int>(k), axis_angles[k], axis.min, axis.max,
                 result.violations);
  }
  return result;
}

}  // namespace stewart
