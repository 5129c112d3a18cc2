#include "engine/dynamics/serial_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_data.hpp"

namespace stewart {
namespace {

constexpr double kG = 9.81;
const Vec3 kGravity(0.0, 0.0, -kG);

Model dlr() {
  return loadProject(test::sourceDir() / "projects" / "dlr_8dof.json").model;
}

// Two axes with tilted frames, off-axis centres of mass and full inertia
// tensors on the regular test hexapod.
Model tiltedAxes() {
  return test::withTiltedSerialAxes(test::regularHexapod());
}

// Everything axis 7 carries, in the base frame, computed from the model's
// definition with serialAxisFrame.
struct Above {
  struct Body {
    double mass;
    Vec3 com;      // base frame
    Mat3 inertia;  // about the com, base axes
  };
  std::vector<Body> bodies;
  Vec3 origin, axis;  // axis 7's joint
  double mass() const {
    double m = 0;
    for (const Body& b : bodies) m += b.mass;
    return m;
  }
  Vec3 com() const {
    Vec3 c = Vec3::Zero();
    for (const Body& b : bodies) c += b.mass * b.com;
    return c / mass();
  }
  // Moment of inertia about axis 7 (parallel-axis theorem).
  double inertiaAboutAxis() const {
    double I = 0;
    for (const Body& b : bodies) {
      const Vec3 r = b.com - origin;
      const Vec3 perp = r - r.dot(axis) * axis;
      I += axis.dot(b.inertia * axis) + b.mass * perp.squaredNorm();
    }
    return I;
  }
  // Torque about axis 7 that holds everything against gravity.
  double gravityTorque() const {
    double t = 0;
    for (const Body& b : bodies) t += (b.com - origin).cross(-b.mass * kGravity).dot(axis);
    return t;
  }
};

Above above7(const Model& m, const Pose& pose, const std::vector<double>& angles) {
  Above a;
  const Eigen::Isometry3d T7 = serialAxisFrame(m, pose, angles, 0);
  const Eigen::Isometry3d T8 = serialAxisFrame(m, pose, angles, 1);
  a.origin = T7.translation();
  a.axis = T7.linear().col(2);
  auto add = [&](const RigidBodyInertia& b, const Eigen::Isometry3d& T) {
    a.bodies.push_back({b.mass, T * b.com, T.linear() * b.inertia * T.linear().transpose()});
  };
  add(m.serial_axes[0].moving, T7);
  add(m.serial_axes[1].moving, T8);
  add(m.cabin, T8);
  return a;
}

SerialChainResult<double> chainAt(const Model& m, const Pose& pose, const std::vector<double>& angle,
                                  const std::vector<double>& velocity, const std::vector<double>& acceleration,
                                  const Vec3& gravity = kGravity) {
  return serialChainDynamics<double>(m.serial_axes, m.cabin, chainPlatformMotion(pose, Twist::Zero(), Twist::Zero()),
                                     angle, velocity, acceleration, gravity);
}

// Test 3: platform at rest, axis 7 accelerating with axis 8 fixed.
TEST(SerialChain, Axis7TorqueIsTotalInertiaTimesAcceleration) {
  for (const Model& m : {dlr(), tiltedAxes()}) {
    const Pose pose = m.home + (Pose() << 0.02, -0.01, 0.03, 0.04, -0.03, 0.1).finished();
    const std::vector<double> angles = {0.7, 0.4};
    const Above a = above7(m, pose, angles);
    const double I = a.inertiaAboutAxis() + m.serial_axes[0].reflectedInertia();
    for (double alpha : {0.0, 1.745, -0.9}) {
      const auto r = chainAt(m, pose, angles, {0.0, 0.0}, {alpha, 0.0});
      EXPECT_NEAR(r.axes[0].joint_torque, I * alpha + a.gravityTorque(), 1e-9 * (I + a.mass())) << m.name;
      // Interface of axis 7: force = total mass above x (a_com - g).
      const Vec3 a_com = alpha * a.axis.cross(a.com() - a.origin);
      EXPECT_LT((r.axes[0].interface.force - a.mass() * (a_com - kGravity)).norm(), 1e-9 * a.mass() * kG) << m.name;
      EXPECT_LT((r.axes[0].joint_origin - a.origin).norm(), 1e-12);
      EXPECT_LT((r.axes[0].joint_axis - a.axis).norm(), 1e-12);
    }
    // Without gravity only the inertia remains.
    const auto r = chainAt(m, pose, angles, {0.0, 0.0}, {2.0, 0.0}, Vec3::Zero());
    EXPECT_NEAR(r.axes[0].joint_torque, 2.0 * I, 1e-9 * I) << m.name;
  }
}

TEST(SerialChain, DlrTorqueAtRatedAcceleration) {
  // DLR axis 7 is vertical on a level platform: no gravity torque, the
  // torque at 100 deg/s^2 is the inertia alone.
  const Model m = dlr();
  const double alpha = 100.0 * std::numbers::pi / 180.0;
  const Above a = above7(m, m.home, {0.0, 0.0});
  EXPECT_NEAR(a.gravityTorque(), 0.0, 1e-9);
  const auto r = chainAt(m, m.home, {0.0, 0.0}, {0.0, 0.0}, {alpha, 0.0});
  EXPECT_NEAR(r.axes[0].joint_torque, (a.inertiaAboutAxis() + m.serial_axes[0].reflectedInertia()) * alpha, 1e-9);
  // Hand value from the project file: every centre of mass lies on the
  // vertical axis 7 at these angles (axis 8's on its roll axis, the cabin's
  // 0.1 m offset along axis 8's x, which is vertical since axis 8's frame is
  // turned 90 deg about y). So: axis 7's own I_zz = 300, axis 8's and the
  // cabin's I_xx = 20 and 300, and the reflected 50^2 (0.01 + 0.002) = 30.
  const double hand = 300.0 + 20.0 + 300.0;
  EXPECT_NEAR(a.inertiaAboutAxis(), hand, 1e-9);
  EXPECT_NEAR(r.axes[0].joint_torque, (hand + 30.0) * alpha, 1e-9);
}

TEST(SerialChain, SpinningAxisCentripetalForceAndEnergy) {
  const Model m = tiltedAxes();
  const Pose pose = m.home;
  const std::vector<double> angles = {-0.4, 1.1};
  const double w = 2.5;
  const Above a = above7(m, pose, angles);
  const auto r = chainAt(m, pose, angles, {w, 0.0}, {0.0, 0.0});
  const Vec3 rc = a.com() - a.origin;
  const Vec3 a_com = w * w * a.axis.cross(a.axis.cross(rc));
  EXPECT_LT((r.axes[0].interface.force - a.mass() * (a_com - kGravity)).norm(), 1e-9 * a.mass() * kG);
  const double ke = 0.5 * (a.inertiaAboutAxis() + m.serial_axes[0].reflectedInertia()) * w * w;
  EXPECT_NEAR(r.kinetic_energy, ke, 1e-9 * ke);
  double pe = 0;
  for (const auto& b : a.bodies) pe += b.mass * kG * b.com.z();
  EXPECT_NEAR(r.potential_energy, pe, 1e-9 * pe);
}

TEST(SerialChain, WrenchOnPlatformIsTheInterfaceReaction) {
  const Model m = tiltedAxes();
  ChainPlatformMotion<double> p = chainPlatformMotion(m.home, (Twist() << 0.1, -0.2, 0.3, 0.2, -0.1, 0.4).finished(),
                                                      (Twist() << 1.0, 0.5, -0.3, -0.7, 0.9, 0.2).finished());
  const auto r = serialChainDynamics<double>(m.serial_axes, m.cabin, p, {0.3, -0.8}, {1.2, -0.7}, {0.5, 2.0}, kGravity);
  const Vec3 o = r.axes[0].joint_origin;
  EXPECT_LT((r.on_platform.force + r.axes[0].interface.force).norm(), 1e-12);
  EXPECT_LT(
      (r.on_platform.moment + r.axes[0].interface.moment + (o - p.origin).cross(r.axes[0].interface.force)).norm(),
      1e-9);
  // Axis 8's interface is contained in axis 7's: the difference is axis 7's body alone.
  EXPECT_GT(r.axes[0].interface.force.norm(), r.axes[1].interface.force.norm() * 0.5);
}

TEST(SerialChain, InverseDynamicsUsesTheChain) {
  const Model m = tiltedAxes();
  const Pose pose = m.home + (Pose() << 0.05, 0.02, -0.04, 0.05, 0.03, -0.1).finished();
  const Twist tw = (Twist() << 0.1, -0.2, 0.3, 0.2, -0.1, 0.4).finished();
  const Twist twd = (Twist() << 1.0, 0.5, -0.3, -0.7, 0.9, 0.2).finished();
  SerialAxesMotion axes;
  axes.angle = {0.3, -0.8};
  axes.velocity = {1.2, -0.7};
  axes.acceleration = {0.5, 2.0};
  PlatformMotion motion;
  motion.pose = pose;
  motion.twist = tw;
  motion.twist_dot = twd;
  const InverseDynamicsResult id = inverseDynamics(m, motion, axes);
  ASSERT_TRUE(id.valid);
  const auto r = serialChainDynamics<double>(m.serial_axes, m.cabin, chainPlatformMotion(pose, tw, twd), axes.angle,
                                             axes.velocity, axes.acceleration, kGravity);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(id.axes[k].joint_torque, r.axes[k].joint_torque);
    EXPECT_EQ(id.axes[k].motor_torque, r.axes[k].joint_torque / m.serial_axes[k].gear_ratio);
    EXPECT_EQ(id.axes[k].interface.force, r.axes[k].interface.force);
    EXPECT_EQ(id.axes[k].interface.moment, r.axes[k].interface.moment);
  }
}

TEST(SerialChain, NoAxesNoLoads) {
  const Model m = test::regularHexapod();
  const auto r = chainAt(m, m.home, {}, {}, {});
  EXPECT_TRUE(r.axes.empty());
  EXPECT_EQ(r.on_platform.force, Vec3::Zero());
  EXPECT_EQ(r.kinetic_energy, 0.0);
}

TEST(SerialChain, TemplatedPlatformMotionMatchesPoseHelpers) {
  const Pose p = makePose(0.1, -0.2, 1.9, 0.1, -0.2, 0.3);
  const Vec6 rates = (Vec6() << 0.3, 0.1, -0.2, 0.5, -0.4, 0.2).finished();
  const Vec6 acc = (Vec6() << -1.0, 0.4, 0.2, 2.0, 1.0, -0.5).finished();
  const auto c = chainPlatformMotionFromPoseRates<double>(p, rates, acc);
  const Twist tw = twistFromPoseRates(p, rates), twd = twistDotFromPoseRates(p, rates, acc);
  EXPECT_LT((c.rotation - rotationOf(p)).norm(), 1e-15);
  EXPECT_EQ(c.origin, p.head<3>());
  EXPECT_LT((c.velocity - tw.head<3>()).norm(), 1e-15);
  EXPECT_LT((c.angular_velocity - tw.tail<3>()).norm(), 1e-15);
  EXPECT_LT((c.acceleration - twd.head<3>()).norm(), 1e-15);
  EXPECT_LT((c.angular_acceleration - twd.tail<3>()).norm(), 1e-14);
}

// Test 5: the same template with Eigen's forward-mode AutoDiff.
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
constexpr int kVars = 2;  // 0: axis 7 acceleration, 1: platform roll rate

AD variable(double value, int index) {
  return AD(value, Eigen::VectorXd::Unit(kVars, index));
}
AD constant(double value) {
  return AD(value, Eigen::VectorXd::Zero(kVars));
}
Vec6T<AD> constants(const Vec6& v) {
  Vec6T<AD> out;
  for (int i = 0; i < 6; ++i) out[i] = constant(v[i]);
  return out;
}

struct ChainInput {
  Pose pose;
  Vec6 rates, accelerations;
  std::vector<double> angle, velocity, acceleration;
};

double axis7Torque(const Model& m, const ChainInput& in) {
  const auto p = chainPlatformMotionFromPoseRates<double>(in.pose, in.rates, in.accelerations);
  return serialChainDynamics<double>(m.serial_axes, m.cabin, p, in.angle, in.velocity, in.acceleration, kGravity)
      .axes[0]
      .joint_torque;
}

AD axis7TorqueAd(const Model& m, const ChainInput& in) {
  Vec6T<AD> rates = constants(in.rates);
  rates[kRoll] = variable(in.rates[kRoll], 1);
  const auto p = chainPlatformMotionFromPoseRates<AD>(constants(in.pose), rates, constants(in.accelerations));
  std::vector<AD> angle, velocity, acceleration;
  for (int k = 0; k < 2; ++k) {
    angle.push_back(constant(in.angle[k]));
    velocity.push_back(constant(in.velocity[k]));
    acceleration.push_back(k == 0 ? variable(in.acceleration[k], 0) : constant(in.acceleration[k]));
  }
  const auto r = serialChainDynamics<AD>(m.serial_axes, m.cabin, p, angle, velocity, acceleration, kGravity);
  return r.axes[0].joint_torque;
}

TEST(SerialChain, AutoDiffDerivativesOfTheAxis7Torque) {
  for (const Model& m : {dlr(), tiltedAxes()}) {
    // At rest (test 3's state) and while everything moves.
    ChainInput rest{m.home + (Pose() << 0.02, -0.01, 0.03, 0.04, -0.03, 0.1).finished(),
                    Vec6::Zero(),
                    Vec6::Zero(),
                    {0.7, 0.4},
                    {0.0, 0.0},
                    {1.3, 0.0}};
    ChainInput moving = rest;
    moving.rates << 0.1, -0.2, 0.15, 0.3, -0.25, 0.2;
    moving.accelerations << 0.5, 0.3, -0.4, 1.1, 0.8, -0.6;
    moving.velocity = {1.4, -0.9};
    moving.acceleration = {0.8, 1.5};
    for (const ChainInput& in : {rest, moving}) {
      const AD tau = axis7TorqueAd(m, in);
      ASSERT_EQ(tau.derivatives().size(), kVars);
      EXPECT_NEAR(tau.value(), axis7Torque(m, in), 1e-12 * (1.0 + std::abs(tau.value())));
      // d tau / d alpha_7 = inertia about axis 7 of everything above + reflected inertia.
      const double inertia = above7(m, in.pose, in.angle).inertiaAboutAxis() + m.serial_axes[0].reflectedInertia();
      EXPECT_NEAR(tau.derivatives()[0], inertia, 1e-10 * inertia) << m.name;
      // d tau / d roll rate against a central difference (tau is quadratic in
      // the rates, so the difference is exact up to rounding).
      const double h = 1e-4;
      ChainInput up = in, down = in;
      up.rates[kRoll] += h;
      down.rates[kRoll] -= h;
      const double fd = (axis7Torque(m, up) - axis7Torque(m, down)) / (2 * h);
      EXPECT_NEAR(tau.derivatives()[1], fd, 1e-7 * (1.0 + std::abs(fd))) << m.name;
    }
    // The platform's roll rate does matter while the axes move.
    EXPECT_GT(std::abs(axis7TorqueAd(m, moving).derivatives()[1]), 1e-3) << m.name;
  }
}

}  // namespace
}  // namespace stewart
