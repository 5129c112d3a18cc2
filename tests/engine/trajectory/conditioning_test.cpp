#include "engine/trajectory/conditioning.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/trajectory/trajectory_limits.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

// Sines in all six coordinates: offset + amplitude sin(2 pi f t + phase).
struct SineMotion {
  Vec6 offset, amplitude, frequency, phase;
  SineMotion() {
    offset << 0.1, -0.2, 2.0, 0.05, -0.03, 0.4;
    amplitude << 0.2, 0.15, 0.1, 0.1, 0.08, 0.3;
    frequency << 0.3, 0.5, 0.7, 0.4, 0.6, 0.25;
    phase << 0.0, 0.5, 1.0, 1.5, 2.0, 2.5;
  }
  Pose at(double t) const {
    Pose p;
    for (int c = 0; c < 6; ++c) p[c] = offset[c] + amplitude[c] * std::sin(2 * kPi * frequency[c] * t + phase[c]);
    return p;
  }
};

PoseTrajectory sampled(const std::vector<double>& times, auto&& poseAt) {
  PoseTrajectory t;
  t.times = times;
  for (double time : times) t.poses.push_back(poseAt(time));
  t.origin = "synthetic";
  return t;
}

std::vector<double> uniformTimes(double rate_hz, int count, double t0 = 0.0) {
  std::vector<double> t(count);
  for (int k = 0; k < count; ++k) t[k] = t0 + k / rate_hz;
  return t;
}

