#pragma once
// The legs' and the platform's part of the inverse dynamics (principle of
// virtual work, Tsai 2000) as function templates on the scalar type, like
// serial_chain.hpp: inverseDynamics runs them with double, the worst-case
// optimiser with Eigen::AutoDiffScalar (the derivatives of the leg forces it
// bounds).
//
// Every moving body's inertial-minus-gravity wrench (F = m (a_com - g),
// M = I alpha + w x I w about its centre of mass) is mapped to the platform
// twist through the body's velocity Jacobian. The legs' parts are functions
// of the platform joint velocity Pdot (and, on rotary legs, the crank tip
// velocity Cdot = r t qdot), so each leg reduces to a force f_P acting
// through Pdot, i.e. the wrench [f_P; R p x f_P] on the platform, plus a
// torque acting through its own crank rate (crank inertia and the rod's
// share at the crank tip), which goes straight into that actuator's effort.

#include <cmath>

#include "engine/dynamics/serial_chain.hpp"
#include "engine/model/model.hpp"

namespace stewart::leg_dynamics {

// Motion of one rigid part of a leg. Its inertia is a scalar: legs and rods
// turn without spin about their own axis (so w and alpha are perpendicular
// to it and the tensor acts as the transverse inertia); cranks and arms turn
// about their fixed pivot axis (only the inertia about that axis counts, the
// pivot takes the rest).
template <typename S>
struct PartMotion {
  double mass = 0.0;
  double inertia = 0.0;  // kg m^2 about the com
  Vec3T<S> com = Vec3T<S>::Zero();
  Vec3T<S> velocity = Vec3T<S>::Zero();
  Vec3T<S> acceleration = Vec3T<S>::Zero();
  Vec3T<S> angular_velocity = Vec3T<S>::Zero();
  Vec3T<S> angular_acceleration = Vec3T<S>::Zero();

  Vec3T<S> force(const Vec3T<S>& g) const { return S(mass) * (acceleration - g); }
  Vec3T<S> moment() const { return S(inertia) * angular_acceleration; }  // about the com
  S kinetic() const {
    return S(0.5 * mass) * velocity.squaredNorm() + S(0.5 * inertia) * angular_velocity.squaredNorm();
  }
  S potential(const Vec3T<S>& g) const { return -S(mass) * g.dot(com); }
};

template <typename S>
struct LegMotion {
  Vec3T<S> rp = Vec3T<S>::Zero();                             // R p_i
  Vec3T<S> lower = Vec3T<S>::Zero();                          // base joint (prismatic) or crank tip C (rotary)
  Vec3T<S> u = Vec3T<S>::UnitZ();                             // unit direction lower -> P
  S length = S(0);                                            // |P - lower|
  double lower_com_distance = 0.0, upper_com_distance = 0.0;  // m, LegInertia's
  Vec3T<S> crank_e = Vec3T<S>::Zero(), crank_t = Vec3T<S>::Zero(), crank_n = Vec3T<S>::Zero();  // rotary
  PartMotion<S> lower_part, upper_part;
};

template <typename S>
Vec3T<S> perpendicular(const Vec3T<S>& x, const Vec3T<S>& u) {
  return x - x.dot(u) * u;
}

// Exact positions, velocities and accelerations of both parts of leg i; q,
// qd, qdd are its actuator coordinate and rates (used by rotary legs only).
template <typename S>
LegMotion<S> legMotion(const Model& model, int i, const LegInertia& li, const ChainPlatformMotion<S>& motion,
                       const S& q, const S& qd, const S& qdd) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Leg& leg = model.legs[i];
  const Vec3T<S>&v = motion.velocity, &w = motion.angular_velocity;
  const Vec3T<S>&a = motion.acceleration, &alpha = motion.angular_acceleration;
  LegMotion<S> m;
  m.lower_com_distance = li.lower_com_distance;
  m.upper_com_distance = li.upper_com_distance;
  m.rp = motion.rotation * detail::toScalar<S>(leg.platform);
  const Vec3T<S> P = motion.origin + m.rp;
  const Vec3T<S> Pd = v + w.cross(m.rp);
  const Vec3T<S> Pdd = a + alpha.cross(m.rp) + w.cross(w.cross(m.rp));
  const Vec3T<S> base = detail::toScalar<S>(leg.base);

