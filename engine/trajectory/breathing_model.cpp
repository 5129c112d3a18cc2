#include "engine/trajectory/breathing_model.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "engine/core/resource_limits.hpp"

namespace stewart {

namespace {

constexpr double kPi = std::numbers::pi;

std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

[[noreturn]] void invalid(const char* name, double value, const char* expected) {
  throw InputError(std::string("breathing model: ") + name + " = " + number(value) + ", expected " + expected);
}

void validate(const BreathingModelOptions& o) {
  const auto finite = [](const char* name, double value) {
    if (!std::isfinite(value)) invalid(name, value, "a finite number");
  };
  finite("amplitude", o.amplitude);
  finite("period", o.period);
  finite("exponent", o.exponent);
  finite("phase", o.phase);
  finite("tilt_amplitude", o.tilt_amplitude);
  finite("duration", o.duration);
  finite("rate_hz", o.rate_hz);
  finite("amplitude_variation", o.amplitude_variation);
  finite("period_variation", o.period_variation);
  for (int i = 0; i < 6; ++i) finite("centre", o.centre[i]);
  if (o.amplitude < 0.0) invalid("amplitude", o.amplitude, ">= 0 m");
  if (o.period <= 0.0) invalid("period", o.period, "> 0 s");
  if (o.exponent < 1.0) invalid("exponent", o.exponent, ">= 1");
  if (o.duration < 0.0) invalid("duration", o.duration, ">= 0 s");
  if (o.rate_hz <= 0.0) invalid("rate_hz", o.rate_hz, "> 0 Hz");
  if (o.amplitude_variation < 0.0 || o.amplitude_variation >= 1.0)
    invalid("amplitude_variation", o.amplitude_variation, "in [0, 1)");
  if (o.period_variation < 0.0 || o.period_variation >= 1.0)
    invalid("period_variation", o.period_variation, "in [0, 1)");
  const double norm = o.direction.norm();
  if (!std::isfinite(norm) || norm == 0.0)
    throw InputError("breathing model: direction = (" + number(o.direction.x()) + ", " + number(o.direction.y()) +
                     ", " + number(o.direction.z()) + "), expected a finite non-zero vector");
  requireWithinLimit(trajectorySamples(), o.duration * o.rate_hz, "breathing model",
                     number(o.duration) + " s at " + number(o.rate_hz) + " Hz");
  const double shortest = o.period * (1.0 - o.period_variation);
  if (shortest * o.rate_hz < kMinSamplesPerBreath)
    throw InputError("breathing model: the shortest breath, period * (1 - period_variation) = " + number(shortest) +
                     " s, spans " + number(shortest * o.rate_hz) + " samples at " + number(o.rate_hz) +
                     " Hz, expected at least " + number(kMinSamplesPerBreath));
}

// Uniform in [-1, 1] from the generator's raw bits (the same on every standard library).
double symmetricUniform(std::mt19937_64& rng) {
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return 2.0 * unit - 1.0;
}

// The argument alpha of cos^(2n) and the amplitude, breath by breath. Breaths
// end where cos(alpha) = 0 (end exhale), alpha = pi/2 + k pi.
class BreathSequence {
 public:
  explicit BreathSequence(const BreathingModelOptions& o) : o_(o), rng_(o.seed) {
    alpha_start_ = -o.phase;
    const double k = std::floor((alpha_start_ - kPi / 2.0) / kPi);
    const double alpha_end = kPi / 2.0 + (k + 1.0) * kPi;
    draw();
    t_end_ = (alpha_end - alpha_start_) * period_ / kPi;
    next_alpha_start_ = alpha_end;
  }

  // Samples must come at non-decreasing times.
  void at(double t, double& alpha, double& amplitude) {
    while (t >= t_end_) {
      t_start_ = t_end_;
      alpha_start_ = next_alpha_start_;
      draw();
      t_end_ = t_start_ + period_;
      next_alpha_start_ = alpha_start_ + kPi;
      // validate() keeps breaths longer than a few samples; a breath too short to move the clock would spin here.
      if (!(t_end_ > t_start_))
        throw InputError("breathing model: a breath of " + number(period_) + " s does not advance the time " +
                         number(t_start_) + " s");
    }
    alpha = alpha_start_ + kPi * (t - t_start_) / period_;
    amplitude = amplitude_;
  }

 private:
  void draw() {
    const double u = symmetricUniform(rng_);
    const double v = symmetricUniform(rng_);
    amplitude_ = o_.amplitude * (1.0 + o_.amplitude_variation * u);
    period_ = o_.period * (1.0 + o_.period_variation * v);
  }

  const BreathingModelOptions& o_;
  std::mt19937_64 rng_;
  double t_start_ = 0.0, t_end_ = 0.0;
  double alpha_start_ = 0.0, next_alpha_start_ = 0.0;
  double amplitude_ = 0.0, period_ = 0.0;
};

}  // namespace

double breathingShape(double t, double period, double exponent, double phase) {
  const double c = std::cos(kPi * t / period - phase);
  return std::pow(c * c, exponent);
}

PoseTrajectory breathingTrajectory(const BreathingModelOptions& options) {
  validate(options);
  const Vec3 u = options.direction.normalized();
  const bool varies = options.amplitude_variation > 0.0 || options.period_variation > 0.0;
  // A small tolerance so that duration * rate = 600 gives 601 samples despite rounding.
  const int samples = static_cast<int>(std::floor(options.duration * options.rate_hz + 1e-9)) + 1;

  PoseTrajectory trajectory;
  trajectory.origin = "breathing model (Lujan 1999): b = " + number(options.amplitude) +
                      " m, tau = " + number(options.period) + " s, n = " + number(options.exponent);
  trajectory.times.resize(samples);
  trajectory.poses.resize(samples);
  BreathSequence breaths(options);
  for (int i = 0; i < samples; ++i) {
    const double t = i / options.rate_hz;
    double s = 0.0, amplitude = options.amplitude;
    if (varies) {
      double alpha = 0.0;
      breaths.at(t, alpha, amplitude);
      const double c = std::cos(alpha);
      s = std::pow(c * c, options.exponent);
    } else {
      s = breathingShape(t, options.period, options.exponent, options.phase);
    }
    // The exhale end (s = 0) is the same for every breath; see the header.
    const double displacement = amplitude * s - 0.5 * options.amplitude;
    Pose pose = options.centre;
    pose.head<3>() += displacement * u;
    // A deeper breath tilts the chest further, in proportion.
    const double depth = options.amplitude > 0.0 ? amplitude / options.amplitude : 1.0;
    pose[kRoll] += options.tilt_amplitude * (depth * s - 0.5);
    trajectory.times[i] = t;
    trajectory.poses[i] = pose;
  }
  return trajectory;
}

}  // namespace stewart