// Least-squares fit of a sin(w t) + b cos(w t) + c over samples [begin, end):
// returns the amplitude and the phase of the sine.
struct SineFit {
  double amplitude, phase;
};
SineFit fitSine(const PoseTrajectory& t, int coordinate, double frequency_hz, int begin, int end) {
  Eigen::MatrixXd A(end - begin, 3);
  Eigen::VectorXd y(end - begin);
  const double w = 2 * kPi * frequency_hz;
  for (int k = begin; k < end; ++k) {
    A(k - begin, 0) = std::sin(w * t.times[k]);
    A(k - begin, 1) = std::cos(w * t.times[k]);
    A(k - begin, 2) = 1.0;
    y(k - begin) = t.poses[k][coordinate];
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(y);
  return {std::hypot(x[0], x[1]), std::atan2(x[1], x[0])};
}

// --- resample ---------------------------------------------------------------

TEST(ConditioningResample, ReproducesSmoothSinesInAllCoordinates) {
  const SineMotion motion;
  // Irregular input times around 100 Hz.
  std::vector<double> times;
  for (int k = 0; k <= 1000; ++k) times.push_back(0.01 * k + (k > 0 && k < 1000 ? 0.003 * std::sin(1.7 * k) : 0.0));
  const PoseTrajectory input = sampled(times, [&](double t) { return motion.at(t); });
  const PoseTrajectory out = resample(input, 37.0);

  ASSERT_EQ(out.sampleCount(), 371);  // 0 .. 10 s at 1/37 s: 370 steps fit
  EXPECT_DOUBLE_EQ(out.times.front(), 0.0);
  EXPECT_NEAR(out.times.back(), 370.0 / 37.0, 1e-12);
  EXPECT_THAT(out.origin, HasSubstr("resampled 37 Hz"));
  double worst = 0.0;
  for (int k = 0; k < out.sampleCount(); ++k) {
    EXPECT_NEAR(out.times[k] - out.times[0], k / 37.0, 1e-12);
    const Pose truth = motion.at(out.times[k]);
    for (int c = 0; c < 6; ++c) worst = std::max(worst, std::abs(out.poses[k][c] - truth[c]) / motion.amplitude[c]);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(ConditioningResample, LastSampleIncludedWhenDurationIsAMultiple) {
  const PoseTrajectory input =
      sampled(uniformTimes(10.0, 21, 1.0), [](double t) { return makePose(t, 0, 0, 0, 0, 0); });
  const PoseTrajectory out = resample(input, 4.0);  // 1.0 .. 3.0 s: 9 samples
  ASSERT_EQ(out.sampleCount(), 9);
  EXPECT_NEAR(out.times.back(), 3.0, 1e-12);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(out.poses[k][kX], out.times[k], 1e-12);  // linear: exact
}

TEST(ConditioningResample, CubicIsExactAndFewSamplesWork) {
  auto cubic = [](double t) { return makePose(1 + t - 2 * t * t + 0.5 * t * t * t, 0, 0, 0, 0, 0); };
  const PoseTrajectory input = sampled({0.0, 0.3, 0.5, 1.1, 1.6, 2.0}, cubic);
  const PoseTrajectory out = resample(input, 50.0);
  for (int k = 0; k < out.sampleCount(); ++k) EXPECT_NEAR(out.poses[k][kX], cubic(out.times[k])[kX], 1e-12);

  auto parabola = [](double t) { return makePose(0, 3 * t * t - t, 0, 0, 0, 0); };
  const PoseTrajectory three = resample(sampled({0.0, 0.4, 1.0}, parabola), 10.0);
  ASSERT_EQ(three.sampleCount(), 11);
  for (int k = 0; k < 11; ++k) EXPECT_NEAR(three.poses[k][kY], parabola(three.times[k])[kY], 1e-12);
}

TEST(ConditioningResample, YawCrossingPiStaysContinuous) {
  // Yaw rises through +pi, given wrapped to (-pi, pi]; roll falls through -pi.
  auto truth = [](double t) { return makePose(0, 0, 2, -kPi + 0.1 - 0.3 * t, 0.02, kPi - 0.25 + 0.5 * t); };
  const PoseTrajectory input = sampled(uniformTimes(20.0, 21), [&](double t) {
    Pose p = truth(t);
    p[kRoll] = wrapAngle(p[kRoll]);
    p[kYaw] = wrapAngle(p[kYaw]);
    return p;
  });
  ASSERT_LT(input.poses.back()[kYaw], 0.0);  // the input does jump
  const PoseTrajectory out = resample(input, 100.0);
  ASSERT_EQ(out.sampleCount(), 101);
  for (int k = 0; k < out.sampleCount(); ++k) {
    const Pose expected = truth(out.times[k]);
    EXPECT_NEAR(out.poses[k][kYaw], expected[kYaw], 1e-12);  // linear in time: the spline is exact
    EXPECT_NEAR(out.poses[k][kRoll], expected[kRoll], 1e-12);
    if (k > 0) {
      EXPECT_LT(std::abs(out.poses[k][kYaw] - out.poses[k - 1][kYaw]), 0.006);
      EXPECT_LT(std::abs(out.poses[k][kRoll] - out.poses[k - 1][kRoll]), 0.004);
    }
  }
  EXPECT_GT(out.poses.back()[kYaw], kPi);  // unwrapped, not folded back
}

TEST(ConditioningResample, RejectsBadInput) {
  const PoseTrajectory good = sampled(uniformTimes(10.0, 5), [](double t) { return makePose(t, 0, 0, 0, 0, 0); });
  EXPECT_THROW(resample(good, 0.0), InputError);
  EXPECT_THROW(resample(good, -5.0), InputError);
  EXPECT_THROW(resample(good, std::nan("")), InputError);
  try {
    resample(good, -5.0);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rate_hz"));
    EXPECT_THAT(e.what(), HasSubstr("-5"));
  }
  PoseTrajectory one = good;
  one.times.resize(1);
  one.poses.resize(1);
  EXPECT_THROW(resample(one, 10.0), InputError);
  PoseTrajectory backwards = good;
  backwards.times[2] = backwards.times[1];
  EXPECT_THROW(resample(backwards, 10.0), InputError);
  PoseTrajectory mismatched = good;
  mismatched.poses.pop_back();
  EXPECT_THROW(resample(mismatched, 10.0), InputError);
}

// --- lowPassZeroPhase --------------------------------------------------------

// 20 s at 100 Hz: x = sin(2 pi f t), roll = 0.1 sin(2 pi f t), others constant.
PoseTrajectory sineAt(double frequency_hz) {
  return sampled(uniformTimes(100.0, 2001), [&](double t) {
    const double s = std::sin(2 * kPi * frequency_hz * t);
    return makePose(s, 0.3, 2.0, 0.1 * s, 0.0, 0.0);
  });
}

// Amplitude ratio filtered / input of a sine, measured away from the ends.
double gainAt(double frequency_hz, double cutoff_hz, int order, int coordinate = kX) {
  const PoseTrajectory in = sineAt(frequency_hz);
  const PoseTrajectory out = lowPassZeroPhase(in, cutoff_hz, order);
  return fitSine(out, coordinate, frequency_hz, 500, 1500).amplitude /
         fitSine(in, coordinate, frequency_hz, 500, 1500).amplitude;
}

// filtfilt magnitude: the square of the digital Butterworth response.
double expectedGain(double f, double fc, int order, double fs = 100.0) {
  const double ratio = std::tan(kPi * f / fs) / std::tan(kPi * fc / fs);
  return 1.0 / (1.0 + std::pow(ratio, 2 * order));
}

TEST(ConditioningLowPass, GainIsMinus6dBAtCutoffForwardBackward) {
  const double fc = 2.0;
  const double at_cutoff = gainAt(fc, fc, 2);
  EXPECT_NEAR(at_cutoff, 0.5, 2e-4);  // -6.02 dB: the -3 dB Butterworth applied twice
  EXPECT_NEAR(20 * std::log10(at_cutoff), -6.02, 0.01);
  EXPECT_NEAR(gainAt(fc, fc, 2, kRoll), 0.5, 2e-4);  // orientation coordinates alike
  EXPECT_GT(gainAt(0.2, fc, 2), 0.9999);             // passband
  const double at_5x = gainAt(5 * fc, fc, 2);
  EXPECT_LT(at_5x, 2e-3);  // stopband: about -57 dB
  EXPECT_NEAR(at_5x, expectedGain(5 * fc, fc, 2), 2e-5);
  EXPECT_NEAR(gainAt(1.0, fc, 2), expectedGain(1.0, fc, 2), 2e-4);
  // Higher order: same -6 dB point, steeper skirt.
  EXPECT_NEAR(gainAt(fc, fc, 4), 0.5, 5e-4);
  EXPECT_LT(gainAt(5 * fc, fc, 4), 1e-5);
}

TEST(ConditioningLowPass, ZeroPhase) {
  const double f = 0.5;
  const PoseTrajectory in = sineAt(f);
  const PoseTrajectory out = lowPassZeroPhase(in, 2.0);
  EXPECT_NEAR(fitSine(out, kX, f, 200, 1800).phase, fitSine(in, kX, f, 200, 1800).phase, 1e-6);
  // Peak times of each period equal within one sample.
  for (int period = 2; period < 8; ++period) {
    const int begin = period * 200, end = begin + 200;
    auto peak = [&](const PoseTrajectory& t) {
      int best = begin;
      for (int k = begin; k < end; ++k)
        if (t.poses[k][kX] > t.poses[best][kX]) best = k;
      return best;
    };
    EXPECT_LE(std::abs(peak(out) - peak(in)), 1) << "period " << period;
  }
}

TEST(ConditioningLowPass, EndsDoNotDroop) {
  // A ramp with a slow wobble, far from zero at both ends.
  const PoseTrajectory in = sampled(uniformTimes(100.0, 1001), [](double t) {
    return makePose(1.0 + 0.2 * t + 0.05 * std::sin(2 * kPi * 0.3 * t), -0.5, 2.0, 0.0, 0.1 - 0.01 * t, 3.0);
  });
  const PoseTrajectory out = lowPassZeroPhase(in, 2.0);
  ASSERT_EQ(out.sampleCount(), in.sampleCount());
  EXPECT_EQ(out.times, in.times);
  for (int k : {0, 1, 5, 500, 995, 999, 1000}) {
    EXPECT_NEAR(out.poses[k][kX], in.poses[k][kX], 1e-4) << "sample " << k;
    EXPECT_NEAR(out.poses[k][kY], -0.5, 1e-12);
    EXPECT_NEAR(out.poses[k][kPitch], in.poses[k][kPitch], 1e-9);  // a pure ramp passes unchanged
    EXPECT_NEAR(out.poses[k][kYaw], 3.0, 1e-12);
  }
}

TEST(ConditioningLowPass, RemovesNoiseAroundWrappedYaw) {
  // Yaw near +-pi with a 20 Hz ripple: the filter works on the unwrapped angle.
  const PoseTrajectory in = sampled(uniformTimes(100.0, 501), [](double t) {
    return makePose(0, 0, 2, 0, 0, wrapAngle(kPi + 0.01 * std::sin(2 * kPi * 20 * t) + 0.05 * std::sin(kPi * t)));
  });
  const PoseTrajectory out = lowPassZeroPhase(in, 2.0);
  for (int k = 50; k < 450; ++k)
    EXPECT_NEAR(out.poses[k][kYaw], kPi + 0.05 * std::sin(kPi * in.times[k]), 2e-4) << "sample " << k;
}

TEST(ConditioningLowPass, RejectsBadParameters) {
  const PoseTrajectory in = sineAt(1.0);
  EXPECT_THROW(lowPassZeroPhase(in, 0.0), InputError);
  EXPECT_THROW(lowPassZeroPhase(in, 2.0, 3), InputError);
  EXPECT_THROW(lowPassZeroPhase(in, 2.0, 10), InputError);
  try {
    lowPassZeroPhase(in, 50.0);
    ADD_FAILURE() << "no error at Nyquist";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cutoff_hz 50"));
    EXPECT_THAT(e.what(), HasSubstr("Nyquist"));
  }
  PoseTrajectory uneven = in;
  uneven.times[700] += 1e-4;
  try {
    lowPassZeroPhase(uneven, 2.0);
    ADD_FAILURE() << "no error for uneven sampling";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("resample first"));
  }
  PoseTrajectory tiny_jitter = in;
  tiny_jitter.times[700] += 1e-10;  // 1e-8 of a step: accepted
  EXPECT_NO_THROW(lowPassZeroPhase(tiny_jitter, 2.0));
}

TEST(ConditioningLowPass, ResampleThenFilterWorks) {
  std::vector<double> times;
  for (int k = 0; k <= 300; ++k) times.push_back(0.02 * k + (k % 3 == 1 ? 0.004 : 0.0));
  const PoseTrajectory uneven = sampled(times, [](double t) { return makePose(std::sin(t), 0, 2, 0, 0, 0); });
  EXPECT_THROW(lowPassZeroPhase(uneven, 2.0), InputError);
  const PoseTrajectory out = lowPassZeroPhase(resample(uneven, 50.0), 5.0);
  for (int k = 0; k < out.sampleCount(); ++k) EXPECT_NEAR(out.poses[k][kX], std::sin(out.times[k]), 1e-4);
}

// --- removeMean / removeTrend --------------------------------------------------

// Zero-mean, even about the middle, hence orthogonal to (t - mean t) on uniform times.
double wobble(int k, int n) {
  return std::cos(2 * kPi * (k + 0.5) / n);
}

TEST(ConditioningMean, RemoveMeanIsExact) {
  const int n = 200;
  const Pose level = makePose(0.4, -0.3, 2.2, 0.05, -0.02, kPi - 0.01);
  const Vec6 amplitude = (Vec6() << 0.1, 0.2, 0.05, 0.03, 0.04, 0.02).finished();
  PoseTrajectory in;
  for (int k = 0; k < n; ++k) {
    in.times.push_back(0.01 * k);
    Pose p = level + wobble(k, n) * amplitude;
    p[kYaw] = wrapAngle(p[kYaw]);  // yaw wobbles across +-pi
    in.poses.push_back(p);
  }
  const Pose centre = makePose(0, 0, 2.0, 0, 0, 0.5);
  const PoseTrajectory out = removeMean(in, centre);
  ASSERT_EQ(out.sampleCount(), n);
  Vec6 mean = Vec6::Zero();
  for (int k = 0; k < n; ++k) {
    const Pose expected = centre + wobble(k, n) * amplitude;
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(out.poses[k][c], expected[c], 1e-12) << k << " " << c;
    mean += out.poses[k] / n;
  }
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(mean[c], centre[c], 1e-12);
}

TEST(ConditioningMean, RemoveTrendIsExact) {
  const int n = 301;
  const Pose a = makePose(0.4, -0.3, 2.2, 0.05, -0.02, 3.0);
  const Vec6 b = (Vec6() << 0.01, -0.02, 0.005, 0.003, -0.001, 0.2).finished();  // per second
  const Vec6 amplitude = (Vec6() << 0.1, 0.2, 0.05, 0.03, 0.04, 0.02).finished();
  PoseTrajectory in;
  for (int k = 0; k < n; ++k) {
    const double t = 1.0 + 0.02 * k;
    in.times.push_back(t);
    Pose p = a + b * t + wobble(k, n) * amplitude;
    p[kYaw] = wrapAngle(p[kYaw]);  // yaw drifts through +pi
    in.poses.push_back(p);
  }
  const Pose centre = makePose(0, 0, 2.0, 0, 0, 0);
  const PoseTrajectory out = removeTrend(in, centre);
  const PoseTrajectory kept = removeTrend(in);  // keeps each coordinate's mean
  const double t_mean = 1.0 + 0.02 * (n - 1) / 2.0;
  for (int k = 0; k < n; ++k) {
    const Pose expected = centre + wobble(k, n) * amplitude;
    Pose expected_kept = a + b * t_mean + wobble(k, n) * amplitude;
    // Angles are unwrapped from the first sample as given: 3.22 rad, given wrapped as 3.22 - 2 pi.
    expected_kept[kYaw] -= 2 * kPi;
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(out.poses[k][c], expected[c], 1e-11) << k << " " << c;
      EXPECT_NEAR(kept.poses[k][c], expected_kept[c], 1e-11) << k << " " << c;
    }
  }
  EXPECT_EQ(out.times, in.times);
}

TEST(ConditioningMean, RejectsBadInput) {
  PoseTrajectory empty;
  EXPECT_THROW(removeMean(empty, Pose::Zero()), InputError);
  const PoseTrajectory one = sampled({0.0}, [](double) { return Pose::Zero(); });
  EXPECT_THROW(removeTrend(one), InputError);  // a slope needs two samples
  EXPECT_NO_THROW(removeMean(one, Pose::Zero()));
  Pose bad = Pose::Zero();
  bad[kZ] = std::nan("");
  EXPECT_THROW(removeMean(one, bad), InputError);
}

// --- crop ----------------------------------------------------------------------

TEST(ConditioningCrop, KeepsWindowAndRebases) {
  const PoseTrajectory in = sampled(uniformTimes(100.0, 1001), [](double t) { return makePose(t, 0, 2, 0, 0, 0); });
  const PoseTrajectory out = crop(in, 2.0, 3.0);
  ASSERT_EQ(out.sampleCount(), 101);  // both bounds included
  EXPECT_DOUBLE_EQ(out.times.front(), 0.0);
  EXPECT_NEAR(out.times.back(), 1.0, 1e-12);
  EXPECT_EQ(out.poses.front(), in.poses[200]);
  EXPECT_EQ(out.poses.back(), in.poses[300]);

  const PoseTrajectory absolute = crop(in, 2.005, 2.999, false);
  ASSERT_EQ(absolute.sampleCount(), 99);  // 2.01 .. 2.99
  EXPECT_DOUBLE_EQ(absolute.times.front(), in.times[201]);
  EXPECT_DOUBLE_EQ(absolute.times.back(), in.times[299]);

  const PoseTrajectory clipped = crop(in, -5.0, 0.5);  // reaches past the start: clipped
  EXPECT_EQ(clipped.sampleCount(), 51);
  EXPECT_EQ(crop(in, 9.5, 20.0).sampleCount(), 51);
  EXPECT_EQ(crop(in, 4.0, 4.0).sampleCount(), 1);
  EXPECT_EQ(crop(in, -1.0, 11.0).sampleCount(), 1001);
}

TEST(ConditioningCrop, Errors) {
  const PoseTrajectory in = sampled(uniformTimes(100.0, 1001), [](double t) { return makePose(t, 0, 2, 0, 0, 0); });
  try {
    crop(in, 3.0, 2.0);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t_begin <= t_end"));
  }
  try {
    crop(in, 11.0, 12.0);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside the data [0, 10]"));
  }
  EXPECT_THROW(crop(in, -2.0, -1.0), InputError);
  try {
    crop(in, 2.001, 2.009);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds no sample"));
  }
  EXPECT_THROW(crop(in, std::nan(""), 1.0), InputError);
  EXPECT_THROW(crop(PoseTrajectory{}, 0.0, 1.0), InputError);
}

// --- scaleToFit -----------------------------------------------------------------

// The motion scaled by u about the centre, as the header defines it.
Pose scaledPose(const Pose& centre, const Pose& p, double u) {
  const Mat3 Rc = rotationOf(centre);
  const Eigen::AngleAxisd rel(Rc.transpose() * rotationOf(p));
  Pose out;
  out.head<3>() = centre.head<3>() + u * (p.head<3>() - centre.head<3>());
  out.tail<3>() = rpyFromRotation(Rc * Eigen::AngleAxisd(u * rel.angle(), rel.axis()).toRotationMatrix());
  return out;
}

bool fitsAt(const Model& m, const PoseTrajectory& t, const Pose& centre, double u) {
  for (const Pose& p : t.poses)
    if (!inverseKinematics(m, scaledPose(centre, p, u)).withinLimits()) return false;
  return true;
}

bool allWithinLimits(const Model& m, const PoseTrajectory& t) {
  for (const Pose& p : t.poses)
    if (!inverseKinematics(m, p).withinLimits()) return false;
  return true;
}

// The model with its actuator velocity and acceleration limits removed, for
// tests of the IK limits alone (motions faster than the test models allow).
Model ikLimitsOnly(Model m) {
  for (ActuatorLimits& l : m.actuator_limits) l.max_velocity = l.max_acceleration = 0.0;
  return m;
}

TEST(ConditioningScaleToFit, HeaveTwiceTheStrokeScalesToHalf) {
  const Model m = test::regularHexapod();
  const Pose centre = m.home;
  // All legs equal in heave: l^2 = h^2 + z^2. The top of the stroke (2.6 m) is at z_top.
  const double l0 = inverseKinematics(m, centre).actuators[0];
  const double h2 = l0 * l0 - centre[kZ] * centre[kZ];
  const double z_top = std::sqrt(2.6 * 2.6 - h2);
  const double reach = z_top - centre[kZ];
  const PoseTrajectory in = sampled(uniformTimes(50.0, 251), [&](double t) {
    return makePose(0, 0, centre[kZ] + 2 * reach * 0.5 * (1 - std::cos(2 * kPi * t / 5.0)), 0, 0, 0);
  });
  ASSERT_FALSE(allWithinLimits(m, in));
  const double margin = 0.05;
  const ScaleToFitResult r = scaleToFit(m, in, centre, margin);
  EXPECT_NEAR(r.scale, 0.5 / (1 + margin), 1e-8);
  EXPECT_EQ(r.samples_checked, in.sampleCount());
  EXPECT_GT(r.ik_evaluations, in.sampleCount());
  ASSERT_TRUE(r.binding.has_value());
  EXPECT_EQ(r.binding->kind, LimitViolation::Kind::Stroke);
  EXPECT_NEAR(r.binding->limit, 2.6, 1e-12);
  EXPECT_GT(r.binding->value, 2.6);
  EXPECT_NEAR(r.binding->value, 2.6, 1e-7);
  EXPECT_EQ(r.binding_sample, 125);  // the peak at t = 2.5 s
  EXPECT_NEAR(r.binding_time, 2.5, 1e-12);
  // The result fits, so does the result enlarged by the margin; a little more does not.
  ASSERT_EQ(r.trajectory.sampleCount(), in.sampleCount());
  for (int k = 0; k < in.sampleCount(); ++k)
    EXPECT_NEAR(r.trajectory.poses[k][kZ], centre[kZ] + r.scale * (in.poses[k][kZ] - centre[kZ]), 1e-12);
  EXPECT_TRUE(allWithinLimits(m, r.trajectory));
  EXPECT_TRUE(fitsAt(m, in, centre, r.scale * (1 + margin)));
  EXPECT_FALSE(fitsAt(m, in, centre, r.scale * (1 + margin) * (1 + 1e-6)));
  EXPECT_THAT(r.trajectory.origin, HasSubstr("scaled by"));
}

TEST(ConditioningScaleToFit, SixAxisMotionFitsAtBoundary) {
  const Model m = ikLimitsOnly(test::irregularHexapod());
  const Pose centre = m.home + makePose(0.02, -0.01, 0.05, 0.01, 0, 0.02);
  const SineMotion motion;
  Vec6 big = 2.5 * test::motionAmplitude(m);
  const PoseTrajectory in = sampled(uniformTimes(20.0, 201), [&](double t) {
    Pose p = centre;
    for (int c = 0; c < 6; ++c) p[c] += big[c] * std::sin(2 * kPi * motion.frequency[c] * t + motion.phase[c]);
    return p;
  });
  const double margin = 0.1;
  const ScaleToFitResult r = scaleToFit(m, in, centre, margin);
  ASSERT_GT(r.scale, 0.05);
  ASSERT_LT(r.scale, 1.0);
  ASSERT_TRUE(r.binding.has_value());
  EXPECT_TRUE(allWithinLimits(m, r.trajectory));
  const double u = r.scale * (1 + margin);
  EXPECT_TRUE(fitsAt(m, in, centre, u));
  EXPECT_FALSE(fitsAt(m, in, centre, u + 1e-6));
  // The binding violation is the one the first failing sample shows just above u.
  const IkResult ik = inverseKinematics(m, scaledPose(centre, in.poses[r.binding_sample], u + 2e-9));
  ASSERT_FALSE(ik.violations.empty());
  EXPECT_EQ(ik.violations.front().kind, r.binding->kind);
  EXPECT_EQ(ik.violations.front().index, r.binding->index);
  for (int k = 0; k < r.binding_sample; ++k)
    EXPECT_TRUE(inverseKinematics(m, scaledPose(centre, in.poses[k], u + 1e-9)).withinLimits()) << k;
  // Orientations really are scaled rotations about the centre.
  for (int k = 0; k < in.sampleCount(); k += 17) {
    const Mat3 expected = rotationOf(scaledPose(centre, in.poses[k], r.scale));
    EXPECT_LT((rotationOf(r.trajectory.poses[k]) - expected).norm(), 1e-12);
  }
}

TEST(ConditioningScaleToFit, FittingMotionIsUnchanged) {
  const Model m = ikLimitsOnly(test::regularHexapod());
  const SineMotion motion;
  const Vec6 small = 0.3 * test::motionAmplitude(m);
  const PoseTrajectory in = sampled(uniformTimes(20.0, 101), [&](double t) {
    Pose p = m.home;
    for (int c = 0; c < 6; ++c) p[c] += small[c] * std::sin(2 * kPi * motion.frequency[c] * t);
    return p;
  });
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.2);
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_FALSE(r.binding.has_value());
  EXPECT_EQ(r.binding_sample, -1);
  EXPECT_EQ(r.samples_checked, in.sampleCount());
  EXPECT_EQ(r.trajectory.poses, in.poses);
  EXPECT_EQ(r.trajectory.times, in.times);
  EXPECT_EQ(r.trajectory.origin, in.origin);
}

