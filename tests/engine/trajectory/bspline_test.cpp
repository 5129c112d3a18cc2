#include "engine/trajectory/bspline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

std::vector<double> randomControl(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(n);
  for (double& x : c) x = u(rng);
  return c;
}

// Times spread over [0, t_end], including the ends and the knots.
std::vector<double> sampleTimes(const CubicBSpline& s) {
  std::vector<double> t;
  for (int k = 0; k <= 997; ++k) t.push_back(s.endTime() * k / 997.0);
  for (int k = 0; k <= s.controlPointCount() + 3; ++k) t.push_back(s.knot(k));
  return t;
}

TEST(BSpline, KnotVectorIsClampedAndUniform) {
  const CubicBSpline s(30, 5.0);  // paper 000: N = 30 over t_end = 5 s (axis 7)
  EXPECT_EQ(s.controlPointCount(), 30);
  EXPECT_EQ(s.spanCount(), 27);
  EXPECT_DOUBLE_EQ(s.knotSpacing(), 5.0 / 27.0);
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(s.knot(k), 0.0);
  for (int k = 30; k <= 33; ++k) EXPECT_EQ(s.knot(k), 5.0);
  for (int k = 4; k < 30; ++k) EXPECT_NEAR(s.knot(k) - s.knot(k - 1), 5.0 / 27.0, 1e-15);
  EXPECT_EQ(s.grevilleAbscissa(0), 0.0);
  EXPECT_EQ(s.grevilleAbscissa(29), 5.0);
  EXPECT_TRUE(s.isRestControlPoint(2));
  EXPECT_FALSE(s.isRestControlPoint(3));
  EXPECT_FALSE(s.isRestControlPoint(26));
  EXPECT_TRUE(s.isRestControlPoint(27));
}

