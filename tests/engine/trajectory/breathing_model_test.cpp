#include "engine/trajectory/breathing_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::dominantPeriod;

using ::testing::HasSubstr;

// Displacement along the model's unit direction, relative to the centre.
std::vector<double> alongDirection(const PoseTrajectory& t, const BreathingModelOptions& o) {
  const Vec3 u = o.direction.normalized();
  std::vector<double> d;
  for (const Pose& p : t.poses) d.push_back(u.dot(p.head<3>() - o.centre.head<3>()));
  return d;
}

double peakToPeak(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
}

// Share of the samples within 10 % of the amplitude of the exhale end.
double dwellNearExhale(const PoseTrajectory& t, const BreathingModelOptions& o) {
  const std::vector<double> d = alongDirection(t, o);
  const double exhale = -0.5 * o.amplitude;
  const auto near = std::count_if(d.begin(), d.end(), [&](double v) { return v - exhale < 0.1 * o.amplitude; });
  return static_cast<double>(near) / static_cast<double>(d.size());
}

BreathingModelOptions typical() {
  BreathingModelOptions o;
  o.amplitude = 0.012;
  o.period = 4.0;
  o.exponent = 2.0;
  o.direction = Vec3(0.0, 0.3, 1.0);
  o.tilt_amplitude = 0.03;
  o.duration = 60.0;
  o.rate_hz = 100.0;
  o.centre = makePose(0.0, 0.0, 0.125, 0.0, 0.0, 0.1);
  return o;
}

TEST(BreathingModel, FollowsTheLujanFormula) {
  BreathingModelOptions o = typical();
  o.phase = 0.4;
  const PoseTrajectory t = breathingTrajectory(o);
  ASSERT_EQ(t.sampleCount(), 6001);
  EXPECT_NEAR(t.duration(), 60.0, 1e-12);
  const Vec3 u = o.direction.normalized();
  for (int i = 0; i < t.sampleCount(); i += 7) {
    const double ti = t.times[i];
    const double c = std::cos(std::numbers::pi * ti / o.period - o.phase);
    const double s = std::pow(c, 2.0 * o.exponent);
    EXPECT_LT((t.poses[i].head<3>() - (o.centre.head<3>() + o.amplitude * (s - 0.5) * u)).norm(), 1e-15);
    EXPECT_NEAR(t.poses[i][kRoll], o.tilt_amplitude * (s - 0.5), 1e-15);
    EXPECT_EQ(t.poses[i][kPitch], o.centre[kPitch]);
    EXPECT_EQ(t.poses[i][kYaw], o.centre[kYaw]);
    EXPECT_NEAR(breathingShape(ti, o.period, o.exponent, o.phase), s, 1e-15);
  }
}

TEST(BreathingModel, AmplitudeAndPeriodMatchTheParameters) {
  for (double n : {1.0, 2.0, 3.0}) {
    BreathingModelOptions o = typical();
    o.exponent = n;
    o.period = 3.7;
    const PoseTrajectory t = breathingTrajectory(o);
    const std::vector<double> d = alongDirection(t, o);
    EXPECT_NEAR(peakToPeak(d), o.amplitude, 1e-12) << "n = " << n;  // phase 0: t = 0 is an end inhale
    const double period = dominantPeriod(d, 1000) / o.rate_hz;
    EXPECT_NEAR(period, o.period, 0.01 * o.period) << "n = " << n;
    // Centred on the centre: the range is centre -/+ b/2.
    EXPECT_NEAR(*std::min_element(d.begin(), d.end()), -0.5 * o.amplitude, 1e-12);
  }
}

TEST(BreathingModel, LargerExponentDwellsLongerAtExhale) {
  double previous = 0.0;
  for (double n : {1.0, 2.0, 3.0}) {
    BreathingModelOptions o = typical();
    o.exponent = n;
    const double dwell = dwellNearExhale(breathingTrajectory(o), o);
    // cos^(2n) < 0.1 for a share 1 - (2/pi) acos(0.1^(1/(2n))) of the time.
    const double expected = 1.0 - 2.0 / std::numbers::pi * std::acos(std::pow(0.1, 1.0 / (2.0 * n)));
    EXPECT_NEAR(dwell, expected, 0.01) << "n = " << n;
    EXPECT_GT(dwell, previous + 0.05) << "n = " << n;
    previous = dwell;
  }
}

