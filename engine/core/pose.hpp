#pragma once
// Poses and rotations. Conventions (used everywhere in the engine):
//   pose = (x, y, z, roll, pitch, yaw) of the platform frame relative to the
//   base frame, metres and radians, R = Rz(yaw) * Ry(pitch) * Rx(roll).
//   A twist is (v, w): the velocity of the platform frame origin and the
//   angular velocity, both expressed in the base frame.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stewart {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// x, y, z [m], roll, pitch, yaw [rad].
using Pose = Vec6;
// v [m/s] then w [rad/s], base frame.
using Twist = Vec6;

enum PoseIndex { kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

inline Pose makePose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose p;
  p << x, y, z, roll, pitch, yaw;
  return p;
}

// R = Rz(yaw) Ry(pitch) Rx(roll) from the sines and cosines of roll, pitch, yaw.
inline Mat3 rotationFromSinCos(double sr, double cr, double sp, double cp, double sy, double cy) {
  Mat3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

// R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rotationFromRpy(double roll, double pitch, double yaw);
inline Mat3 rotationOf(const Pose& pose) {
  return rotationFromRpy(pose[kRoll], pose[kPitch], pose[kYaw]);
}

// Inverse of rotationFromRpy; pitch in [-pi/2, pi/2].
Vec3 rpyFromRotation(const Mat3& R);

// E such that w = E(rpy) * d(rpy)/dt for R = Rz Ry Rx (base-frame angular velocity).
Mat3 angularVelocityMap(double roll, double pitch, double yaw);

// Time derivative of angularVelocityMap along rpy_dot (for accelerations).
Mat3 angularVelocityMapDot(const Vec3& rpy, const Vec3& rpy_dot);

// Twist from pose coordinate rates (x', y', z', roll', pitch', yaw').
Twist twistFromPoseRates(const Pose& pose, const Vec6& pose_rates);

// Twist derivative (a, alpha) from pose coordinate rates and their derivatives.
Twist twistDotFromPoseRates(const Pose& pose, const Vec6& pose_rates, const Vec6& pose_accelerations);

// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

// Homogeneous transform of a pose.
Eigen::Isometry3d transformOf(const Pose& pose);

// Pose from a transform (rpy by rpyFromRotation).
Pose poseFromTransform(const Eigen::Isometry3d& T);

// "x", "y", "z", "roll", "pitch", "yaw" for coordinate 0..5 (throws
// std::out_of_range otherwise).
const char* poseCoordinateName(int coordinate);

// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

}  // namespace stewart
