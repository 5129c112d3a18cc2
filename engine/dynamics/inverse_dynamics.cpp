// Rigid-body inverse dynamics by the principle of virtual work (Tsai 2000)
// for the legs and the platform, recursive Newton-Euler (serial_chain.hpp)
// for the hexapod's serial axes.
// (engine/dynamics/leg_dynamics.hpp explains the legs' part).

#include "engine/dynamics/inverse_dynamics.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/dynamics/leg_dynamics.hpp"
#include "engine/dynamics/serial_chain.hpp"

namespace stewart {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxLegs = 6;  // checkModelConsistency: 3 or 6 legs

// Up to 6 x 6 without heap allocation (the simulator calls this every step).
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

using LegMotion = leg_dynamics::LegMotion<double>;
using LegLoad = leg_dynamics::LegLoad<double>;
using leg_dynamics::perpendicular;

LegMotion legMotion(const Model& model, int i, const LegInertia& li, const PlatformMotion& motion, double q, double qd,
                    double qdd) {
  return leg_dynamics::legMotion<double>(model, i, li, chainPlatformMotion(motion.pose, motion.twist, motion.twist_dot),
                                         q, qd, qdd);
}

// Force the platform exerts on leg i at its platform joint, from the leg's
// own balance given the actuator effort f (prismatic: universal joint at the
// base, ball at the platform; rotary: balls at both ends of the rod): the
// transverse part from the moment balance about the lower joint, the axial
// part from the piston (prismatic) or the crank (rotary).
Vec3 platformJointForceOnLeg(const Model& model, const Leg& leg, const LegMotion& m, const LegLoad& load, double f,
                             const Vec3& g) {
  const Vec3& u = m.u;
  const double L = m.length;
  const Vec3 F2 = m.upper_part.force(g);
  if (!model.isRotary()) {
    // Whole leg about the base joint (the U joint takes moments along u only).
    const Vec3 Mb = (m.lower_part.com - leg.base).cross(m.lower_part.force(g)) + m.lower_part.moment() +
                    (m.upper_part.com - leg.base).cross(F2) + m.upper_part.moment();
    return Mb.cross(u) / L + (F2.dot(u) - f) * u;
  }
  // Rod about the crank tip (ball joints at both ends).
  const Vec3 Mc = (m.upper_part.com - m.lower).cross(F2) + m.upper_part.moment();
  const Vec3 transverse = Mc.cross(u) / L;
  const Vec3 rt = leg.crank_length * m.crank_t;
  // Crank about its pivot, pushed by the rod with F_platform_on_rod - F2:
  // f + rt . (F_platform_on_rod - F2) = crank torque.
  const double axial = (load.crank_torque - f + rt.dot(F2) - rt.dot(transverse)) / rt.dot(u);
  return transverse + axial * u;
}

void addBodyEnergy(const RigidBodyInertia& body, const PlatformMotion& motion, const Vec3& g, MechanicalEnergy& e) {
  const Mat3 R = rotationOf(motion.pose);
  const Vec3 v = motion.twist.head<3>(), w = motion.twist.tail<3>();
  const Vec3 rc = R * body.com;
  const Mat3 I = R * body.inertia * R.transpose();
  const Vec3 vc = v + w.cross(rc);
  e.kinetic += 0.5 * body.mass * vc.squaredNorm() + 0.5 * w.dot(I * w);
  e.potential += -body.mass * g.dot(motion.pose.head<3>() + rc);
}

// Axis values padded with zeros to the model's axis count (empty = all zero).
std::vector<double> axisValues(const std::vector<double>& values, std::size_t n) {
  std::vector<double> out(n, 0.0);
  for (std::size_t k = 0; k < std::min(n, values.size()); ++k) out[k] = values[k];
  return out;
}

SerialChainResult<double> chainOf(const Model& model, const PlatformMotion& motion, const SerialAxesMotion& axes,
                                  const Vec3& g) {
  const std::size_t n = model.serial_axes.size();
  return serialChainDynamics<double>(
      model.serial_axes, model.cabin, chainPlatformMotion(motion.pose, motion.twist, motion.twist_dot),
      axisValues(axes.angle, n), axisValues(axes.velocity, n), axisValues(axes.acceleration, n), g);
}

const LegInertia& legInertiaOf(const Model& model, int i, const InverseDynamicsOptions& options) {
  static const LegInertia kMassless{};
  if (!options.include_legs || i >= static_cast<int>(model.leg_inertia.size())) return kMassless;
  return model.leg_inertia[i];
}

std::string closureFailure(const Model& model, const VecN& q) {
  for (int i = 0; i < model.legCount(); ++i)
    if (i >= q.size() || !std::isfinite(q[i])) return "leg " + std::to_string(i + 1) + " cannot close";
  return "a leg is at a serial singularity (crank/arm tip velocity perpendicular to its rod)";
}

}  // namespace

