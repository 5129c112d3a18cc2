#pragma once
// Recursive Newton-Euler (Luh, Walker, Paul 1980) for the hexapod's serial
// axes on the moving platform, as a function template on the scalar type so
// that the same code runs with double (inverseDynamics, mechanicalEnergy) and
// with Eigen::AutoDiffScalar (derivatives of the axis torques with respect to
// trajectory parameters). Everything is in the base frame; moments are about
// the stated points.
//
// Chain (as serialAxisFrame in engine/model/model.cpp): axis k's joint frame
// is its parent's frame (the platform frame for axis 0, axis k-1's joint
// frame otherwise) times SerialAxis::frame_on_parent times a rotation by the
// axis angle about the local z axis, which is the joint axis. Axis k's moving
// body (SerialAxis::moving) is given in that joint frame, and so is the cabin
// (Model::cabin), which turns with the last axis.
//
// Simplifications (the same in the energy): the motor and gear rotors count
// only through their inertia reflected to the axis side, driven by the
// relative motion: a torque reflectedInertia() x relative acceleration added
// to the joint torque and a kinetic energy 1/2 reflectedInertia() x relative
// rate^2; the rotors' gyroscopic moments and their reaction on the parent are
// neglected. Joints are frictionless.
//
// The scalar type only needs what Eigen's AutoDiffScalar offers: +, -, *, /,
// and sin, cos found by argument-dependent lookup. Model data (double) are
// converted with Scalar(x).

#include <Eigen/Core>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"