TEST(ConditioningScaleToFit, MarginCanForceScaling) {
  // Fits as given, but not when enlarged by 50 %.
  const Model m = ikLimitsOnly(test::regularHexapod());
  const double l0 = inverseKinematics(m, m.home).actuators[0];
  const double reach = std::sqrt(2.6 * 2.6 - (l0 * l0 - 4.0)) - 2.0;
  const PoseTrajectory in = sampled(uniformTimes(10.0, 11), [&](double t) {
    return makePose(0, 0, 2.0 + 0.8 * reach * std::sin(kPi * t / 1.0), 0, 0, 0);
  });
  ASSERT_TRUE(allWithinLimits(m, in));
  EXPECT_EQ(scaleToFit(m, in, m.home, 0.2).scale, 1.0);
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.5);
  EXPECT_NEAR(r.scale, 1.0 / (0.8 * 1.5), 1e-8);
  EXPECT_EQ(r.binding->kind, LimitViolation::Kind::Stroke);
}

TEST(ConditioningScaleToFit, LiftKeepsHeldCoordinatesZero) {
  const Model m = test::lift();
  const Vec6 big = 4.0 * test::motionAmplitude(m);
  const PoseTrajectory in = sampled(uniformTimes(20.0, 121), [&](double t) {
    return makePose(0, 0, m.home[kZ] + big[kZ] * std::sin(1.3 * t), big[kRoll] * std::sin(2.1 * t + 0.3),
                    big[kPitch] * std::sin(1.7 * t + 1.0), 0);
  });
  ASSERT_FALSE(allWithinLimits(m, in));
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.05);
  ASSERT_LT(r.scale, 1.0);
  ASSERT_GT(r.scale, 0.05);
  EXPECT_TRUE(allWithinLimits(m, r.trajectory));
  for (const Pose& p : r.trajectory.poses) {
    EXPECT_EQ(p[kX], 0.0);
    EXPECT_EQ(p[kY], 0.0);
    EXPECT_EQ(p[kYaw], 0.0);
  }
  ASSERT_TRUE(r.binding.has_value());
  EXPECT_NE(r.binding->kind, LimitViolation::Kind::FixedCoordinate);
}

