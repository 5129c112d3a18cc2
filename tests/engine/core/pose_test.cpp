#include "engine/core/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace stewart {
namespace {

constexpr double kPi = std::numbers::pi;

Mat3 referenceRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 unskew(const Mat3& m) {
  return Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / 2.0;
}

TEST(Pose, RotationFromRpyMatchesAngleAxisProduct) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int k = 0; k < 500; ++k) {
    const double r = u(rng), p = u(rng), y = u(rng);
    const Mat3 R = rotationFromRpy(r, p, y);
    EXPECT_LT((R - referenceRotation(r, p, y)).norm(), 1e-14) << r << " " << p << " " << y;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-14);
  }
  // Single-axis checks pin the sign convention.
  const Mat3 Rz = rotationFromRpy(0, 0, kPi / 2);
  EXPECT_LT((Rz * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  const Mat3 Ry = rotationFromRpy(0, kPi / 2, 0);
  EXPECT_LT((Ry * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-15);
  const Mat3 Rx = rotationFromRpy(kPi / 2, 0, 0);
  EXPECT_LT((Rx * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-15);
}

TEST(Pose, RotationOfAndTransformOfUsePoseAngles) {
  const Pose p = makePose(0.1, -0.2, 0.3, 0.4, -0.5, 0.6);
  EXPECT_LT((rotationOf(p) - referenceRotation(0.4, -0.5, 0.6)).norm(), 1e-14);
  const Eigen::Isometry3d T = transformOf(p);
  EXPECT_LT((T.translation() - Vec3(0.1, -0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((T.linear() - referenceRotation(0.4, -0.5, 0.6)).norm(), 1e-14);
  EXPECT_LT((poseFromTransform(T) - p).norm(), 1e-13);
}

TEST(Pose, RpyFromRotationRoundTrip) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-kPi + 1e-6, kPi - 1e-6);
  std::uniform_real_distribution<double> pit(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 rpy(ang(rng), pit(rng), ang(rng));
    const Vec3 back = rpyFromRotation(referenceRotation(rpy[0], rpy[1], rpy[2]));
    EXPECT_LT((back - rpy).norm(), 1e-10) << rpy.transpose() << " -> " << back.transpose();
  }
}

TEST(Pose, RpyFromRotationAtGimbalLockReproducesRotation) {
  for (double pitch : {kPi / 2, -kPi / 2}) {
    const Mat3 R = referenceRotation(0.3, pitch, -0.2);
    const Vec3 rpy = rpyFromRotation(R);
    EXPECT_NEAR(rpy[1], pitch, 1e-7);
    EXPECT_LT((rotationFromRpy(rpy[0], rpy[1], rpy[2]) - R).norm(), 1e-7);
  }
}

TEST(Pose, AngularVelocityMapMatchesFiniteDifferenceOfR) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Vec3 rpy(u(rng) * 2.0, u(rng), u(rng) * 2.0);
    const Vec3 rate(u(rng), u(rng), u(rng));
    const Vec3 a = rpy + h * rate, b = rpy - h * rate;
    const Mat3 Rdot = (referenceRotation(a[0], a[1], a[2]) - referenceRotation(b[0], b[1], b[2])) / (2 * h);
    const Mat3 R = referenceRotation(rpy[0], rpy[1], rpy[2]);
    const Mat3 w_hat = Rdot * R.transpose();
    // w_hat must be skew-symmetric and equal skew(E * rate).
    EXPECT_LT((w_hat + w_hat.transpose()).norm(), 1e-8);
    const Vec3 w_fd = unskew(w_hat);
    const Vec3 w = angularVelocityMap(rpy[0], rpy[1], rpy[2]) * rate;
    EXPECT_LT((w - w_fd).norm(), 1e-8) << w.transpose() << " vs " << w_fd.transpose();
  }
}

TEST(Pose, AngularVelocityMapDotMatchesFiniteDifferenceOfE) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Vec3 rpy(u(rng) * 2.0, u(rng), u(rng) * 2.0);
    const Vec3 rate(u(rng), u(rng), u(rng));
    const Vec3 a = rpy + h * rate, b = rpy - h * rate;
    const Mat3 Ed_fd = (angularVelocityMap(a[0], a[1], a[2]) - angularVelocityMap(b[0], b[1], b[2])) / (2 * h);
    const Mat3 Ed = angularVelocityMapDot(rpy, rate);
    EXPECT_LT((Ed - Ed_fd).norm(), 1e-8);
  }
}

TEST(Pose, TwistFromPoseRatesAndItsDerivative) {
  // Along a smooth path, twistDotFromPoseRates must be the time derivative of
  // twistFromPoseRates.
  auto path = [](double t) {
    return makePose(0.1 * std::sin(t), 0.2 * std::cos(t), 0.3 * t, 0.5 * std::sin(1.3 * t), 0.4 * std::cos(0.7 * t),
                    0.9 * std::sin(0.5 * t));
  };
  auto rates = [](double t) {
    return makePose(0.1 * std::cos(t), -0.2 * std::sin(t), 0.3, 0.65 * std::cos(1.3 * t), -0.28 * std::sin(0.7 * t),
                    0.45 * std::cos(0.5 * t));
  };
  auto accels = [](double t) {
    return makePose(-0.1 * std::sin(t), -0.2 * std::cos(t), 0.0, -0.845 * std::sin(1.3 * t), -0.196 * std::cos(0.7 * t),
                    -0.225 * std::sin(0.5 * t));
  };
  const double h = 1e-5;
  for (double t : {0.0, 0.4, 1.1, 2.5}) {
    const Twist tw = twistFromPoseRates(path(t), rates(t));
    EXPECT_LT((tw.head<3>() - rates(t).head<3>()).norm(), 1e-15);
    const Twist fd =
        (twistFromPoseRates(path(t + h), rates(t + h)) - twistFromPoseRates(path(t - h), rates(t - h))) / (2 * h);
    const Twist td = twistDotFromPoseRates(path(t), rates(t), accels(t));
    EXPECT_LT((td - fd).norm(), 1e-8) << "t=" << t;
  }
}

TEST(Pose, WrapAngle) {
  EXPECT_NEAR(wrapAngle(0.0), 0.0, 1e-15);
  EXPECT_NEAR(wrapAngle(kPi), kPi, 1e-15);   // pi stays (interval is (-pi, pi])
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-15);  // -pi maps to pi
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(wrapAngle(-2 * kPi + 0.25), 0.25, 1e-14);
  EXPECT_NEAR(wrapAngle(7.0), 7.0 - 2 * kPi, 1e-14);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2 * kPi, 1e-14);
  EXPECT_NEAR(wrapAngle(100.0), 100.0 - 32 * kPi, 1e-12);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-50, 50);
  for (int k = 0; k < 1000; ++k) {
    const double a = u(rng);
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-9);
  }
}

TEST(Pose, SkewIsCrossProduct) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace stewart