namespace stewart {

template <typename Scalar>
using Vec3T = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Mat3T = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar>
using Vec6T = Eigen::Matrix<Scalar, 6, 1>;

// Force and moment about a stated point, base frame.
template <typename Scalar>
struct WrenchT {
  Vec3T<Scalar> force = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> moment = Vec3T<Scalar>::Zero();
};

// Motion of the platform frame, base frame: rotation R, origin t, velocity v
// and acceleration a of the origin, angular velocity w and acceleration alpha
// (the twist and twist derivative of engine/core/pose.hpp).
template <typename Scalar>
struct ChainPlatformMotion {
  Mat3T<Scalar> rotation = Mat3T<Scalar>::Identity();
  Vec3T<Scalar> origin = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> velocity = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> angular_velocity = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> acceleration = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> angular_acceleration = Vec3T<Scalar>::Zero();
};

// Loads on serial axis k (compare SerialAxisLoad in inverse_dynamics.hpp).
template <typename Scalar>
struct ChainAxisLoad {
  Scalar joint_torque = Scalar(0);  // N m at the axis side of the gear, incl. reflected inertia
  WrenchT<Scalar> interface;        // parent on the axis's moving body, about joint_origin
  Vec3T<Scalar> joint_origin = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> joint_axis = Vec3T<Scalar>::UnitZ();
  // Motion of the axis's joint frame (after the axis rotation), base frame:
  // orientation, angular velocity and acceleration, and the acceleration of
  // its origin (load cases report accelerations of points on these bodies).
  Mat3T<Scalar> joint_rotation = Mat3T<Scalar>::Identity();
  Vec3T<Scalar> angular_velocity = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> angular_acceleration = Vec3T<Scalar>::Zero();
  Vec3T<Scalar> origin_acceleration = Vec3T<Scalar>::Zero();
};

template <typename Scalar>
struct SerialChainResult {
  std::vector<ChainAxisLoad<Scalar>> axes;  // one per serial axis, model order
  // Wrench the chain exerts on the platform, about the platform origin.
  WrenchT<Scalar> on_platform;
  Scalar kinetic_energy = Scalar(0);    // J: bodies, cabin, reflected rotor inertia
  Scalar potential_energy = Scalar(0);  // J: -m g . com (zero at the base origin)
};

namespace detail {

// R = Rz(yaw) Ry(pitch) Rx(roll), any scalar type.
template <typename Scalar>
Mat3T<Scalar> rotationFromRpyT(const Scalar& roll, const Scalar& pitch, const Scalar& yaw) {
  using std::cos;
  using std::sin;
  const Scalar cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
  Mat3T<Scalar> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

template <typename Scalar>
Vec3T<Scalar> toScalar(const Vec3& v) {
  return Vec3T<Scalar>(Scalar(v.x()), Scalar(v.y()), Scalar(v.z()));
}

template <typename Scalar>
Mat3T<Scalar> toScalar(const Mat3& m) {
  Mat3T<Scalar> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = Scalar(m(r, c));
  return out;
}

template <typename Scalar>
Scalar valueOr(const std::vector<Scalar>& values, std::size_t k) {
  return k < values.size() ? values[k] : Scalar(0);
}

}  // namespace detail

// Platform motion from pose coordinates (x, y, z, roll, pitch, yaw) and their
// first and second time derivatives, any scalar type (the templated form of
// twistFromPoseRates / twistDotFromPoseRates of engine/core/pose.hpp).
template <typename Scalar>
ChainPlatformMotion<Scalar> chainPlatformMotionFromPoseRates(const Vec6T<Scalar>& pose, const Vec6T<Scalar>& rates,
                                                             const Vec6T<Scalar>& accelerations) {
  using std::cos;
  using std::sin;
  ChainPlatformMotion<Scalar> m;
  m.rotation = detail::rotationFromRpyT<Scalar>(pose[3], pose[4], pose[5]);
  m.origin = pose.template head<3>();
  m.velocity = rates.template head<3>();
  m.acceleration = accelerations.template head<3>();
  // w = E(rpy) rpy', E = [Rz Ry x, Rz y, z] (angularVelocityMap).
  const Scalar cp = cos(pose[4]), sp = sin(pose[4]), cy = cos(pose[5]), sy = sin(pose[5]);
  const Scalar zero(0), one(1);
  Mat3T<Scalar> E;
  E << cy * cp, -sy, zero,  //
      sy * cp, cy, zero,    //
      -sp, zero, one;
  const Scalar pd = rates[4], yd = rates[5];
  Mat3T<Scalar> Ed;
  Ed << -sy * yd * cp - cy * sp * pd, -cy * yd, zero,  //
      cy * yd * cp - sy * sp * pd, -sy * yd, zero,     //
      -cp * pd, zero, zero;
  const Vec3T<Scalar> rpy_dot = rates.template tail<3>();
  m.angular_velocity = E * rpy_dot;
  m.angular_acceleration = E * accelerations.template tail<3>() + Ed * rpy_dot;
  return m;
}

// The double form from a pose, a twist and its derivative.
inline ChainPlatformMotion<double> chainPlatformMotion(const Pose& pose, const Twist& twist, const Twist& twist_dot) {
  ChainPlatformMotion<double> m;
  m.rotation = rotationOf(pose);
  m.origin = pose.head<3>();
  m.velocity = twist.head<3>();
  m.angular_velocity = twist.tail<3>();
  m.acceleration = twist_dot.head<3>();
  m.angular_acceleration = twist_dot.tail<3>();
  return m;
}

// Recursive Newton-Euler over `axes` (parent to child) with `cabin` on the
// last one, carried by the platform moving as `platform`. angle, velocity and
// acceleration hold one value per axis (rad, rad/s, rad/s^2, relative to the
// parent); an empty vector means 0 for every axis. gravity [m/s^2], base
// frame. No axes: every output is zero (the cabin needs an axis to sit on).
template <typename Scalar>
SerialChainResult<Scalar> serialChainDynamics(const std::vector<SerialAxis>& axes, const RigidBodyInertia& cabin,
                                              const ChainPlatformMotion<Scalar>& platform,
                                              const std::vector<Scalar>& angle, const std::vector<Scalar>& velocity,
                                              const std::vector<Scalar>& acceleration, const Vec3& gravity) {
  using std::cos;
  using std::sin;
  using V3 = Vec3T<Scalar>;
  using M3 = Mat3T<Scalar>;
  const std::size_t n = axes.size();
  assert(angle.empty() || angle.size() == n);
  assert(velocity.empty() || velocity.size() == n);
  assert(acceleration.empty() || acceleration.size() == n);

  SerialChainResult<Scalar> out;
  out.axes.resize(n);
  if (n == 0) return out;
  const V3 g = detail::toScalar<Scalar>(gravity);
  const Scalar half(0.5);

  // Inertial-minus-gravity wrench each moving body needs, about its joint origin.
  std::vector<V3> body_force(n), body_moment(n);

  // Parent state: the platform.
  M3 R_parent = platform.rotation;
  V3 o_parent = platform.origin;
  V3 v_parent = platform.velocity, a_parent = platform.acceleration;
  V3 w_parent = platform.angular_velocity, alpha_parent = platform.angular_acceleration;

  for (std::size_t k = 0; k < n; ++k) {
    const SerialAxis& axis = axes[k];
    const Scalar th = detail::valueOr(angle, k);
    const Scalar thd = detail::valueOr(velocity, k);
    const Scalar thdd = detail::valueOr(acceleration, k);

    // Joint frame before the axis rotation: fixed on the parent.
    const V3 r = R_parent * detail::toScalar<Scalar>(Vec3(axis.frame_on_parent.translation()));
    const M3 R_fixed = R_parent * detail::toScalar<Scalar>(Mat3(axis.frame_on_parent.linear()));
    const V3 z = R_fixed.col(2);
    const V3 o = o_parent + r;
    M3 Rz = M3::Identity();
    const Scalar c = cos(th), s = sin(th);
    Rz(0, 0) = c;
    Rz(0, 1) = -s;
    Rz(1, 0) = s;
    Rz(1, 1) = c;
    const M3 R = R_fixed * Rz;

    // Joint origin is fixed on the parent; the axis z turns with the parent.
    const V3 w_rel = z * thd;
    const V3 w = w_parent + w_rel;
    const V3 alpha = alpha_parent + z * thdd + w_parent.cross(w_rel);
    const V3 v = v_parent + w_parent.cross(r);
    const V3 a = a_parent + alpha_parent.cross(r) + w_parent.cross(w_parent.cross(r));

    V3 F = V3::Zero(), N = V3::Zero();
    auto addBody = [&](const RigidBodyInertia& body) {
      if (body.mass == 0.0 && body.inertia.isZero(0.0)) return;
      const Scalar m(body.mass);
      const V3 rc = R * detail::toScalar<Scalar>(body.com);
      const M3 I = R * detail::toScalar<Scalar>(body.inertia) * R.transpose();
      const V3 vc = v + w.cross(rc);
      const V3 ac = a + alpha.cross(rc) + w.cross(w.cross(rc));
      const V3 Iw = I * w;
      const V3 f = m * (ac - g);
      F += f;
      N += I * alpha + w.cross(Iw) + rc.cross(f);
      out.kinetic_energy += half * m * vc.dot(vc) + half * w.dot(Iw);
      out.potential_energy -= m * g.dot(o + rc);
    };
    addBody(axis.moving);
    if (k + 1 == n) addBody(cabin);
    out.kinetic_energy += half * Scalar(axis.reflectedInertia()) * thd * thd;

    body_force[k] = F;
    body_moment[k] = N;
    out.axes[k].joint_origin = o;
    out.axes[k].joint_axis = z;
    out.axes[k].joint_rotation = R;
    out.axes[k].angular_velocity = w;
    out.axes[k].angular_acceleration = alpha;
    out.axes[k].origin_acceleration = a;

    R_parent = R;
    o_parent = o;
    v_parent = v;
    a_parent = a;
    w_parent = w;
    alpha_parent = alpha;
  }

  // Backward pass: the wrench the parent exerts on body k carries body k and
  // everything above it.
  V3 f_child = V3::Zero(), n_child = V3::Zero(), o_child = V3::Zero();
  for (std::size_t j = n; j-- > 0;) {
    ChainAxisLoad<Scalar>& load = out.axes[j];
    const V3 f = body_force[j] + f_child;
    const V3 m = body_moment[j] + n_child + (o_child - load.joint_origin).cross(f_child);
    load.interface.force = f;
    load.interface.moment = m;
    load.joint_torque = m.dot(load.joint_axis) + Scalar(axes[j].reflectedInertia()) * detail::valueOr(acceleration, j);
    f_child = f;
    n_child = m;
    o_child = load.joint_origin;
  }
  out.on_platform.force = -f_child;
  out.on_platform.moment = -(n_child + (o_child - platform.origin).cross(f_child));
  return out;
}

}  // namespace stewart