TEST(ConditioningScaleToFit, CentreOutsideLimitsThrows) {
  const Model m = test::regularHexapod();
  const PoseTrajectory in = sampled(uniformTimes(10.0, 11), [&](double) { return m.home; });
  Pose centre = m.home;
  centre[kZ] = 3.0;  // legs longer than 2.6 m
  try {
    scaleToFit(m, in, centre, 0.1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("centre pose"));
    EXPECT_THAT(e.what(), HasSubstr("stroke"));
    EXPECT_THAT(e.what(), HasSubstr("above max"));
  }
  EXPECT_THROW(scaleToFit(m, in, m.home, -0.1), InputError);
  EXPECT_THROW(scaleToFit(m, in, m.home, std::nan("")), InputError);
  EXPECT_THROW(scaleToFit(m, in, m.home, 0.1, 0.0), InputError);
  EXPECT_THROW(scaleToFit(m, PoseTrajectory{}, m.home, 0.1), InputError);
}

// --- scaleToFit with actuator velocity and acceleration limits -----------------

// Peak |velocity| or |acceleration| over all actuators, as the limit check of a built trajectory computes them.
double peakRate(const Model& m, const PoseTrajectory& t, TrajectoryViolation::Kind kind) {
  const ActuatorTrajectory a = actuatorTrajectory(m, t.times, t.poses);
  return (kind == TrajectoryViolation::Kind::Velocity ? a.velocity : a.acceleration).cwiseAbs().maxCoeff();
}

