#include "engine/core/pose.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace stewart {

Mat3 rotationFromRpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  return rotationFromSinCos(sr, cr, sp, cp, sy, cy);
}

Vec3 rpyFromRotation(const Mat3& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double cp = std::cos(pitch);
  if (cp < 1e-12) {
    // Gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in roll.
    const double roll = std::atan2(-R(1, 2), R(1, 1));
    return Vec3(roll, pitch, 0.0);
  }
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

Mat3 angularVelocityMap(double /*roll*/, double pitch, double yaw) {
  // w = yaw' z + pitch' Rz(yaw) y + roll' Rz(yaw) Ry(pitch) x
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 E;
  E << cy * cp, -sy, 0,  //
      sy * cp, cy, 0,    //
      -sp, 0, 1;
  return E;
}

Mat3 angularVelocityMapDot(const Vec3& rpy, const Vec3& rpy_dot) {
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  const double pd = rpy_dot[1], yd = rpy_dot[2];
  Mat3 Ed;
  Ed << -sy * yd * cp - cy * sp * pd, -cy * yd, 0,  //
      cy * yd * cp - sy * sp * pd, -sy * yd, 0,     //
      -cp * pd, 0, 0;
  return Ed;
}

Twist twistFromPoseRates(const Pose& pose, const Vec6& rates) {
  Twist t;
  t.head<3>() = rates.head<3>();
  t.tail<3>() = angularVelocityMap(pose[kRoll], pose[kPitch], pose[kYaw]) * rates.tail<3>();
  return t;
}

Twist twistDotFromPoseRates(const Pose& pose, const Vec6& rates, const Vec6& accelerations) {
  Twist t;
  const Vec3 rpy = pose.tail<3>();
  const Vec3 rpy_dot = rates.tail<3>();
  t.head<3>() = accelerations.head<3>();
  t.tail<3>() = angularVelocityMap(rpy[0], rpy[1], rpy[2]) * accelerations.tail<3>() +
                angularVelocityMapDot(rpy, rpy_dot) * rpy_dot;
  return t;
}

Eigen::Isometry3d transformOf(const Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationOf(pose);
  T.translation() = pose.head<3>();
  return T;
}

Pose poseFromTransform(const Eigen::Isometry3d& T) {
  Pose p;
  p.head<3>() = T.translation();
  p.tail<3>() = rpyFromRotation(T.linear());
  return p;
}

const char* poseCoordinateName(int coordinate) {
  static constexpr const char* kNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  if (coordinate < 0 || coordinate > 5) throw std::out_of_range("pose coordinate " + std::to_string(coordinate));
  return kNames[coordinate];
}

double wrapAngle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a <= 0) a += kTwoPi;
  return a - std::numbers::pi;
}

}  // namespace stewart
