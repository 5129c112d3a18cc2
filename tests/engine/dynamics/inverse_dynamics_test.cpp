#include "engine/dynamics/inverse_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_data.hpp"

namespace stewart {
namespace {

constexpr double kG = 9.81;

// Smooth motion in every free coordinate: home + sum of two sines per
// coordinate, with analytic first and second derivatives.
struct SumOfSines {
  Pose home = Pose::Zero();
  Vec6 a1 = Vec6::Zero(), w1 = Vec6::Zero(), p1 = Vec6::Zero();
  Vec6 a2 = Vec6::Zero(), w2 = Vec6::Zero(), p2 = Vec6::Zero();

  SumOfSines(const Model& m, double scale, int seed) {
    home = m.home;
    const Vec6 amp = scale * test::motionAmplitude(m);
    for (int i = 0; i < 6; ++i) {
      const double k = i + 1.0 + 0.37 * seed;
      const double on = m.free_coordinates[i] ? 1.0 : 0.0;
      a1[i] = on * 0.6 * amp[i];
      a2[i] = on * 0.4 * amp[i];
      w1[i] = 0.9 + 0.41 * k;
      w2[i] = 2.3 + 0.67 * k;
      p1[i] = 0.3 + 1.1 * k;
      p2[i] = 1.7 + 0.5 * k;
    }
  }
  Pose pose(double t) const {
    Pose p = home;
    for (int i = 0; i < 6; ++i) p[i] += a1[i] * std::sin(w1[i] * t + p1[i]) + a2[i] * std::sin(w2[i] * t + p2[i]);
    return p;
  }
  Vec6 rates(double t) const {
    Vec6 r;
    for (int i = 0; i < 6; ++i)
      r[i] = a1[i] * w1[i] * std::cos(w1[i] * t + p1[i]) + a2[i] * w2[i] * std::cos(w2[i] * t + p2[i]);
    return r;
  }
  Vec6 accelerations(double t) const {
    Vec6 r;
    for (int i = 0; i < 6; ++i)
      r[i] = -a1[i] * w1[i] * w1[i] * std::sin(w1[i] * t + p1[i]) - a2[i] * w2[i] * w2[i] * std::sin(w2[i] * t + p2[i]);
    return r;
  }
  PlatformMotion motion(double t) const { return platformMotionFromPoseRates(pose(t), rates(t), accelerations(t)); }
};

// Serial axis motions: a sum of two sines per axis (rad).
struct AxisSines {
  int count = 0;
  std::vector<double> amplitude, omega, phase;
  explicit AxisSines(int n) : count(n) {
    for (int k = 0; k < n; ++k) {
      amplitude.push_back(1.2 - 0.4 * k);
      omega.push_back(1.3 + 0.9 * k);
      phase.push_back(0.2 + 1.4 * k);
    }
  }
  SerialAxesMotion at(double t) const {
    SerialAxesMotion m;
    for (int k = 0; k < count; ++k) {
      const double A = amplitude[k], w = omega[k], ph = phase[k];
      // Second harmonic at 2.7 w with a third of the amplitude.
      m.angle.push_back(A * std::sin(w * t + ph) + A / 3 * std::sin(2.7 * w * t));
      m.velocity.push_back(A * w * std::cos(w * t + ph) + A / 3 * 2.7 * w * std::cos(2.7 * w * t));
      m.acceleration.push_back(-A * w * w * std::sin(w * t + ph) - A / 3 * 2.7 * 2.7 * w * w * std::sin(2.7 * w * t));
    }
    return m;
  }
};

// The irregular test hexapod carrying two serial axes with off-axis centres
// of mass, full inertia tensors and an off-axis cabin (a harder case than
// the DLR project's).
Model hexapodWithAxes() {
  return test::withTiltedSerialAxes(test::irregularHexapod());
}

Project project(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return loadProject(test::sourceDir() / "projects" / name, overrides);
}

struct NamedModel {
  std::string name;
  Model model;
  double scale;  // of the family's motion amplitude
};

std::vector<NamedModel> powerBalanceModels() {
  std::vector<NamedModel> out;
  const auto families = test::allFamilies();
  for (int i = 0; i < static_cast<int>(families.size()); ++i)
    out.push_back({test::familyTestName(i), families[i], 0.8});
  out.push_back({"HexapodWithAxes", hexapodWithAxes(), 0.8});
  out.push_back({"DlrProject", project("dlr_8dof.json").model, 0.5});
  out.push_back({"OrganProject", project("organ_breathing.json").model, 0.5});
  out.push_back({"LiftProject", project("stewart_lift.json", {"platform.masses.payload.mass=40.3"}).model, 0.5});
  return out;
}

// Test 1. Power balance: the actuator and axis powers computed from the
// inverse dynamics equal the rate of change of the mechanical energy, which
// is a sum of kinetic and potential energies only (no accelerations, no
// Jacobians), differentiated numerically by the fourth-order central
// difference with h = 1e-5 s. Its truncation error, h^4/30 E^(5) ~ 1e-21 P w^4,
// is nil; rounding gives ~1e-16 E / h with E dominated by the potential
// energy (E ~ m g z ~ 10 P / w here), i.e. ~1e-10 of the peak power P, which
// is what the check sees on every model. (The plain three-point difference
// would add h^2/6 E''' ~ 1e-7 P on the lift, whose arms move fastest.)
// Tolerance 1e-7 of the peak power: a margin of 500 over rounding, while the
// smallest wrong term tried (the leg-extension-rate term of a prismatic leg's
// angular acceleration) shows at 1e-5, and a wrong com distance, a sign or a
// missing Coriolis term at 1e-3 and more.
void checkPowerBalance(const NamedModel& nm, bool gravity_on) {
  const Model& m = nm.model;
  InverseDynamicsOptions options;
  if (!gravity_on) options.gravity = Vec3::Zero();
  const SumOfSines traj(m, nm.scale, gravity_on ? 1 : 2);
  const AxisSines axes(static_cast<int>(m.serial_axes.size()));
  const double h = 1e-5;
  std::vector<double> power, energy_rate;
  for (double t = 0.05; t < 6.0; t += 0.173) {
    const InverseDynamicsResult r = inverseDynamics(m, traj.motion(t), axes.at(t), options);
    ASSERT_TRUE(r.valid) << nm.name << " t=" << t << ": " << r.failure;
    double p = r.actuator_efforts.dot(r.actuator_velocities);
    const SerialAxesMotion am = axes.at(t);
    ASSERT_EQ(r.axes.size(), m.serial_axes.size());
    for (std::size_t k = 0; k < r.axes.size(); ++k) p += r.axes[k].joint_torque * am.velocity[k];
    auto energy = [&](double time) { return mechanicalEnergy(m, traj.motion(time), axes.at(time), options).total(); };
    power.push_back(p);
    // Fourth-order central difference.
    energy_rate.push_back((energy(t - 2 * h) - 8 * energy(t - h) + 8 * energy(t + h) - energy(t + 2 * h)) / (12 * h));
  }
  double peak = 0.0;
  for (double p : power) peak = std::max(peak, std::abs(p));
  ASSERT_GT(peak, 0.0);
  for (std::size_t s = 0; s < power.size(); ++s)
    EXPECT_NEAR(power[s], energy_rate[s], 1e-7 * peak)
        << nm.name << (gravity_on ? " gravity on" : " gravity off") << " sample " << s << " peak " << peak;
}

TEST(InverseDynamics, PowerBalanceWithGravity) {
  for (const NamedModel& nm : powerBalanceModels()) checkPowerBalance(nm, true);
}

TEST(InverseDynamics, PowerBalanceWithoutGravity) {
  for (const NamedModel& nm : powerBalanceModels()) checkPowerBalance(nm, false);
}

TEST(InverseDynamics, PowerBalanceWithMasslessLegs) {
  for (NamedModel nm : powerBalanceModels()) {
    // mechanicalEnergy honours include_legs too; check through a model whose
    // legs really are massless, so that the two agree with each other.
    InverseDynamicsOptions massless;
    massless.include_legs = false;
    Model bare = nm.model;
    for (LegInertia& li : bare.leg_inertia) li = LegInertia{};
    const SumOfSines traj(nm.model, nm.scale, 3);
    const AxisSines axes(static_cast<int>(nm.model.serial_axes.size()));
    for (double t = 0.1; t < 3.0; t += 0.41) {
      const InverseDynamicsResult a = inverseDynamics(nm.model, traj.motion(t), axes.at(t), massless);
      const InverseDynamicsResult b = inverseDynamics(bare, traj.motion(t), axes.at(t));
      ASSERT_TRUE(a.valid && b.valid) << nm.name;
      for (int i = 0; i < a.actuator_efforts.size(); ++i)
        EXPECT_NEAR(a.actuator_efforts[i], b.actuator_efforts[i], 1e-9 * (1.0 + std::abs(b.actuator_efforts[i])))
            << nm.name;
      EXPECT_NEAR(mechanicalEnergy(nm.model, traj.motion(t), axes.at(t), massless).total(),
                  mechanicalEnergy(bare, traj.motion(t), axes.at(t)).total(), 1e-9)
          << nm.name;
    }
  }
}

// Lagrange's equations from the energy alone, the check that sees every
// component (the power balance is blind to wrenches that do no work on the
// actual motion, such as a missing gyroscopic term w x I w): with the free
// pose coordinates p and the serial axis angles as generalised coordinates,
//   Q = d/dt dT/dpdot - dT/dp + dV/dp,
// where Q = D^T f (D = dof Jacobian, f the actuator efforts) for the pose
// coordinates and the joint torque for an axis. T is quadratic in the rates,
// so dT/dpdot by a central difference is exact up to rounding (step 1 in rate
// units); its time derivative and dL/dp use fourth-order central differences
// (h = 1e-4 s, 1e-5 m or rad): truncation ~h^4, rounding ~1e-16 L / h, which
// is largest against the small moments of the rss6 (V ~ 0.5 J, Q ~ 5e-3 N m):
// ~1e-8 of the peak of Q there, ~1e-9 elsewhere. Tolerance 1e-6 of the peak
// of each Q; a dropped gyroscopic term of the platform or of a serial axis
// shows at 4e-2.
struct GeneralisedState {
  Pose pose;
  Vec6 rates;
  SerialAxesMotion axes;
};

double lagrangian(const Model& m, const GeneralisedState& s, const InverseDynamicsOptions& options) {
  const MechanicalEnergy e =
      mechanicalEnergy(m, platformMotionFromPoseRates(s.pose, s.rates, Vec6::Zero()), s.axes, options);
  return e.kinetic - e.potential;
}

void checkLagrange(const NamedModel& nm, bool gravity_on) {
  const Model& m = nm.model;
  InverseDynamicsOptions options;
  if (!gravity_on) options.gravity = Vec3::Zero();
  const SumOfSines traj(m, nm.scale, gravity_on ? 7 : 8);
  const AxisSines axes(static_cast<int>(m.serial_axes.size()));
  const std::vector<int> free = m.freeCoordinateIndices();
  const int n_pose = static_cast<int>(free.size());
  const int n_axes = static_cast<int>(m.serial_axes.size());
  auto stateAt = [&](double t) { return GeneralisedState{traj.pose(t), traj.rates(t), axes.at(t)}; };
  // dL/d(rate of coordinate j) at state s; j < n_pose: pose, else axis.
  auto momentum = [&](const GeneralisedState& s, int j) {
    GeneralisedState up = s, down = s;
    const double d = 1.0;
    if (j < n_pose) {
      up.rates[free[j]] += d;
      down.rates[free[j]] -= d;
    } else {
      up.axes.velocity[j - n_pose] += d;
      down.axes.velocity[j - n_pose] -= d;
    }
    return (lagrangian(m, up, options) - lagrangian(m, down, options)) / (2 * d);
  };
  auto shifted = [&](const GeneralisedState& s, int j, double delta) {
    GeneralisedState out = s;
    if (j < n_pose)
      out.pose[free[j]] += delta;
    else
      out.axes.angle[j - n_pose] += delta;
    return out;
  };
  const double h = 1e-4, hq = 1e-5;
  std::vector<Eigen::VectorXd> expected, actual;
  for (double t = 0.1; t < 4.0; t += 0.37) {
    const InverseDynamicsResult r = inverseDynamics(m, traj.motion(t), axes.at(t), options);
    ASSERT_TRUE(r.valid) << nm.name << ": " << r.failure;
    const Eigen::MatrixXd D = analyzeJacobian(m, traj.pose(t)).dof_jacobian;
    Eigen::VectorXd Q(n_pose + n_axes), L(n_pose + n_axes);
    Q.head(n_pose) = D.transpose() * Eigen::VectorXd(r.actuator_efforts);
    for (int k = 0; k < n_axes; ++k) Q[n_pose + k] = r.axes[k].joint_torque;
    const GeneralisedState s = stateAt(t);
    for (int j = 0; j < n_pose + n_axes; ++j) {
      const double dpdt = (momentum(stateAt(t - 2 * h), j) - 8 * momentum(stateAt(t - h), j) +
                           8 * momentum(stateAt(t + h), j) - momentum(stateAt(t + 2 * h), j)) /
                          (12 * h);
      const double dLdq =
          (lagrangian(m, shifted(s, j, -2 * hq), options) - 8 * lagrangian(m, shifted(s, j, -hq), options) +
           8 * lagrangian(m, shifted(s, j, hq), options) - lagrangian(m, shifted(s, j, 2 * hq), options)) /
          (12 * hq);
      L[j] = dpdt - dLdq;
    }
    expected.push_back(L);
    actual.push_back(Q);
  }
  for (int j = 0; j < n_pose + n_axes; ++j) {
    double peak = 0.0;
    for (const auto& q : actual) peak = std::max(peak, std::abs(q[j]));
    for (std::size_t s = 0; s < actual.size(); ++s)
      EXPECT_NEAR(actual[s][j], expected[s][j], 1e-6 * peak)
          << nm.name << (gravity_on ? " gravity on" : " gravity off") << " coordinate " << j << " sample " << s;
  }
}

TEST(InverseDynamics, LagrangeEquationsFromTheEnergy) {
  for (const NamedModel& nm : powerBalanceModels()) {
    checkLagrange(nm, true);
    checkLagrange(nm, false);
  }
}

// Newton-Euler of the platform alone: the legs' wrench on it (from each leg's
// own balance) carries the platform, the payload and the serial chain.
Vec6 platformNeed(const Model& m, const PlatformMotion& motion, const InverseDynamicsResult& r, const Vec3& g) {
  Vec6 need = Vec6::Zero();
  const Mat3 R = rotationOf(motion.pose);
  const Vec3 w = motion.twist.tail<3>(), a = motion.twist_dot.head<3>(), alpha = motion.twist_dot.tail<3>();
  for (const RigidBodyInertia* body : {&m.platform, &m.payload}) {
    const Vec3 rc = R * body->com;
    const Mat3 I = R * body->inertia * R.transpose();
    const Vec3 F = body->mass * (a + alpha.cross(rc) + w.cross(w.cross(rc)) - g);
    need.head<3>() += F;
    need.tail<3>() += I * alpha + w.cross(I * w) + rc.cross(F);
  }
  if (!r.axes.empty()) {
    // The platform pushes axis 0's body with the interface wrench.
    const Wrench& iw = r.axes[0].interface;
    need.head<3>() += iw.force;
    need.tail<3>() += iw.moment + (r.axes[0].joint_origin - motion.pose.head<3>()).cross(iw.force);
  }
  return need;
}

TEST(InverseDynamics, PlatformSupportCarriesThePlatform) {
  for (const NamedModel& nm : powerBalanceModels()) {
    const Model& m = nm.model;
    const SumOfSines traj(m, nm.scale, 4);
    const AxisSines axes(static_cast<int>(m.serial_axes.size()));
    const Vec3 g(0, 0, -kG);
    for (double t = 0.2; t < 4.0; t += 0.53) {
      const PlatformMotion motion = traj.motion(t);
      const InverseDynamicsResult r = inverseDynamics(m, motion, axes.at(t));
      ASSERT_TRUE(r.valid) << nm.name;
      const Vec6 need = platformNeed(m, motion, r, g);
      Vec6 support;
      support << r.platform_support.force, r.platform_support.moment;
      const double scale = need.head<3>().norm() + need.tail<3>().norm() / m.characteristic_length;
      if (m.dof() == 6) {
        // The legs are the platform's only support.
        EXPECT_LT((support.head<3>() - need.head<3>()).norm(), 1e-9 * scale) << nm.name;
        EXPECT_LT((support.tail<3>() - need.tail<3>()).norm(), 1e-9 * scale * m.characteristic_length) << nm.name;
      } else {
        // The lift's guidance takes the rest but does no work along the free
        // coordinates: legs and need agree on every free direction.
        const Mat3 E = angularVelocityMap(motion.pose[kRoll], motion.pose[kPitch], motion.pose[kYaw]);
        for (int c : m.freeCoordinateIndices()) {
          Vec6 dir = Vec6::Zero();
          if (c < 3)
            dir[c] = 1.0;
          else
            dir.tail<3>() = E.col(c - 3);
          EXPECT_NEAR(support.dot(dir), need.dot(dir), 1e-9 * scale * m.characteristic_length)
              << nm.name << " coordinate " << c;
        }
      }
    }
  }
}

// Test 2. Hand statics.
TEST(InverseDynamics, SymmetricHexapodAtHomeSharesTheWeightEqually) {
  const Model m = test::regularHexapod();
  ASSERT_EQ(m.platform.com.head<2>().norm(), 0.0);
  ASSERT_EQ(m.payload.com.head<2>().norm(), 0.0);
  InverseDynamicsOptions options;
  options.include_legs = false;
  PlatformMotion motion;
  motion.pose = m.home;
  const InverseDynamicsResult r = inverseDynamics(m, motion, {}, options);
  ASSERT_TRUE(r.valid) << r.failure;
  const double mass = m.platform.mass + m.payload.mass;
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = m.legs[i];
    const Vec3 u = (m.home.head<3>() + leg.platform - leg.base).normalized();
    EXPECT_NEAR(r.actuator_efforts[i], mass * kG / (6.0 * u.z()), 1e-9 * mass * kG) << "leg " << i + 1;
  }
  EXPECT_NEAR(r.platform_support.force.z(), mass * kG, 1e-9 * mass * kG);
  EXPECT_NEAR(r.platform_support.force.head<2>().norm(), 0.0, 1e-9 * mass * kG);
}

TEST(InverseDynamics, SymmetricLiftAtHomeByVirtualWork) {
  Model m = test::lift();
  m.payload.com.head<2>().setZero();  // symmetric: payload on the axis
  InverseDynamicsOptions options;
  options.include_legs = false;
  PlatformMotion motion;
  motion.pose = m.home;
  const InverseDynamicsResult r = inverseDynamics(m, motion, {}, options);
  ASSERT_TRUE(r.valid) << r.failure;
  const double mass = m.platform.mass + m.payload.mass;
  const double q0 = test::deg(test::kLiftHomeArmDeg);
  for (int i = 0; i < 3; ++i) {
    // Raise the platform by dz with all arms turning alike (symmetry): each
    // arm turns by dq with (P - C) . (dz e_z - dC/dq dq) = 0, so
    // dz/dq = (P - C) . dC/dq / (P - C)_z, and 3 tau dq = m g dz.
    const Leg& leg = m.legs[i];
    const Vec3 P = m.home.head<3>() + leg.platform;
    const Vec3 C = crankTip(leg, q0);
    const Vec3 dC = leg.crank_length * (-std::sin(q0) * leg.crank_u + std::cos(q0) * leg.crank_v);
    const double dz_dq = (P - C).dot(dC) / (P - C).z();
    const double tau = mass * kG * dz_dq / 3.0;
    EXPECT_NEAR(r.actuator_positions[i], q0, 1e-9);
    EXPECT_NEAR(r.actuator_efforts[i], tau, 1e-9 * std::abs(tau)) << "arm " << i + 1;
  }
}

TEST(InverseDynamics, Axis8GravityTorqueOfAnOffAxisCabin) {
  const Model m = project("dlr_8dof.json").model;
  ASSERT_EQ(m.serial_axes.size(), 2u);
  ASSERT_EQ(m.serial_axes[1].moving.com.norm(), 0.0);  // only the cabin is off the roll axis
  const double offset = m.cabin.com.norm();
  ASSERT_GT(offset, 0.0);
  ASSERT_EQ(m.cabin.com.z(), 0.0);  // perpendicular to the roll axis
  PlatformMotion motion;
  motion.pose = m.home;
  // Roll angle 90 deg: the offset is horizontal (axis 8's frame is turned
  // 90 deg about y, so at 0 deg it hangs vertically and the torque vanishes).
  SerialAxesMotion axes;
  axes.angle = {0.3, std::numbers::pi / 2};
  axes.velocity = {0.0, 0.0};
  axes.acceleration = {0.0, 0.0};
  InverseDynamicsResult r = inverseDynamics(m, motion, axes);
  ASSERT_TRUE(r.valid);
  // The drive holds the cabin: tau = ((c - o) x (-m g)) . z, of magnitude m g offset.
  const Eigen::Isometry3d T = serialAxisFrame(m, m.home, axes.angle, 1);
  const Vec3 arm = T.linear() * m.cabin.com;
  ASSERT_NEAR(arm.z(), 0.0, 1e-12);
  const double expected = arm.cross(Vec3(0, 0, m.cabin.mass * kG)).dot(T.linear().col(2));
  EXPECT_NEAR(std::abs(expected), m.cabin.mass * kG * offset, 1e-9);
  EXPECT_NEAR(r.axes[1].joint_torque, expected, 1e-9 * m.cabin.mass * kG * offset);
  EXPECT_NEAR(r.axes[1].motor_torque, expected / m.serial_axes[1].gear_ratio, 1e-9 * m.cabin.mass * kG * offset);
  // Axis 7 is vertical: gravity gives it no torque.
  EXPECT_NEAR(r.axes[0].joint_torque, 0.0, 1e-9 * m.cabin.mass * kG * offset);

  axes.angle = {0.3, 0.0};
  r = inverseDynamics(m, motion, axes);
  EXPECT_NEAR(r.axes[1].joint_torque, 0.0, 1e-9 * m.cabin.mass * kG * offset);
}

// The inertia of a massive leg shows in the efforts (statics at home): the
// leg weights add to what the symmetric hexapod's legs carry.
TEST(InverseDynamics, LegMassesAddToTheStaticLoad) {
  const Model m = test::regularHexapod();
  PlatformMotion motion;
  motion.pose = m.home;
  InverseDynamicsOptions massless;
  massless.include_legs = false;
  const InverseDynamicsResult with = inverseDynamics(m, motion);
  const InverseDynamicsResult without = inverseDynamics(m, motion, {}, massless);
  ASSERT_TRUE(with.valid && without.valid);
  // Power balance at a vertical virtual motion: sum f_i dq_i = m g dz over all bodies.
  const Twist up = (Twist() << 0, 0, 1, 0, 0, 0).finished();
  VecN q;
  ASSERT_TRUE(actuatorCoordinates(m, m.home, q));
  const VecN dq = actuatorJacobian(m, m.home, q) * up;
  // Legs: cylinder com moves by d1/L of the platform joint's vertical-perp
  // motion; piston by 1 - d2/L of it plus the axial part. Total leg weight work:
  double leg_work = 0.0;
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = m.legs[i];
    const LegInertia& li = m.leg_inertia[i];
    const Vec3 s = m.home.head<3>() + leg.platform - leg.base;
    const double L = s.norm();
    const Vec3 u = s / L;
    const Vec3 Pd = up.head<3>();
    const Vec3 perp = Pd - Pd.dot(u) * u;
    const Vec3 v1 = li.lower_com_distance / L * perp;
    const Vec3 v2 = Pd - li.upper_com_distance / L * perp;
    leg_work += kG * (li.lower_mass * v1.z() + li.upper_mass * v2.z());
  }
  EXPECT_NEAR((with.actuator_efforts - without.actuator_efforts).dot(dq), leg_work, 1e-9 * leg_work);
}

