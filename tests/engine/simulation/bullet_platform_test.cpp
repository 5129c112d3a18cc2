#include "engine/simulation/bullet_platform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"

namespace stewart {
namespace {

const Model& projectModel(const std::string& name) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it =
        cache
            .emplace(name, loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json")).model)
            .first;
  return it->second;
}

const char* const kProjects[] = {"dlr_8dof", "organ_breathing", "stewart_lift"};

// A pose away from home that every family can reach: shifted and turned
// (the lift only in z, roll and pitch, its guidance holds the rest).
Pose offsetPose(const Model& m) {
  Pose p = m.home;
  const double L = m.characteristic_length;
  p[kZ] += 0.02 * L;
  p[kRoll] += 0.02;
  p[kPitch] -= 0.015;
  if (m.family != Family::Rss3Lift) {
    p[kX] += 0.03 * L;
    p[kY] -= 0.02 * L;
    p[kYaw] += 0.03;
  }
  return p;
}

// A twist the mechanism can have at `pose` (the lift: no x, y or yaw rate).
Twist testTwist(const Model& m, const Pose& pose) {
  const double L = m.characteristic_length;
  Vec6 rates;
  rates << 0.05 * L, -0.03 * L, 0.04 * L, 0.1, -0.08, 0.12;
  for (int c = 0; c < 6; ++c)
    if (!m.free_coordinates[c]) rates[c] = 0.0;
  return twistFromPoseRates(pose, rates);
}

// --- Holding efforts by virtual work, independent of engine/dynamics --------
//
// The potential energy V of every body the model describes (platform,
// payload, leg parts at their IK positions, serial axes and cabin) is a
// function of the free pose coordinates s and the axis angles. In static
// equilibrium the efforts' virtual work balances V's:
//   f . dq = dV  for every ds   =>   J_dof^T f = dV/ds,
// with J_dof = analyzeJacobian(...).dof_jacobian (dq = J_dof ds); the lift's
// guidance takes what its three arms do not. The legs' own gravity is
// included: their parts move with the IK, so dV/ds holds it (the same as
// mapping each part's weight through its own Jacobian). The serial axes are
// held by tau_k = dV/dtheta_k. dV by central differences (h = 1e-6).

double potentialEnergy(const Model& m, const Pose& pose, const std::vector<double>& angles, const Vec3& g) {
  VecN q;
  if (!actuatorCoordinates(m, pose, q)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Isometry3d T = transformOf(pose);
  double V = 0.0;
  auto add = [&](double mass, const Vec3& com) { V -= mass * g.dot(com); };
  add(m.platform.mass, T * m.platform.com);
  add(m.payload.mass, T * m.payload.com);
  for (int i = 0; i < m.legCount(); ++i) {
    const Leg& leg = m.legs[i];
    const LegInertia& li = m.leg_inertia[i];
    const Vec3 P = T * leg.platform;
    if (m.isRotary()) {
      const Vec3 C = crankTip(leg, q[i]);
      add(li.lower_mass, leg.base + li.lower_com_distance * (C - leg.base) / leg.crank_length);
      add(li.upper_mass, P - li.upper_com_distance * (P - C) / leg.rod_length);
    } else {
      const Vec3 u = (P - leg.base).normalized();
      add(li.lower_mass, leg.base + li.lower_com_distance * u);
      add(li.upper_mass, P - li.upper_com_distance * u);
    }
  }
  const int axes = static_cast<int>(m.serial_axes.size());
  for (int k = 0; k < axes; ++k) {
    const Eigen::Isometry3d F = serialAxisFrame(m, pose, angles, k);
    add(m.serial_axes[k].moving.mass, F * m.serial_axes[k].moving.com);
    if (k == axes - 1) add(m.cabin.mass, F * m.cabin.com);
  }
  return V;
}

struct Holding {
  VecN efforts;
  std::vector<double> axis_torques;
};

Holding holdingEfforts(const Model& m, const Pose& pose, const Vec3& g) {
  const std::vector<double> angles(m.serial_axes.size(), 0.0);
  const std::vector<int> free = m.freeCoordinateIndices();
  const double h = 1e-6;
  Eigen::VectorXd dV(free.size());
  for (std::size_t j = 0; j < free.size(); ++j) {
    Pose a = pose, b = pose;
    a[free[j]] += h;
    b[free[j]] -= h;
    dV[j] = (potentialEnergy(m, a, angles, g) - potentialEnergy(m, b, angles, g)) / (2 * h);
  }
  const Eigen::MatrixXd J = analyzeJacobian(m, pose).dof_jacobian;
  Holding out;
  out.efforts = J.transpose().fullPivLu().solve(dV);
  for (std::size_t k = 0; k < angles.size(); ++k) {
    std::vector<double> a = angles, b = angles;
    a[k] += h;
    b[k] -= h;
    out.axis_torques.push_back((potentialEnergy(m, pose, a, g) - potentialEnergy(m, pose, b, g)) / (2 * h));
  }
  return out;
}

// Largest displacement of any platform joint between two poses [m].
double jointDisplacement(const Model& m, const Pose& a, const Pose& b) {
  const Eigen::Isometry3d Ta = transformOf(a), Tb = transformOf(b);
  double d = 0.0;
  for (const Leg& leg : m.legs) d = std::max(d, (Ta * leg.platform - Tb * leg.platform).norm());
  return d;
}

class BulletPlatformProject : public ::testing::TestWithParam<const char*> {
 protected:
  const Model& model() const { return projectModel(GetParam()); }
};

// 1. The world starts assembled exactly where it was put.
TEST_P(BulletPlatformProject, AssemblyReproducesPoseAndIk) {
  const Model& m = model();
  for (const Pose& pose : {m.home, offsetPose(m)}) {
    const BulletPlatform world(m, pose);
    const PlatformPhysicsState s = world.state();
    VecN q;
    ASSERT_TRUE(actuatorCoordinates(m, pose, q));
    EXPECT_TRUE(s.finite);
    EXPECT_EQ(s.time_s, 0.0);
    EXPECT_LT((s.pose - pose).cwiseAbs().maxCoeff(), 1e-9) << s.pose.transpose();
    ASSERT_EQ(s.actuator_positions.size(), m.legCount());
    EXPECT_LT((s.actuator_positions - q).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(s.loop_drift_m, 1e-12);
    EXPECT_LT(s.twist.norm(), 1e-12);
    EXPECT_LT(s.actuator_velocities.norm(), 1e-12);
    EXPECT_EQ(s.kinetic_energy, 0.0);
    // Bullet's bodies carry the model's masses at the model's places: the
    // potential energy matches the one computed from the model.
    const std::vector<double> zero_angles(m.serial_axes.size(), 0.0);
    const double V = potentialEnergy(m, pose, zero_angles, world.settings().gravity);
    EXPECT_NEAR(s.potential_energy, V, 1e-9 * std::abs(V));
  }
  // Every joint starts closed and consistent (a universal joint's locked
  // twist, the guidance's locked yaw): without gravity and efforts nothing
  // moves. Measured: pose change 3e-16, kinetic energy <= 1.3e-23 J.
  BulletSettings weightless;
  weightless.gravity = Vec3::Zero();
  weightless.end_stops = false;
  const Pose pose = offsetPose(m);
  BulletPlatform world(m, pose, weightless);
  for (int k = 0; k < 100; ++k) world.step(VecN::Zero(m.legCount()));
  const PlatformPhysicsState s = world.state();
  EXPECT_LT((s.pose - pose).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(s.kinetic_energy, 1e-18);
  EXPECT_LT(s.loop_drift_m, 1e-12);
}

// 1b. Leg parts start with the rates that match the platform's twist.
TEST_P(BulletPlatformProject, InitialTwistGivesMatchingLegRates) {
  const Model& m = model();
  const Pose pose = offsetPose(m);
  const Twist twist = testTwist(m, pose);
  const BulletPlatform world(m, pose, {}, {}, twist);
  const PlatformPhysicsState s = world.state();
  VecN q;
  ASSERT_TRUE(actuatorCoordinates(m, pose, q));
  const VecN qd = actuatorJacobian(m, pose, q) * twist;
  EXPECT_LT((s.twist - twist).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.actuator_velocities - qd).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(s.kinetic_energy, 0.0);
}

// 2. Holding efforts from virtual work keep the platform where it is.
// Tolerance on the largest platform joint displacement after 1 s: 1 um for
// the hexapod and the lift (measured 2.1e-7 m and 2.3e-8 m), 0.1 mm for the
// organ (measured 4.4e-6 m): constant crank torques do not hold a 6-RSS
// still, its equilibrium is unstable and a 1e-12 m disturbance from the
// first step grows 3.4-fold every 0.1 s. Loop drift: measured <= 9e-8 m;
// the hexapod's serial axes stay within 1.9e-7 rad.
TEST_P(BulletPlatformProject, HandStaticsHoldThePlatform) {
  const Model& m = model();
  const Pose pose = offsetPose(m);
  const BulletSettings settings;
  const Holding hold = holdingEfforts(m, pose, settings.gravity);
  ASSERT_TRUE(hold.efforts.allFinite());
  BulletPlatform world(m, pose, settings);
  double displacement = 0.0, drift = 0.0, axis = 0.0;
  for (int k = 0; k < 1000; ++k) {
    world.step(hold.efforts, hold.axis_torques);
    const PlatformPhysicsState s = world.state();
    ASSERT_TRUE(s.finite);
    displacement = std::max(displacement, jointDisplacement(m, s.pose, pose));
    drift = std::max(drift, s.loop_drift_m);
    for (double a : s.axis_angles) axis = std::max(axis, std::abs(a));
  }
  EXPECT_LT(displacement, m.family == Family::Rss6 ? 1e-4 : 1e-6) << GetParam();
  EXPECT_LT(drift, 1e-6);
  EXPECT_LT(axis, 1e-6);

  // Without the efforts the same platform moves by far more in the same time.
  BulletPlatform unheld(m, pose, settings);
  for (int k = 0; k < 1000; ++k) unheld.step(VecN::Zero(m.legCount()));
  EXPECT_GT(jointDisplacement(m, unheld.state().pose, pose), 1e-3 * m.characteristic_length);
}

// 3. Free motion keeps its kinetic energy. Measured over 1 s, largest
// relative change: 1.4e-6 (hexapod), 2.6e-6 (organ), 2.2e-7 (lift); loop
// drift <= 1.2e-7 m.
TEST_P(BulletPlatformProject, FreeMotionConservesKineticEnergy) {
  const Model& m = model();
  BulletSettings settings;
  settings.gravity = Vec3::Zero();
  settings.end_stops = false;
  const Twist twist = testTwist(m, m.home);
  BulletPlatform world(m, m.home, settings, {}, twist);
  const double e0 = world.state().kinetic_energy;
  ASSERT_GT(e0, 0.0);
  double drift = 0.0, worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    world.step(VecN::Zero(m.legCount()));
    const PlatformPhysicsState s = world.state();
    ASSERT_TRUE(s.finite);
    drift = std::max(drift, s.loop_drift_m);
    worst = std::max(worst, std::abs(s.kinetic_energy / e0 - 1.0));
  }
  const PlatformPhysicsState s = world.state();
  EXPECT_NEAR(s.kinetic_energy / e0, 1.0, 1e-5) << GetParam();
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(drift, 1e-6);  // the brief's bound is 0.1 mm
  EXPECT_NEAR(s.time_s, 1.0, 1e-9);
  // The platform did move (the test is not vacuous).
  EXPECT_GT(jointDisplacement(m, s.pose, m.home), 0.01 * m.characteristic_length);
  // The measured actuator rates are those of the measured twist, up to the
  // velocity the joints' drift correction adds (ERP x gap / step) and the
  // solver's residual: measured 6e-5 (hexapod), 6e-4 (organ), 4e-4 (lift) of
  // the largest rate.
  const VecN qd = actuatorJacobian(m, s.pose, s.actuator_positions) * s.twist;
  EXPECT_LT((s.actuator_velocities - qd).cwiseAbs().maxCoeff(), 2e-3 * qd.cwiseAbs().maxCoeff());
}

// 4. A NaN or an absurd effort ends in a status, not a crash.
TEST_P(BulletPlatformProject, NonFiniteEffortGivesNonFiniteState) {
  const Model& m = model();
  BulletPlatform world(m, m.home);
  VecN f = VecN::Zero(m.legCount());
  world.step(f);
  EXPECT_TRUE(world.state().finite);
  f[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(world.step(f));
  PlatformPhysicsState s = world.state();
  EXPECT_FALSE(s.finite);
  EXPECT_FALSE(s.pose.allFinite());
  // Later steps are harmless and the state stays non-finite.
  EXPECT_NO_THROW(world.step(VecN::Zero(m.legCount())));
  s = world.state();
  EXPECT_FALSE(s.finite);
  EXPECT_NEAR(s.time_s, 3 * world.settings().step_s, 1e-12);
}

TEST_P(BulletPlatformProject, AbsurdEffortsDivergeWithoutCrashing) {
  const Model& m = model();
  BulletPlatform world(m, m.home);
  VecN f = VecN::Constant(m.legCount(), 1e12);
  f[0] = -1e12;
  for (int k = 0; k < 200; ++k) EXPECT_NO_THROW(world.step(f));
  const PlatformPhysicsState s = world.state();
  EXPECT_TRUE(!s.finite || s.loop_drift_m > 1e-2) << s.loop_drift_m;
}

INSTANTIATE_TEST_SUITE_P(Projects, BulletPlatformProject, ::testing::ValuesIn(kProjects),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

TEST(BulletPlatform, NonFiniteAxisTorqueGivesNonFiniteState) {
  const Model& m = projectModel("dlr_8dof");
  BulletPlatform world(m, m.home);
  world.step(VecN::Zero(6), {0.0, std::numeric_limits<double>::infinity()});
  EXPECT_FALSE(world.state().finite);
}

TEST(BulletPlatform, RejectsPosesThatCannotCloseAndWrongEffortCounts) {
  const Model& m = projectModel("organ_breathing");
  Pose far = m.home;
  far[kZ] += 1.0;  // the rods cannot reach
  EXPECT_THROW(BulletPlatform(m, far), InputError);
  BulletPlatform world(m, m.home);
  EXPECT_THROW(world.step(VecN::Zero(3)), std::invalid_argument);
  EXPECT_THROW(world.step(VecN::Zero(6), {1.0}), std::invalid_argument);
  // The lift's guidance holds yaw at 0: a start with yaw is bad input.
  const Model& lift = projectModel("stewart_lift");
  Pose turned = lift.home;
  turned[kYaw] = 0.01;
  EXPECT_THROW(BulletPlatform(lift, turned), InputError);
}

// 5. The lift's guidance holds x, y and our yaw (R = Rz Ry Rx) at zero while
// it tilts: started tilted, with one arm's torque off balance. Measured
// over 0.5 s: x, y 6e-10 m, yaw 1.3e-7 rad. (With Bullet's RO_ZYX order the
// locked angle is not our yaw: a start tilted by 0.04 and -0.05 rad turned
// the platform by 2e-3 rad in 0.1 s.)
TEST(BulletPlatform, LiftGuidanceHoldsXYAndYawUnderAsymmetricLoad) {
  const Model& m = projectModel("stewart_lift");
  Pose pose = m.home;
  pose[kRoll] = 0.04;
  pose[kPitch] = -0.03;
  BulletSettings settings;
  settings.end_stops = false;
  Holding hold = holdingEfforts(m, pose, settings.gravity);
  hold.efforts[1] *= 1.2;
  BulletPlatform world(m, pose, settings);
  double xy = 0.0, yaw = 0.0;
  for (int k = 0; k < 500; ++k) {
    world.step(hold.efforts);
    const PlatformPhysicsState s = world.state();
    ASSERT_TRUE(s.finite);
    xy = std::max({xy, std::abs(s.pose[kX]), std::abs(s.pose[kY])});
    yaw = std::max(yaw, std::abs(s.pose[kYaw]));
  }
  EXPECT_LT(xy, 1e-6);
  EXPECT_LT(yaw, 1e-6);
  // It did tilt and heave under the unbalanced arm.
  const Pose end = world.state().pose;
  EXPECT_GT(std::abs(end[kRoll] - pose[kRoll]) + std::abs(end[kPitch] - pose[kPitch]), 1e-2);
}

// 6. A leg pushed past its stroke stops at the end stop. Leg 1 is pushed
// out (then in) while the other five are held at their home lengths by a
// stiff PD, so the platform follows a one-degree-of-freedom path. Measured:
// the stop is overrun by 0.6 mm at impact (one step of travel at 0.9 m/s)
// and the leg then rests on it within 1e-6 m.
TEST(BulletPlatform, HexapodEndStopsStopALegAtItsStroke) {
  const Model& m = projectModel("dlr_8dof");
  const ActuatorLimits& lim = m.actuator_limits[0];
  VecN q_home;
  ASSERT_TRUE(actuatorCoordinates(m, m.home, q_home));
  auto run = [&](double push, bool end_stops, double& lo, double& hi) {
    BulletSettings settings;
    settings.gravity = Vec3::Zero();
    settings.end_stops = end_stops;
    BulletPlatform world(m, m.home, settings);
    lo = 1e9;
    hi = -1e9;
    for (int k = 0; k < 3000; ++k) {
      const PlatformPhysicsState s = world.state();
      VecN f = 1e6 * (q_home - s.actuator_positions) - 3e4 * s.actuator_velocities;
      f[0] = push;
      world.step(f);
      lo = std::min(lo, world.state().actuator_positions[0]);
      hi = std::max(hi, world.state().actuator_positions[0]);
    }
    EXPECT_TRUE(world.state().finite);
    return world.state().actuator_positions[0];
  };
  double lo = 0.0, hi = 0.0;
  const double q_out = run(3000.0, true, lo, hi);
  EXPECT_LT(hi, lim.max + 2e-3);
  EXPECT_NEAR(q_out, lim.max, 1e-4);
  const double q_in = run(-3000.0, true, lo, hi);
  EXPECT_GT(lo, lim.min - 2e-3);
  EXPECT_NEAR(q_in, lim.min, 1e-4);
  // Without end stops the same push runs past the stroke.
  run(3000.0, false, lo, hi);
  EXPECT_GT(hi, lim.max + 0.05);
}

// Serial axes: start at the given angles, and an endless axis driven round
// reports a continuous (unwrapped) angle and its rate.
TEST(BulletPlatform, SerialAxesStartAtTheirAnglesAndUnwrap) {
  const Model& m = projectModel("dlr_8dof");
  ASSERT_EQ(m.serial_axes.size(), 2u);
  BulletSettings settings;
  settings.gravity = Vec3::Zero();
  BulletPlatform world(m, m.home, settings, {0.3, -2.0});
  PlatformPhysicsState s = world.state();
  ASSERT_EQ(s.axis_angles.size(), 2u);
  EXPECT_NEAR(s.axis_angles[0], 0.3, 1e-12);
  EXPECT_NEAR(s.axis_angles[1], -2.0, 1e-12);
  EXPECT_LT(s.loop_drift_m, 1e-12);
  EXPECT_LT((s.pose - m.home).cwiseAbs().maxCoeff(), 1e-12);

  double previous = s.axis_angles[1];
  double largest_jump = 0.0;
  for (int k = 0; k < 3000; ++k) {
    world.step(VecN::Zero(6), {0.0, 2000.0});
    s = world.state();
    largest_jump = std::max(largest_jump, std::abs(s.axis_angles[1] - previous));
    previous = s.axis_angles[1];
  }
  EXPECT_GT(s.axis_angles[1], -2.0 + 4.0 * M_PI);  // more than two turns
  EXPECT_LT(largest_jump, 0.1);                    // no 2 pi jumps
  EXPECT_GT(s.axis_velocities[1], 0.0);
  EXPECT_TRUE(s.finite);
  EXPECT_LT(s.loop_drift_m, 1e-4);  // measured 2.3e-5 m with the cabin at 17 rad/s
}

}  // namespace
}  // namespace stewart