InverseDynamicsResult inverseDynamics(const Model& model, const PlatformMotion& motion, const SerialAxesMotion& axes,
                                      const InverseDynamicsOptions& options) {
  InverseDynamicsResult result;
  const int n = model.legCount();
  if (n < 1 || n > kMaxLegs) {
    result.failure = "the model has " + std::to_string(n) + " legs (3 or 6 expected)";
    return result;
  }
  const std::size_t n_axes = model.serial_axes.size();
  const Vec3& g = options.gravity;
  result.actuator_efforts = VecN::Constant(n, kNaN);

  for (const std::vector<double>* values : {&axes.angle, &axes.velocity, &axes.acceleration}) {
    if (!values->empty() && values->size() != n_axes) {
      result.failure = "serial axes motion has " + std::to_string(values->size()) + " values for " +
                       std::to_string(n_axes) + " axes";
      return result;
    }
  }

  // Serial axes first: their loads do not depend on the legs.
  const SerialChainResult<double> chain = chainOf(model, motion, axes, g);
  result.axes.resize(n_axes);
  for (std::size_t k = 0; k < n_axes; ++k) {
    SerialAxisLoad& load = result.axes[k];
    load.joint_torque = chain.axes[k].joint_torque;
    load.motor_torque = load.joint_torque / model.serial_axes[k].gear_ratio;
    load.interface.force = chain.axes[k].interface.force;
    load.interface.moment = chain.axes[k].interface.moment;
    load.joint_origin = chain.axes[k].joint_origin;
    load.joint_axis = chain.axes[k].joint_axis;
  }

  VecN q, qd, qdd;
  if (!actuatorMotion(model, motion.pose, motion.twist, motion.twist_dot, q, qd, qdd)) {
    result.actuator_positions = q;
    result.failure = closureFailure(model, q);
    return result;
  }
  result.actuator_positions = q;
  result.actuator_velocities = qd;
  result.actuator_accelerations = qdd;

  // What the legs must deliver to the platform (platform, payload, the serial
  // chain's reaction) plus every leg's share, in twist space.
  VecN direct = VecN::Zero(n);
  std::array<LegMotion, kMaxLegs> legs;
  std::array<LegLoad, kMaxLegs> loads;
  const ChainPlatformMotion<double> platform = chainPlatformMotion(motion.pose, motion.twist, motion.twist_dot);
  for (int i = 0; i < n; ++i)
    legs[i] = leg_dynamics::legMotion<double>(model, i, legInertiaOf(model, i, options), platform, q[i], qd[i], qdd[i]);
  const Vec6 F = leg_dynamics::generalisedLegForce(model, platform, chain.on_platform, g, legs, loads, direct);

  // J^T f = F (6 legs) or, on the free coordinates only, (J B)^T f = B^T F.
  const MatN6 J = actuatorJacobian(model, motion.pose, q);
  SmallMatrix A;
  SmallVector rhs;
  if (model.dof() == 6) {
    A = J.transpose();
    rhs = F;
  } else {
    const Mat6N B = freeCoordinateBasis(model, motion.pose);
    A = (J * B).transpose();
    rhs = B.transpose() * F;
  }
  if (A.rows() != n || A.cols() != n || !A.allFinite()) {
    result.failure = "the actuator Jacobian is not square or not finite";
    return result;
  }
  const Eigen::PartialPivLU<SmallMatrix> lu(A);
  if (!(lu.rcond() > 1e-12)) {
    result.failure = "the actuator Jacobian is singular (parallel singularity)";
    return result;
  }
  const SmallVector f_platform = lu.solve(rhs);
  result.actuator_efforts = f_platform + direct;

  // What the legs exert on the platform, from each leg's own balance.
  for (int i = 0; i < n; ++i) {
    const Vec3 on_leg = platformJointForceOnLeg(model, model.legs[i], legs[i], loads[i], result.actuator_efforts[i], g);
    result.platform_support.force -= on_leg;
    result.platform_support.moment -= legs[i].rp.cross(on_leg);
  }
  result.valid = true;
  return result;
}