TEST(InverseDynamics, ReportsLegsThatCannotClose) {
  const Model m = test::lift();
  PlatformMotion motion;
  motion.pose = m.home;
  motion.pose[kZ] += 2.0;  // far above reach
  const InverseDynamicsResult r = inverseDynamics(m, motion);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.failure.find("cannot close"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("leg 1"), std::string::npos) << r.failure;
}

TEST(InverseDynamics, RejectsSerialMotionOfTheWrongSize) {
  const Model m = project("dlr_8dof.json").model;
  PlatformMotion motion;
  motion.pose = m.home;
  SerialAxesMotion axes;
  axes.angle = {0.1};
  const InverseDynamicsResult r = inverseDynamics(m, motion, axes);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.failure.find("serial axes"), std::string::npos) << r.failure;
}

TEST(InverseDynamics, PlatformMotionFromPoseRatesMatchesPoseHelpers) {
  const Pose p = makePose(0.1, -0.2, 1.9, 0.1, -0.2, 0.3);
  const Vec6 rates = (Vec6() << 0.3, 0.1, -0.2, 0.5, -0.4, 0.2).finished();
  const Vec6 acc = (Vec6() << -1.0, 0.4, 0.2, 2.0, 1.0, -0.5).finished();
  const PlatformMotion m = platformMotionFromPoseRates(p, rates, acc);
  EXPECT_EQ(m.pose, p);
  EXPECT_EQ(m.twist, twistFromPoseRates(p, rates));
  EXPECT_EQ(m.twist_dot, twistDotFromPoseRates(p, rates, acc));
}