  Vec3T<S> lower_d = Vec3T<S>::Zero(), lower_dd = Vec3T<S>::Zero();
  if (model.isRotary()) {
    const Vec3T<S> cu = detail::toScalar<S>(leg.crank_u), cv = detail::toScalar<S>(leg.crank_v);
    const S r(leg.crank_length), d1(li.lower_com_distance);
    m.crank_e = cos(q) * cu + sin(q) * cv;
    m.crank_t = -sin(q) * cu + cos(q) * cv;
    m.crank_n = detail::toScalar<S>(leg.crank_u.cross(leg.crank_v));
    m.lower = base + r * m.crank_e;
    lower_d = r * qd * m.crank_t;
    lower_dd = r * (qdd * m.crank_t - qd * qd * m.crank_e);
    PartMotion<S>& crank = m.lower_part;
    crank.mass = li.lower_mass;
    crank.inertia = li.lower_inertia + li.drive_inertia;
    crank.com = base + d1 * m.crank_e;
    crank.velocity = d1 * qd * m.crank_t;
    crank.acceleration = d1 * (qdd * m.crank_t - qd * qd * m.crank_e);
    crank.angular_velocity = qd * m.crank_n;
    crank.angular_acceleration = qdd * m.crank_n;
  } else {
    m.lower = base;
  }

  // The leg (prismatic) or rod (rotary) from `lower` to P, without spin:
  // w_L = u x sdot / L, with s = P - lower = L u.
  const Vec3T<S> s = P - m.lower;
  const Vec3T<S> sd = Pd - lower_d, sdd = Pdd - lower_dd;
  m.length = sqrt(s.dot(s));
  const S& L = m.length;
  m.u = s / L;
  const Vec3T<S>& u = m.u;
  const S Ld = u.dot(sd);  // leg extension rate; 0 on a rod
  const Vec3T<S> wL = u.cross(sd) / L;
  const Vec3T<S> ud = wL.cross(u);
  const Vec3T<S> alphaL = (ud.cross(sd) + u.cross(sdd) - Ld * wL) / L;
  const Vec3T<S> udd = alphaL.cross(u) + wL.cross(ud);

  const S d2(li.upper_com_distance);
  PartMotion<S>& upper = m.upper_part;
  upper.mass = li.upper_mass;
  upper.inertia = li.upper_inertia;
  upper.com = P - d2 * u;
  upper.velocity = Pd - d2 * ud;
  upper.acceleration = Pdd - d2 * udd;
  upper.angular_velocity = wL;
  upper.angular_acceleration = alphaL;
  if (!model.isRotary()) {
    const S d1(li.lower_com_distance);
    PartMotion<S>& cylinder = m.lower_part;
    cylinder.mass = li.lower_mass;
    cylinder.inertia = li.lower_inertia;
    cylinder.com = base + d1 * u;
    cylinder.velocity = d1 * ud;
    cylinder.acceleration = d1 * udd;
    cylinder.angular_velocity = wL;
    cylinder.angular_acceleration = alphaL;
  }
  return m;
}

// What one leg needs, split by the velocity it works through.
template <typename S>
struct LegLoad {
  Vec3T<S> at_platform_joint = Vec3T<S>::Zero();  // N, conjugate to Pdot
  S at_actuator = S(0);                           // N m, conjugate to the crank rate (rotary)
  S crank_torque = S(0);                          // N m, the crank/arm alone about its pivot (rotary)
};

