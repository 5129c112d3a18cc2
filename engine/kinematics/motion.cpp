// Actuator velocities and accelerations from platform motion.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/leg_closure.hpp"

namespace stewart {

bool actuatorMotion(const Model& model, const Pose& pose, const Twist& twist, const Twist& twist_dot, VecN& q, VecN& qd,
                    VecN& qdd) {
  const int n = model.legCount();
  qd.resize(n);
  qdd.resize(n);
  if (!actuatorCoordinates(model, pose, q)) return false;
  const Mat3 R = rotationOf(pose);
  const Vec3 v = twist.head<3>(), w = twist.tail<3>();
  const Vec3 a = twist_dot.head<3>(), alpha = twist_dot.tail<3>();
  for (int i = 0; i < n; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 rp = R * leg.platform;
    const Vec3 P = pose.head<3>() + rp;
    const Vec3 Pd = v + w.cross(rp);
    const Vec3 Pdd = a + alpha.cross(rp) + w.cross(w.cross(rp));
    if (!model.isRotary()) {
      // q = |s|, s = P - b:  q qd = s.Pd,  q qdd + qd^2 = |Pd|^2 + s.Pdd
      const Vec3 s = P - leg.base;
      qd[i] = s.dot(Pd) / q[i];
      qdd[i] = (Pd.squaredNorm() + s.dot(Pdd) - qd[i] * qd[i]) / q[i];
      continue;
    }
    // |P - c(q)|^2 = d^2 differentiated once and twice in time.
    const Vec3 s = P - crankTip(leg, q[i]);
    const Vec3 c1 = detail::crankTipRate(leg, q[i]);
    const Vec3 c2 = -leg.crank_length * (std::cos(q[i]) * leg.crank_u + std::sin(q[i]) * leg.crank_v);
    const double den = s.dot(c1);
    if (std::abs(den) < 1e-12 * s.norm() * c1.norm()) return false;  // serial singularity
    qd[i] = s.dot(Pd) / den;
    qdd[i] = ((Pd - c1 * qd[i]).squaredNorm() + s.dot(Pdd - c2 * qd[i] * qd[i])) / den;
  }
  return true;
}

ActuatorTrajectory actuatorTrajectory(const Model& model, std::span<const double> times, std::span<const Pose> poses) {
  assert(times.size() == poses.size() && times.size() >= 3);
  const int m = static_cast<int>(times.size());
  const int n = model.legCount();
  ActuatorTrajectory out;
  out.time.assign(times.begin(), times.end());
  out.position.resize(m, n);
  out.velocity.resize(m, n);
  out.acceleration.resize(m, n);
  VecN q;
  for (int k = 0; k < m; ++k) {
    if (!actuatorCoordinates(model, poses[k], q)) out.unreachable_samples.push_back(k);
    out.position.row(k) = q.transpose();
  }
  // Three-point Lagrange derivatives on a non-uniform grid; at the ends the
  // stencil of the nearest interior point is used (second order for velocity,
  // first order for acceleration there).
  for (int k = 0; k < m; ++k) {
    const ThreePointWeights w = threePointWeights(times, k);
    const int c = w.centre;
    out.velocity.row(k) =
        w.first[0] * out.position.row(c - 1) + w.first[1] * out.position.row(c) + w.first[2] * out.position.row(c + 1);
    out.acceleration.row(k) = w.second[0] * out.position.row(c - 1) + w.second[1] * out.position.row(c) +
                              w.second[2] * out.position.row(c + 1);
  }
  return out;
}

ThreePointWeights threePointWeights(std::span<const double> times, int k) {
  const int m = static_cast<int>(times.size());
  assert(m >= 3 && k >= 0 && k < m);
  ThreePointWeights w;
  w.centre = std::clamp(k, 1, m - 2);
  const int c = w.centre;
  const double t0 = times[c - 1], t1 = times[c], t2 = times[c + 1], t = times[k];
  // Derivatives of the Lagrange basis polynomials at t.
  w.first[0] = ((t - t1) + (t - t2)) / ((t0 - t1) * (t0 - t2));
  w.first[1] = ((t - t0) + (t - t2)) / ((t1 - t0) * (t1 - t2));
  w.first[2] = ((t - t0) + (t - t1)) / ((t2 - t0) * (t2 - t1));
  w.second[0] = 2.0 / ((t0 - t1) * (t0 - t2));
  w.second[1] = 2.0 / ((t1 - t0) * (t1 - t2));
  w.second[2] = 2.0 / ((t2 - t0) * (t2 - t1));
  return w;
}

}  // namespace stewart
