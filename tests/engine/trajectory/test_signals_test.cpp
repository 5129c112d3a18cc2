#include "engine/trajectory/test_signals.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace stewart {
namespace {

// Sign changes of v around its offset (a sample exactly at the offset counts with the next one).
int zeroCrossings(const std::vector<double>& v, double offset, std::size_t begin = 0, std::size_t end = 0) {
  if (end == 0) end = v.size();
  int count = 0;
  double previous = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    const double d = v[k] - offset;
    if (d == 0.0) continue;
    if (previous != 0.0 && (d > 0.0) != (previous > 0.0)) ++count;
    previous = d;
  }
  return count;
}

TEST(TestSignal, SampleTimesIncludeBothEnds) {
  const std::vector<double> t = sampleTimes({2.0, 100.0});
  ASSERT_EQ(t.size(), 201u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 2.0);
  EXPECT_EQ(sampleTimes({0.0, 10.0}).size(), 1u);
  EXPECT_THROW(sampleTimes({1.0, 0.0}), InputError);
  EXPECT_THROW(sampleTimes({-1.0, 10.0}), InputError);
}

TEST(TestSignal, SineHasTwoZeroCrossingsPerPeriod) {
  // 1.5 Hz over 4 s: 12 crossings; a small phase keeps samples off the zeros.
  const SineSignal s{0.02, 1.5, 0.1, 0.3};
  const std::vector<double> v = sampleTestSignal(s, {4.0, 1000.0});
  EXPECT_EQ(zeroCrossings(v, 0.3), 12);
  EXPECT_NEAR(*std::max_element(v.begin(), v.end()), 0.32, 1e-6);
  EXPECT_NEAR(v[0], 0.3 + 0.02 * std::sin(0.1), 1e-15);
}

TEST(TestSignal, ChirpFrequencyRisesLinearly) {
  // 1 -> 5 Hz over 10 s: phase 2 pi (t + 0.2 t^2); cycles in [0, 5] s = 10, in [5, 10] s = 20.
  const ChirpSignal c{1.0, 1.0, 5.0, 10.0, 0.05, 0.0};
  const SignalSampling sampling{10.0, 2000.0};
  const std::vector<double> v = sampleTestSignal(c, sampling);
  EXPECT_EQ(zeroCrossings(v, 0.0, 0, 10001), 20);
  EXPECT_EQ(zeroCrossings(v, 0.0, 10000, v.size()), 40);
  // After the sweep it stays at f1.
  std::vector<double> after;
  for (int k = 0; k <= 2000; ++k) after.push_back(evaluateTestSignal(c, 10.0 + k * 1e-3));
  EXPECT_EQ(zeroCrossings(after, 0.0), 20);  // 5 Hz for 2 s
  EXPECT_THROW(sampleTestSignal(ChirpSignal{1.0, 1.0, 2.0, 0.0, 0.0, 0.0}, sampling), InputError);
}

TEST(TestSignal, StepTimingAndSmoothRamp) {
  const StepSignal ideal{0.5, 0.01, 0.0};
  EXPECT_EQ(evaluateTestSignal(ideal, 0.4999), 0.0);
  EXPECT_EQ(evaluateTestSignal(ideal, 0.5), 0.01);
  const StepSignal ramp{0.5, 0.01, 0.2};
  EXPECT_EQ(evaluateTestSignal(ramp, 0.5), 0.0);
  EXPECT_NEAR(evaluateTestSignal(ramp, 0.6), 0.005, 1e-15);
  EXPECT_EQ(evaluateTestSignal(ramp, 0.7), 0.01);
  EXPECT_EQ(evaluateTestSignal(ramp, 3.0), 0.01);
  const std::vector<double> v = sampleTestSignal(ramp, {1.0, 100.0});
  for (std::size_t k = 1; k < v.size(); ++k) EXPECT_GE(v[k], v[k - 1]);  // monotone ramp
  EXPECT_THROW(sampleTestSignal(StepSignal{0.0, 1.0, -1.0}, {1.0, 10.0}), InputError);
}

TEST(TestSignal, PoseTrajectoryAddsToTheCentreOnOneAxis) {
  const Pose centre = makePose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
  const PoseTrajectory t = testSignalTrajectory(SineSignal{0.1, 1.0, 0.0, 0.0}, {1.0, 4.0}, kRoll, centre);
  ASSERT_EQ(t.sampleCount(), 5);
  EXPECT_NEAR(t.poses[1][kRoll], 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 0.5);
  EXPECT_THROW(testSignalTrajectory(SineSignal{}, {1.0, 4.0}, 6, centre), InputError);
}

TEST(TestSignal, ActuatorMatrixIsSamplesByActuators) {
  Eigen::VectorXd centre(3);
  centre << 0.4, 0.5, 0.6;
  const ActuatorSignalTable one = actuatorTestSignal(StepSignal{0.5, 0.02, 0.0}, 1, {1.0, 10.0}, centre);
  ASSERT_EQ(one.values.rows(), 11);
  ASSERT_EQ(one.values.cols(), 3);
  EXPECT_DOUBLE_EQ(one.values(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(one.values(10, 1), 0.52);
  EXPECT_DOUBLE_EQ(one.values(10, 0), 0.4);
  EXPECT_DOUBLE_EQ(one.values(10, 2), 0.6);
  const ActuatorSignalTable all = actuatorTestSignals(
      {SineSignal{0.01, 1.0, 0.0, 0.0}, StepSignal{}, ChirpSignal{0.01, 1.0, 2.0, 1.0, 0.0, 0.0}}, {1.0, 10.0}, centre);
  EXPECT_NEAR(all.values(1, 0) - 0.4, 0.01 * std::sin(0.2 * std::numbers::pi), 1e-15);
  EXPECT_THROW(actuatorTestSignals({SineSignal{}}, {1.0, 10.0}, centre), InputError);
  EXPECT_THROW(actuatorTestSignal(SineSignal{}, 3, {1.0, 10.0}, centre), InputError);
}

}  // namespace
}  // namespace stewart