// The input scaled by u about the centre (scaledPose at every sample).
PoseTrajectory scaledBy(const PoseTrajectory& t, const Pose& centre, double u) {
  PoseTrajectory out = t;
  for (Pose& p : out.poses) p = scaledPose(centre, p, u);
  return out;
}

// A heave sine about home: z = home z + amplitude sin(2 pi f t), `rate_hz` for `duration` s.
PoseTrajectory heaveSine(const Model& m, double amplitude, double frequency_hz, double rate_hz, double duration) {
  return sampled(uniformTimes(rate_hz, static_cast<int>(std::lround(duration * rate_hz)) + 1), [&](double t) {
    Pose p = m.home;
    p[kZ] += amplitude * std::sin(2 * kPi * frequency_hz * t);
    return p;
  });
}

// A heave sine whose peak actuator rate of `kind` is `factor` times the test hexapod's limit.
PoseTrajectory heaveOverRateLimit(const Model& m, TrajectoryViolation::Kind kind, double frequency_hz, double factor) {
  const double limit = kind == TrajectoryViolation::Kind::Velocity ? m.actuator_limits[0].max_velocity
                                                                   : m.actuator_limits[0].max_acceleration;
  const double probe = 0.01;
  const double rate = peakRate(m, heaveSine(m, probe, frequency_hz, 200.0, 2.0), kind);
  return heaveSine(m, probe * factor * limit / rate, frequency_hz, 200.0, 2.0);
}