template <typename S>
LegLoad<S> legLoad(const Model& model, const Leg& leg, const LegMotion<S>& m, const Vec3T<S>& g) {
  LegLoad<S> load;
  const Vec3T<S>& u = m.u;
  const S& L = m.length;
  const Vec3T<S> F1 = m.lower_part.force(g), F2 = m.upper_part.force(g);
  const Vec3T<S> M2 = m.upper_part.moment();
  if (!model.isRotary()) {
    // Cylinder com velocity d1/L Pdot_perp, piston's Pdot - d2/L Pdot_perp,
    // common angular velocity u x Pdot / L.
    const S d1(m.lower_com_distance), d2(m.upper_com_distance);
    const Vec3T<S> M = m.lower_part.moment() + M2;
    load.at_platform_joint = M.cross(u) / L + (d1 / L) * perpendicular(F1, u) + F2 - (d2 / L) * perpendicular(F2, u);
    return load;
  }
  // Rod: com velocity Pdot - d2/d sdot, angular velocity u x sdot / d, with
  // sdot = Pdot - Cdot perpendicular to u.
  const S d2(m.upper_com_distance);
  const Vec3T<S> through_s = -(d2 / L) * perpendicular(F2, u) + M2.cross(u) / L;  // conjugate to sdot
  load.at_platform_joint = F2 + through_s;
  // Crank: torque about its pivot axis n through the base pivot.
  load.crank_torque = m.crank_n.dot((m.lower_part.com - detail::toScalar<S>(leg.base)).cross(F1)) +
                      S(m.lower_part.inertia) * m.crank_n.dot(m.lower_part.angular_acceleration);
  load.at_actuator = load.crank_torque - S(leg.crank_length) * m.crank_t.dot(through_s);
  return load;
}

// Inertial-minus-gravity wrench of a rigid body fixed to the platform, about
// the platform origin: [F; M].
template <typename S>
Vec6T<S> platformBodyWrench(const RigidBodyInertia& body, const ChainPlatformMotion<S>& motion, const Vec3T<S>& g) {
  const Mat3T<S>& R = motion.rotation;
  const Vec3T<S>& w = motion.angular_velocity;
  const Vec3T<S>&a = motion.acceleration, &alpha = motion.angular_acceleration;
  const Vec3T<S> rc = R * detail::toScalar<S>(body.com);
  const Mat3T<S> I = R * detail::toScalar<S>(body.inertia) * R.transpose();
  const Vec3T<S> ac = a + alpha.cross(rc) + w.cross(w.cross(rc));
  const Vec3T<S> F = S(body.mass) * (ac - g);
  Vec6T<S> out;
  out.template head<3>() = F;
  out.template tail<3>() = I * alpha + w.cross(I * w) + rc.cross(F);
  return out;
}

// The generalised force in twist space that the legs must supply, (force,
// moment about the platform origin): the platform, the payload and the
// serial chain's reaction `chain_on_platform`, plus every leg's share at its
// platform joint. `direct` receives each leg's effort that acts through its
// own crank rate (rotary legs; 0 on prismatic ones).
template <typename S, typename LegArray, typename LoadArray, typename DirectVector>
Vec6T<S> generalisedLegForce(const Model& model, const ChainPlatformMotion<S>& motion,
                             const WrenchT<S>& chain_on_platform, const Vec3T<S>& g, LegArray& legs, LoadArray& loads,
                             DirectVector& direct) {
  Vec6T<S> F = platformBodyWrench(model.platform, motion, g) + platformBodyWrench(model.payload, motion, g);
  F.template head<3>() -= chain_on_platform.force;
  F.template tail<3>() -= chain_on_platform.moment;
  for (int i = 0; i < model.legCount(); ++i) {
    loads[i] = legLoad(model, model.legs[i], legs[i], g);
    F.template head<3>() += loads[i].at_platform_joint;
    F.template tail<3>() += legs[i].rp.cross(loads[i].at_platform_joint);
    direct[i] = loads[i].at_actuator;
  }
  return F;
}

}  // namespace stewart::leg_dynamics