TEST(BSpline, BasisIsAPartitionOfUnity) {
  for (int n : {4, 5, 7, 30}) {
    const CubicBSpline s(n, 3.0);
    for (double t : sampleTimes(s)) {
      int first = -1;
      double N[4], dN[4], ddN[4];
      s.basis(t, first, N, dN, ddN);
      ASSERT_GE(first, 0);
      ASSERT_LE(first + 3, n - 1);
      double sum = 0, dsum = 0, ddsum = 0;
      for (int j = 0; j < 4; ++j) {
        EXPECT_GE(N[j], -1e-15);
        sum += N[j];
        dsum += dN[j];
        ddsum += ddN[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "N=" << n << " t=" << t;
      EXPECT_NEAR(dsum, 0.0, 1e-11) << "N=" << n << " t=" << t;
      EXPECT_NEAR(ddsum, 0.0, 1e-9) << "N=" << n << " t=" << t;
    }
  }
}

TEST(BSpline, InterpolatesTheFirstAndLastControlPoints) {
  const CubicBSpline s(30, 5.0);
  const std::vector<double> c = randomControl(30, 1);
  EXPECT_NEAR(s.value(c, 0.0), c.front(), 1e-15);
  EXPECT_NEAR(s.value(c, 5.0), c.back(), 1e-15);
  // Clamped ends: q'(0) = 3 (c1 - c0) / h.
  EXPECT_NEAR(s.derivative(c, 0.0), 3.0 * (c[1] - c[0]) / s.knotSpacing(), 1e-12);
  EXPECT_NEAR(s.derivative(c, 5.0), 3.0 * (c[29] - c[28]) / s.knotSpacing(), 1e-12);
}

TEST(BSpline, FourControlPointsAreABezierCurve) {
  const CubicBSpline s(4, 2.0);
  const std::vector<double> c{0.3, -1.0, 2.0, 0.5};
  for (double t = 0; t <= 2.0; t += 0.05) {
    const double u = t / 2.0, v = 1 - u;
    const double bezier = v * v * v * c[0] + 3 * v * v * u * c[1] + 3 * v * u * u * c[2] + u * u * u * c[3];
    EXPECT_NEAR(s.value(c, t), bezier, 1e-14) << t;
  }
}

TEST(BSpline, DerivativesMatchCentralDifferences) {
  for (int n : {4, 6, 30}) {
    const CubicBSpline s(n, 5.0);
    const std::vector<double> c = randomControl(n, 2 + n);
    const double step = 1e-6 * s.endTime();
    for (int k = 1; k < 400; ++k) {
      double t = s.endTime() * k / 400.0;
      // Keep each stencil inside one knot span, where the spline is one cubic polynomial.
      const double local = std::fmod(t, s.knotSpacing());
      if (local < 2 * step || s.knotSpacing() - local < 2 * step) continue;
      double q, qd, qdd;
      s.evaluate(c, t, q, qd, qdd);
      const double fd1 = (s.value(c, t + step) - s.value(c, t - step)) / (2 * step);
      const double fd2 = (s.derivative(c, t + step) - s.derivative(c, t - step)) / (2 * step);
      const double scale1 = std::max(1.0, std::abs(qd)), scale2 = std::max(1.0, std::abs(qdd));
      EXPECT_NEAR(qd, fd1, 1e-6 * scale1) << "N=" << n << " t=" << t;
      EXPECT_NEAR(qdd, fd2, 1e-6 * scale2) << "N=" << n << " t=" << t;
      EXPECT_DOUBLE_EQ(q, s.value(c, t));
      EXPECT_DOUBLE_EQ(qdd, s.secondDerivative(c, t));
    }
  }
}

TEST(BSpline, VelocityAndAccelerationAreContinuousAcrossKnots) {
  const CubicBSpline s(30, 5.0);
  const std::vector<double> c = randomControl(30, 9);
  const double eps = 1e-9;
  for (int k = 4; k < 30; ++k) {
    const double t = s.knot(k);
    EXPECT_NEAR(s.derivative(c, t - eps), s.derivative(c, t + eps), 1e-5) << "knot " << k;
    EXPECT_NEAR(s.secondDerivative(c, t - eps), s.secondDerivative(c, t + eps), 1e-4) << "knot " << k;
  }
}

// Paper 000: q(0) = q(t_end) = q_neutral with zero velocity and acceleration.
TEST(BSpline, ThreeEqualControlPointsAtEachEndStartAndStopAtRest) {
  for (double t_end : {5.0, 3.0}) {
    const CubicBSpline s(30, t_end);
    std::vector<double> c = randomControl(30, 4);
    const double neutral = 0.25;
    for (int k = 0; k < 30; ++k)
      if (s.isRestControlPoint(k)) c[k] = neutral;
    double q, qd, qdd;
    for (double t : {0.0, t_end}) {
      s.evaluate(c, t, q, qd, qdd);
      EXPECT_NEAR(q, neutral, 1e-15);
      EXPECT_NEAR(qd, 0.0, 1e-12);
      EXPECT_NEAR(qdd, 0.0, 1e-10);
    }
    // Only two equal points: velocity zero, acceleration not.
    c[2] = neutral + 0.5;
    s.evaluate(c, 0.0, q, qd, qdd);
    EXPECT_NEAR(qd, 0.0, 1e-12);
    EXPECT_GT(std::abs(qdd), 1.0);
  }
}

TEST(BSpline, ClampsTimesOutsideTheRange) {
  const CubicBSpline s(8, 1.0);
  const std::vector<double> c = randomControl(8, 3);
  EXPECT_EQ(s.value(c, -0.5), s.value(c, 0.0));
  EXPECT_EQ(s.value(c, 1.5), s.value(c, 1.0));
}

TEST(BSpline, RejectsTooFewControlPointsAndBadEndTimes) {
  EXPECT_THROW(CubicBSpline(3, 1.0), InputError);
  EXPECT_THROW(CubicBSpline(30, 0.0), InputError);
  EXPECT_THROW(CubicBSpline(30, std::nan("")), InputError);
}

}  // namespace
}  // namespace stewart