TEST(ConditioningScaleToFit, VelocityLimitBindsBeforeTheStrokeAndIsMetExactly) {
  const Model m = test::regularHexapod();  // 0.6 m/s, 6 m/s^2 per leg
  const PoseTrajectory in = heaveOverRateLimit(m, TrajectoryViolation::Kind::Velocity, 0.8, 1.5);
  const ScaleToFitResult ik_only = scaleToFit(ikLimitsOnly(m), in, m.home, 0.0);
  ASSERT_EQ(ik_only.scale, 1.0);  // the stroke alone would keep the motion as it is
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.0);
  EXPECT_LT(r.scale, 0.75);
  EXPECT_GT(r.scale, 0.6);
  EXPECT_EQ(r.bindingKind(), "velocity");
  EXPECT_FALSE(r.binding.has_value());
  ASSERT_TRUE(r.rate_binding.has_value());
  EXPECT_EQ(r.rate_binding->kind, TrajectoryViolation::Kind::Velocity);
  EXPECT_EQ(r.rate_binding->unit, "m/s");
  EXPECT_NEAR(std::abs(r.rate_binding->value), 0.6, 1e-8);
  EXPECT_GT(std::abs(r.rate_binding->value), 0.6);
  EXPECT_EQ(std::abs(r.rate_binding->limit), 0.6);
  EXPECT_EQ(r.binding_time, in.times[r.binding_sample]);
  EXPECT_THAT(r.describeBinding(),
              ::testing::MatchesRegex("leg [1-6] velocity -?0\\.60000[0-9] m/s beyond \\+-0\\.600000 m/s"));
  // The scaled motion's fastest leg moves at the limit, to the bisection's tolerance.
  const double peak = peakRate(m, r.trajectory, TrajectoryViolation::Kind::Velocity);
  EXPECT_LE(peak, 0.6);
  EXPECT_NEAR(peak, 0.6, 1e-8);
  EXPECT_LT(peakRate(m, r.trajectory, TrajectoryViolation::Kind::Acceleration), 6.0);
  // The limit check of the result agrees: within every limit.
  LimitSummary summary;
  checkPoseTrajectoryLimits(m, r.trajectory.times, r.trajectory.poses, 8, &summary);
  EXPECT_TRUE(summary.withinLimits());
}