TEST(InverseDynamics, ActuatorMotionIsReported) {
  const Model m = test::rss6();
  const SumOfSines traj(m, 0.7, 5);
  const PlatformMotion motion = traj.motion(0.8);
  VecN q, qd, qdd;
  ASSERT_TRUE(actuatorMotion(m, motion.pose, motion.twist, motion.twist_dot, q, qd, qdd));
  const InverseDynamicsResult r = inverseDynamics(m, motion);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.actuator_positions, q);
  EXPECT_EQ(r.actuator_velocities, qd);
  EXPECT_EQ(r.actuator_accelerations, qdd);
}

// Series: the three-point differences are second order on a uniform grid
// (acceleration error h^2/12 x^(4)), first order on a non-uniform one
// (error ~ (h2 - h1)/3 x^(3)).
void checkSeries(const NamedModel& nm, double jitter, double tolerance) {
  const Model& m = nm.model;
  const SumOfSines traj(m, nm.scale, 6);
  std::vector<double> times;
  std::vector<Pose> poses;
  for (int k = 0; k <= 400; ++k) {
    times.push_back(0.5 + 1e-3 * k + (k % 3 == 1 ? jitter : 0.0));
    poses.push_back(traj.pose(times.back()));
  }
  const InverseDynamicsSeries s = inverseDynamicsSeries(m, times, poses);
  ASSERT_TRUE(s.invalid_samples.empty()) << nm.name;
  ASSERT_EQ(s.time, times);
  ASSERT_EQ(s.actuator_efforts.rows(), 401);
  ASSERT_EQ(s.actuator_efforts.cols(), m.legCount());
  ASSERT_EQ(s.axis_torques.rows(), 401);
  ASSERT_EQ(s.axis_torques.cols(), static_cast<int>(m.serial_axes.size()));
  std::vector<InverseDynamicsResult> exact;
  double peak = 0.0, axis_peak = 0.0;
  for (int k = 0; k <= 400; k += 10) {
    exact.push_back(inverseDynamics(m, traj.motion(times[k])));
    peak = std::max(peak, exact.back().actuator_efforts.cwiseAbs().maxCoeff());
    for (const SerialAxisLoad& a : exact.back().axes) axis_peak = std::max(axis_peak, std::abs(a.joint_torque));
  }
  for (int k = 0; k <= 400; k += 10) {
    const InverseDynamicsResult& r = exact[k / 10];
    // The end samples use their neighbour's stencil: first-order accelerations
    // (error ~ h x^(3), about h w = 1e-2 of the inertial part).
    const double tol = (k == 0 || k == 400) ? std::max(tolerance, 3e-2) : tolerance;
    for (int i = 0; i < m.legCount(); ++i)
      EXPECT_NEAR(s.actuator_efforts(k, i), r.actuator_efforts[i], tol * peak) << nm.name << " sample " << k;
    for (std::size_t a = 0; a < r.axes.size(); ++a)
      EXPECT_NEAR(s.axis_torques(k, a), r.axes[a].joint_torque, tol * axis_peak)
          << nm.name << " sample " << k << " axis " << a;
  }
}