TEST(BreathingModel, VariationIsDeterministicContinuousAndBounded) {
  BreathingModelOptions o = typical();
  o.amplitude_variation = 0.2;
  o.period_variation = 0.1;
  o.seed = 42;
  const PoseTrajectory a = breathingTrajectory(o);
  const PoseTrajectory b = breathingTrajectory(o);
  ASSERT_EQ(a.sampleCount(), b.sampleCount());
  for (int i = 0; i < a.sampleCount(); ++i) ASSERT_EQ(a.poses[i], b.poses[i]) << "sample " << i;
  o.seed = 43;
  const PoseTrajectory c = breathingTrajectory(o);
  double difference = 0.0;
  for (int i = 0; i < a.sampleCount(); ++i) difference = std::max(difference, (a.poses[i] - c.poses[i]).norm());
  EXPECT_GT(difference, 1e-4);

  const std::vector<double> d = alongDirection(a, o);
  double max_step = 0.0;
  for (size_t i = 1; i < d.size(); ++i) max_step = std::max(max_step, std::abs(d[i] - d[i - 1]));
  // The steepest step of the unvaried model at 100 Hz is below 2 % of b; the breaths join without jumps.
  EXPECT_LT(max_step, 0.03 * o.amplitude);
  EXPECT_GE(*std::min_element(d.begin(), d.end()), -0.5 * o.amplitude - 1e-15);
  EXPECT_LE(*std::max_element(d.begin(), d.end()), 0.5 * o.amplitude + o.amplitude_variation * o.amplitude);
  EXPECT_GT(peakToPeak(d), 0.8 * o.amplitude);
  const double period = dominantPeriod(d, 1000) / o.rate_hz;
  EXPECT_NEAR(period, o.period, 0.15 * o.period);
}

TEST(BreathingModel, ZeroDurationGivesOneSample) {
  BreathingModelOptions o = typical();
  o.duration = 0.0;
  EXPECT_EQ(breathingTrajectory(o).sampleCount(), 1);
}

// A period of 1e-9 s at 100 Hz is ten million breaths per sample: counted one
// by one (with variation) it never finished.
TEST(BreathingModel, Issue14Case08_BreathsShorterThanAFewSamplesAreRefused) {
  BreathingModelOptions o = typical();
  o.period = 1e-9;
  EXPECT_THAT(test::errorOf([&] { breathingTrajectory(o); }), HasSubstr("the shortest breath"));
  o = typical();
  o.rate_hz = 100.0;
  o.period = 4.0;
  o.period_variation = 0.999;  // breaths down to 4 ms: less than one sample
  EXPECT_THAT(test::errorOf([&] { breathingTrajectory(o); }), HasSubstr("spans 0.4 samples at 100 Hz"));
  o.period_variation = 0.99;  // 40 ms: four samples, enough
  EXPECT_NO_THROW(breathingTrajectory(o));
}

TEST(BreathingModel, InvalidParametersAreNamed) {
  const auto expectError = [](BreathingModelOptions o, const std::string& name) {
    try {
      breathingTrajectory(o);
      ADD_FAILURE() << name << " should have been rejected";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name));
    }
  };
  BreathingModelOptions o = typical();
  o.period = 0.0;
  expectError(o, "period = 0");
  o = typical();
  o.rate_hz = -1.0;
  expectError(o, "rate_hz = -1");
  o = typical();
  o.exponent = 0.5;
  expectError(o, "exponent = 0.5");
  o = typical();
  o.amplitude = -0.01;
  expectError(o, "amplitude = -0.01");
  o = typical();
  o.duration = -1.0;
  expectError(o, "duration = -1");
  o = typical();
  o.direction = Vec3::Zero();
  expectError(o, "direction");
  o = typical();
  o.amplitude_variation = 1.0;
  expectError(o, "amplitude_variation = 1");
  o = typical();
  o.period_variation = -0.1;
  expectError(o, "period_variation = -0.1");
  o = typical();
  o.phase = std::nan("");
  expectError(o, "phase = nan");
}

}  // namespace
}  // namespace stewart