TEST(ConditioningScaleToFit, VelocityMarginMeansTheEnlargedMotionMeetsTheLimit) {
  const Model m = test::regularHexapod();
  const PoseTrajectory in = heaveOverRateLimit(m, TrajectoryViolation::Kind::Velocity, 0.8, 1.5);
  const double margin = 0.1;
  const ScaleToFitResult r = scaleToFit(m, in, m.home, margin);
  EXPECT_EQ(r.bindingKind(), "velocity");
  const double u = r.scale * (1 + margin);
  EXPECT_NEAR(peakRate(m, scaledBy(in, m.home, u), TrajectoryViolation::Kind::Velocity), 0.6, 1e-8);
  EXPECT_GT(peakRate(m, scaledBy(in, m.home, u * (1 + 1e-6)), TrajectoryViolation::Kind::Velocity), 0.6);
  // Leg rates grow almost linearly with a heave amplitude: the result moves at limit / (1 + margin).
  EXPECT_NEAR(peakRate(m, r.trajectory, TrajectoryViolation::Kind::Velocity), 0.6 / (1 + margin), 0.6 * 2e-3);
  EXPECT_NEAR(r.scale, scaleToFit(m, in, m.home, 0.0).scale / (1 + margin), 2e-3);
}

TEST(ConditioningScaleToFit, AccelerationLimitBindsAFastSmallMotion) {
  const Model m = test::regularHexapod();
  // At 3 Hz a sine's acceleration / velocity is 2 pi 3 = 18.8 1/s, above 6 / 0.6: acceleration binds first.
  const PoseTrajectory in = heaveOverRateLimit(m, TrajectoryViolation::Kind::Acceleration, 3.0, 1.4);
  ASSERT_EQ(scaleToFit(ikLimitsOnly(m), in, m.home, 0.0).scale, 1.0);
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.0);
  EXPECT_NEAR(r.scale, 1.0 / 1.4, 0.01);
  EXPECT_EQ(r.bindingKind(), "acceleration");
  ASSERT_TRUE(r.rate_binding.has_value());
  EXPECT_EQ(r.rate_binding->unit, "m/s^2");
  EXPECT_NEAR(std::abs(r.rate_binding->value), 6.0, 1e-7);
  const double peak = peakRate(m, r.trajectory, TrajectoryViolation::Kind::Acceleration);
  EXPECT_LE(peak, 6.0);
  EXPECT_NEAR(peak, 6.0, 1e-7);
  EXPECT_LT(peakRate(m, r.trajectory, TrajectoryViolation::Kind::Velocity), 0.6);
  const double margin = 0.2;
  const ScaleToFitResult with_margin = scaleToFit(m, in, m.home, margin);
  EXPECT_NEAR(
      peakRate(m, scaledBy(in, m.home, with_margin.scale * (1 + margin)), TrajectoryViolation::Kind::Acceleration), 6.0,
      1e-7);
}

TEST(ConditioningScaleToFit, SlowMotionIsBoundByTheStrokeAsWithoutRateLimits) {
  const Model m = test::regularHexapod();
  // Twice the heave the stroke allows, over 20 s: far below the rate limits.
  const PoseTrajectory in = heaveSine(m, 1.2, 0.05, 20.0, 20.0);
  ASSERT_FALSE(allWithinLimits(m, in));
  const ScaleToFitResult with_rates = scaleToFit(m, in, m.home, 0.1);
  const ScaleToFitResult ik_only = scaleToFit(ikLimitsOnly(m), in, m.home, 0.1);
  EXPECT_LT(with_rates.scale, 0.6);
  EXPECT_EQ(with_rates.scale, ik_only.scale);
  EXPECT_EQ(with_rates.bindingKind(), "position");
  ASSERT_TRUE(with_rates.binding.has_value());
  EXPECT_EQ(with_rates.binding->kind, LimitViolation::Kind::Stroke);
  EXPECT_FALSE(with_rates.rate_binding.has_value());
  EXPECT_EQ(with_rates.binding_sample, ik_only.binding_sample);
  EXPECT_EQ(with_rates.trajectory.poses, ik_only.trajectory.poses);
  EXPECT_EQ(with_rates.describeBinding(), ik_only.binding->describe());
}