TEST(InverseDynamics, SeriesMatchesExactMotion) {
  for (const NamedModel& nm : powerBalanceModels()) {
    checkSeries(nm, 0.0, 1e-4);
    checkSeries(nm, 2e-4, 1e-2);
  }
}

TEST(InverseDynamics, SeriesUnwrapsAnglesAndFlagsUnreachableSamples) {
  const Model m = test::regularHexapod();
  std::vector<double> times;
  std::vector<Pose> poses, unwrapped;
  for (int k = 0; k < 21; ++k) {
    times.push_back(0.01 * k);
    Pose p = m.home;
    p[kYaw] = std::numbers::pi - 0.05 + 0.005 * k;  // crosses +pi
    unwrapped.push_back(p);
    p[kYaw] = wrapAngle(p[kYaw]);
    poses.push_back(p);
  }
  // A large yaw is out of the joint cones but the legs still close.
  const InverseDynamicsSeries a = inverseDynamicsSeries(m, times, poses);
  const InverseDynamicsSeries b = inverseDynamicsSeries(m, times, unwrapped);
  EXPECT_TRUE(a.invalid_samples.empty());
  EXPECT_LT((a.actuator_efforts - b.actuator_efforts).cwiseAbs().maxCoeff(),
            1e-6 * b.actuator_efforts.cwiseAbs().maxCoeff());

  const Model lift = test::lift();
  std::vector<Pose> lift_poses(5, lift.home);
  lift_poses[2][kZ] += 3.0;
  const InverseDynamicsSeries c = inverseDynamicsSeries(lift, {0.0, 0.1, 0.2, 0.3, 0.4}, lift_poses);
  ASSERT_EQ(c.invalid_samples, std::vector<int>{2});
  EXPECT_TRUE(std::isnan(c.actuator_efforts(2, 0)));
  EXPECT_TRUE(std::isfinite(c.actuator_efforts(4, 0)));
}

TEST(InverseDynamics, EnergyOfAPlatformAtRestIsItsPotentialEnergy) {
  const Model m = project("dlr_8dof.json").model;
  PlatformMotion motion;
  motion.pose = m.home;
  InverseDynamicsOptions massless;
  massless.include_legs = false;
  const MechanicalEnergy e = mechanicalEnergy(m, motion, {}, massless);
  EXPECT_EQ(e.kinetic, 0.0);
  // Bodies: platform and payload at home, axis 7's body, axis 8's and the cabin.
  double pe =
      kG * (m.platform.mass * (m.home.z() + m.platform.com.z()) + m.payload.mass * (m.home.z() + m.payload.com.z()));
  const std::vector<double> zero(2, 0.0);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Isometry3d T = serialAxisFrame(m, m.home, zero, k);
    pe += kG * m.serial_axes[k].moving.mass * (T * m.serial_axes[k].moving.com).z();
    if (k == 1) pe += kG * m.cabin.mass * (T * m.cabin.com).z();
  }
  EXPECT_NEAR(e.potential, pe, 1e-9 * pe);
}

}  // namespace
}  // namespace stewart
