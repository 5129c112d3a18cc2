#pragma once
// Internal to engine/optimization: the functions the optimiser differentiates,
// as templates on the scalar type (double, or Eigen's AutoDiffScalar): leg
// lengths and their rates from pose coordinates and their rates, joint cone
// cosines, and the objective's quantity from the serial-chain Newton-Euler.

#include <cmath>

#include "engine/dynamics/serial_chain.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/load_case.hpp"
#include "engine/optimization/worst_case.hpp"

namespace stewart::optimization_detail {

// Leg lengths, their rates and accelerations of the 6-UPS hexapod moving as
// `m` (the leg runs from the base joint to the platform joint; the actuator
// coordinate is its length).
template <typename S>
void legMotionT(const Model& model, const ChainPlatformMotion<S>& m, Vec6T<S>& q, Vec6T<S>& qd, Vec6T<S>& qdd) {
  using std::sqrt;
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3T<S> rp = m.rotation * detail::toScalar<S>(leg.platform);
    const Vec3T<S> l = m.origin + rp - detail::toScalar<S>(leg.base);
    const Vec3T<S> ld = m.velocity + m.angular_velocity.cross(rp);
    const Vec3T<S> ldd =
        m.acceleration + m.angular_acceleration.cross(rp) + m.angular_velocity.cross(m.angular_velocity.cross(rp));
    q[i] = sqrt(l.dot(l));
    qd[i] = l.dot(ld) / q[i];
    qdd[i] = (ld.dot(ld) + l.dot(ldd) - qd[i] * qd[i]) / q[i];
  }
}

// Leg lengths and the cosines of the lower (base) and upper (platform) joint
// cone angles at pose coordinates p.
template <typename S>
void legLengthsAndConeCosinesT(const Model& model, const Vec6T<S>& p, Vec6T<S>& q, Vec6T<S>& lower_cos,
                               Vec6T<S>& upper_cos) {
  using std::sqrt;
  const Mat3T<S> R = detail::rotationFromRpyT<S>(p[3], p[4], p[5]);
  const Vec3T<S> t = p.template head<3>();
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3T<S> l = t + R * detail::toScalar<S>(leg.platform) - detail::toScalar<S>(leg.base);
    q[i] = sqrt(l.dot(l));
    const Vec3T<S> dir = l / q[i];
    lower_cos[i] = dir.dot(detail::toScalar<S>(leg.lower_joint_axis));
    upper_cos[i] = dir.dot(R * detail::toScalar<S>(leg.upper_joint_axis));
  }
}

// The hexapod's Jacobian made dimensionally homogeneous as analyzeJacobian
// does for a 6-DOF model: rows [s_i, (R p_i) x s_i / L], s_i the unit leg
// direction and L the characteristic length (leg rates per unit twist, the
// rotation measured as the speed of a point at L).
template <typename S>
Eigen::Matrix<S, 6, 6> homogenisedJacobianT(const Model& model, const Vec6T<S>& p) {
  using std::sqrt;
  const Mat3T<S> R = detail::rotationFromRpyT<S>(p[3], p[4], p[5]);
  const Vec3T<S> t = p.template head<3>();
  const S length(model.characteristic_length);
  Eigen::Matrix<S, 6, 6> J;
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3T<S> rp = R * detail::toScalar<S>(leg.platform);
    const Vec3T<S> l = t + rp - detail::toScalar<S>(leg.base);
    const Vec3T<S> s = l / sqrt(l.dot(l));
    J.row(i).template head<3>() = s.transpose();
    J.row(i).template tail<3>() = (rp.cross(s) / length).transpose();
  }
  return J;
}

// The load frame's orientation, origin, angular velocity and acceleration and
// origin acceleration (base frame).
template <typename S>
struct FrameMotionT {
  Mat3T<S> rotation;
  Vec3T<S> origin, angular_velocity, angular_acceleration, origin_acceleration;
};

template <typename S>
FrameMotionT<S> loadFrameMotionT(int frame, const ChainPlatformMotion<S>& platform, const SerialChainResult<S>& chain) {
  if (frame < 0)
    return {platform.rotation, platform.origin, platform.angular_velocity, platform.angular_acceleration,
            platform.acceleration};
  const ChainAxisLoad<S>& a = chain.axes[frame];
  return {a.joint_rotation, a.joint_origin, a.angular_velocity, a.angular_acceleration, a.origin_acceleration};
}

// The wrench through the load case's cut about its point, in its frame:
// (fx, fy, fz, mx, my, mz).
template <typename S>
Vec6T<S> loadWrenchT(const LoadCase& load, const ChainPlatformMotion<S>& platform, const SerialChainResult<S>& chain) {
  const ChainAxisLoad<S>& cut = chain.axes[load.cut_axis];
  const FrameMotionT<S> f = loadFrameMotionT(load.frame, platform, chain);
  const Vec3T<S> point = f.origin + f.rotation * detail::toScalar<S>(load.point);
  const Vec3T<S> moment = cut.interface.moment + (cut.joint_origin - point).cross(cut.interface.force);
  Vec6T<S> w;
  w.template head<3>() = f.rotation.transpose() * cut.interface.force;
  w.template tail<3>() = f.rotation.transpose() * moment;
  return w;
}

// The objective's quantity (no sign applied).
template <typename S>
S objectiveValueT(const WorstCaseObjective& objective, const ChainPlatformMotion<S>& platform,
                  const SerialChainResult<S>& chain) {
  if (objective.kind == WorstCaseObjective::Kind::AxisTorque) return chain.axes[objective.axis].joint_torque;
  return loadWrenchT(objective.load, platform, chain)[objective.load.component];
}

}  // namespace stewart::optimization_detail
