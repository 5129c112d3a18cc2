#pragma once
// Per-leg closure helpers shared by the kinematics sources (internal header).

#include <cmath>
#include <limits>
#include <vector>

#include "engine/kinematics/kinematics.hpp"

namespace stewart::detail {

// Solves one leg for its actuator coordinate, given the platform joint P in the
// base frame. Returns false (q = NaN) if a rotary leg cannot close.
inline bool solveLeg(const Model& model, const Leg& leg, const Vec3& P, double& q) {
  const Vec3 s = P - leg.base;
  if (!model.isRotary()) {
    q = s.norm();
    return true;
  }
  // |s - r (cos q u + sin q v)|^2 = d^2  <=>  A cos q + B sin q = C
  const double r = leg.crank_length, d = leg.rod_length;
  const double A = 2.0 * r * s.dot(leg.crank_u);
  const double B = 2.0 * r * s.dot(leg.crank_v);
  const double C = s.squaredNorm() + r * r - d * d;
  const double rho = std::hypot(A, B);
  if (!(std::abs(C) <= rho) || rho == 0.0) {
    q = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  q = std::remainder(std::atan2(B, A) + leg.crank_branch * std::acos(C / rho), 2.0 * M_PI);
  return true;
}

// Lower end of the leg (U joint for prismatic legs, crank tip for rotary legs).
inline Vec3 lowerJoint(const Model& model, const Leg& leg, double q) {
  return model.isRotary() ? crankTip(leg, q) : leg.base;
}

// Crank tip velocity per unit crank rate, dc/dq.
inline Vec3 crankTipRate(const Leg& leg, double q) {
  return leg.crank_length * (-std::sin(q) * leg.crank_u + std::cos(q) * leg.crank_v);
}

// Lower joint's neutral axis in the base frame (the crank frame turns with q).
inline Vec3 lowerAxisInBase(const Model& model, const Leg& leg, double q) {
  if (!model.isRotary()) return leg.lower_joint_axis;
  const double c = std::cos(q), s = std::sin(q);
  const Vec3 u = c * leg.crank_u + s * leg.crank_v;
  const Vec3 v = -s * leg.crank_u + c * leg.crank_v;
  const Vec3 w = leg.crank_u.cross(leg.crank_v);
  const Vec3& a = leg.lower_joint_axis;
  return a.x() * u + a.y() * v + a.z() * w;
}

// Every limit violated at `pose` with actuator coordinates q (NaN = leg open):
// fixed coordinates, actuator ranges, joint cones, the motion limits' pose
// range and condition bound. Serial axes are not included.
void appendLimitViolations(const Model& model, const Pose& pose, const VecN& q, std::vector<LimitViolation>& out);
// The motion limits' pose range and condition bound alone.
void appendMotionLimitViolations(const Model& model, const Pose& pose, std::vector<LimitViolation>& out);

// Leg-closure residuals |P_i - c_i(q_i)| - d_i(q_i) [m] and, if J is given,
// their derivatives with respect to the platform twist (n x 6).
inline void closureResiduals(const Model& model, const Pose& pose, const VecN& q, VecN& r, MatN6* J) {
  const Mat3 R = rotationOf(pose);
  const Vec3 t = pose.head<3>();
  const int n = model.legCount();
  r.resize(n);
  if (J) J->resize(n, 6);
  for (int i = 0; i < n; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 rp = R * leg.platform;
    const Vec3 s = t + rp - lowerJoint(model, leg, q[i]);
    const double len = s.norm();
    r[i] = len - (model.isRotary() ? leg.rod_length : q[i]);
    if (J) {
      const Vec3 n_hat = s / len;
      J->row(i).head<3>() = n_hat.transpose();
      J->row(i).tail<3>() = rp.cross(n_hat).transpose();
    }
  }
}

}  // namespace stewart::detail