TEST(ConditioningScaleToFit, RatesNeedThreeSamples) {
  // Two samples a millisecond apart, a 10 mm step: 10 m/s if differenced, but no rate is defined.
  const Model m = test::regularHexapod();
  PoseTrajectory in;
  in.times = {0.0, 0.001};
  in.poses = {m.home, m.home + makePose(0, 0, 0.01, 0, 0, 0)};
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.1);
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_EQ(r.bindingKind(), "");
  EXPECT_EQ(r.describeBinding(), "");
}

TEST(ConditioningScaleToFit, RotaryAccelerationBindingIsReportedInRadiansAndDegrees) {
  const Model m = test::rss6();  // 6 rad/s, 60 rad/s^2 per crank
  // At 3 Hz acceleration / velocity is 2 pi 3 = 18.8 1/s, above 60 / 6: the acceleration limit binds.
  const PoseTrajectory in = heaveOverRateLimit(m, TrajectoryViolation::Kind::Acceleration, 3.0, 1.3);
  ASSERT_EQ(scaleToFit(ikLimitsOnly(m), in, m.home, 0.0).scale, 1.0);
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.0);
  EXPECT_GT(r.scale, 0.7);  // crank angles are far from linear in heave: not 1 / 1.3
  EXPECT_LT(r.scale, 0.9);
  EXPECT_EQ(r.bindingKind(), "acceleration");
  ASSERT_TRUE(r.rate_binding.has_value());
  EXPECT_EQ(r.rate_binding->unit, "rad/s^2");
  EXPECT_THAT(r.describeBinding(),
              ::testing::MatchesRegex("leg [1-6] acceleration -?60\\.0000 rad/s\\^2 \\(-?3437\\.747 deg/s\\^2\\) "
                                      "beyond \\+-60\\.0000 rad/s\\^2 \\(3437\\.747 deg/s\\^2\\)"));
  EXPECT_NEAR(peakRate(m, r.trajectory, TrajectoryViolation::Kind::Acceleration), 60.0, 1e-6);
}

TEST(ConditioningScaleToFit, AMotionLimitOnThePlatformsRateCanBind) {
  // Yaw 10 deg at 1 Hz peaks at 62.8 deg/s, against the example's yaw limit
  // of 35 deg/s (the legs allow 44 deg/s there): the fit is 35 / 62.8 of the
  // motion, bound by the yaw velocity, not by a leg.
  const Model m = loadProject(test::exampleProject("dlr_8dof.json")).model;
  const double deg = kPi / 180.0, peak_rate = 10.0 * deg * 2 * kPi;
  const PoseTrajectory in = sampled(uniformTimes(1000.0, 1001), [&](double t) {
    Pose p = m.home;
    p[kYaw] = 10.0 * deg * std::sin(2 * kPi * t);
    return p;
  });
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.0);
  EXPECT_NEAR(r.scale, 35.0 * deg / peak_rate, 1e-4);
  EXPECT_EQ(r.bindingKind(), "pose_velocity");
  ASSERT_TRUE(r.rate_binding.has_value());
  EXPECT_EQ(r.rate_binding->actuator, kYaw);
  EXPECT_EQ(r.rate_binding->unit, "rad/s");
  EXPECT_THAT(r.describeBinding(), ::testing::HasSubstr("yaw pose_velocity"));
  // The result passes the limit check of a built trajectory.
  LimitSummary summary;
  checkPoseTrajectoryLimits(m, r.trajectory.times, r.trajectory.poses, 8, &summary);
  EXPECT_TRUE(summary.withinLimits());
  EXPECT_NEAR(summary.at(kYaw, TrajectoryViolation::Kind::PoseVelocity).margin, 0.0, 1e-6);
  // Without the motion limit, the legs' velocity binds at a larger scale.
  const ScaleToFitResult legs = scaleToFit(test::exampleWithMotionLimits(nullptr).model, in, m.home, 0.0);
  EXPECT_EQ(legs.bindingKind(), "velocity");
  EXPECT_GT(legs.scale, r.scale * 1.2);
}

TEST(ConditioningScaleToFit, AMotionLimitOnThePoseRangeBindsAsAnIkLimit) {
  const Model m = loadProject(test::exampleProject("dlr_8dof.json")).model;
  const PoseTrajectory in = sampled(uniformTimes(100.0, 2001), [&](double t) {
    Pose p = m.home;
    p[kX] += 0.6 * std::sin(2 * kPi * 0.05 * t);  // slow: 0.19 m/s at most
    return p;
  });
  const ScaleToFitResult r = scaleToFit(m, in, m.home, 0.0);
  EXPECT_NEAR(r.scale, 0.45 / 0.6, 1e-6);
  ASSERT_TRUE(r.binding.has_value());
  EXPECT_EQ(r.binding->kind, LimitViolation::Kind::PoseRange);
  EXPECT_EQ(r.binding->index, kX);
}

}  // namespace
}  // namespace stewart