MechanicalEnergy mechanicalEnergy(const Model& model, const PlatformMotion& motion, const SerialAxesMotion& axes,
                                  const InverseDynamicsOptions& options) {
  const Vec3& g = options.gravity;
  MechanicalEnergy e;
  addBodyEnergy(model.platform, motion, g, e);
  addBodyEnergy(model.payload, motion, g, e);
  const SerialChainResult<double> chain = chainOf(model, motion, axes, g);
  e.kinetic += chain.kinetic_energy;
  e.potential += chain.potential_energy;
  if (!options.include_legs) return e;
  VecN q, qd, qdd;
  if (!actuatorMotion(model, motion.pose, motion.twist, motion.twist_dot, q, qd, qdd)) {
    e.kinetic = e.potential = kNaN;
    return e;
  }
  for (int i = 0; i < model.legCount(); ++i) {
    const LegMotion m = legMotion(model, i, legInertiaOf(model, i, options), motion, q[i], qd[i], qdd[i]);
    e.kinetic += m.lower_part.kinetic() + m.upper_part.kinetic();
    e.potential += m.lower_part.potential(g) + m.upper_part.potential(g);
  }
  return e;
}

PlatformMotion platformMotionFromPoseRates(const Pose& pose, const Vec6& pose_rates, const Vec6& pose_accelerations) {
  PlatformMotion m;
  m.pose = pose;
  m.twist = twistFromPoseRates(pose, pose_rates);
  m.twist_dot = twistDotFromPoseRates(pose, pose_rates, pose_accelerations);
  return m;
}

InverseDynamicsSeries inverseDynamicsSeries(const Model& model, const std::vector<double>& times,
                                            const std::vector<Pose>& poses, const InverseDynamicsOptions& options) {
  if (times.size() != poses.size() || times.size() < 3)
    throw std::invalid_argument("inverseDynamicsSeries: need as many poses as times, at least 3");
  const int m = static_cast<int>(times.size());
  const int n = model.legCount();
  const int n_axes = static_cast<int>(model.serial_axes.size());
  InverseDynamicsSeries out;
  out.time = times;
  out.actuator_efforts = Eigen::MatrixXd::Constant(m, n, kNaN);
  out.axis_torques = Eigen::MatrixXd::Constant(m, n_axes, kNaN);
  for (int k = 0; k < m; ++k) {
    // Three-point Lagrange derivatives on the (possibly non-uniform) grid, as
    // actuatorTrajectory; angles unwrapped around the centre sample.
    const ThreePointWeights w = threePointWeights(times, k);
    const int c = w.centre;
    Pose p0 = poses[c - 1], p1 = poses[c], p2 = poses[c + 1];
    for (int j = kRoll; j <= kYaw; ++j) {
      p0[j] = p1[j] + wrapAngle(p0[j] - p1[j]);
      p2[j] = p1[j] + wrapAngle(p2[j] - p1[j]);
    }
    const Vec6 rates = w.first[0] * p0 + w.first[1] * p1 + w.first[2] * p2;
    const Vec6 accelerations = w.second[0] * p0 + w.second[1] * p1 + w.second[2] * p2;
    const InverseDynamicsResult r =
        inverseDynamics(model, platformMotionFromPoseRates(poses[k], rates, accelerations), {}, options);
    for (int a = 0; a < n_axes && a < static_cast<int>(r.axes.size()); ++a)
      out.axis_torques(k, a) = r.axes[a].joint_torque;
    if (!r.valid) {
      out.invalid_samples.push_back(k);
      continue;
    }
    out.actuator_efforts.row(k) = r.actuator_efforts.transpose();
  }
  return out;
}

}  // namespace stewart
