#pragma once
// Synthetic breathing motion, so the organ-motion example runs without
// recorded data: the model of Lujan et al. (1999, Med. Phys. 26(5), "A method
// for incorporating organ motion due to breathing into 3D dose calculations"),
//     z(t) = z0 - b cos^(2n)(pi t / tau - phi),
// with amplitude b, period tau, shape exponent n and phase phi. z0 is the
// end-exhale position; a larger n makes the motion dwell longer at exhale and
// the inhale peak narrower, as measured on patients (n = 1..3 typical).
//
// Here s(t) = cos^(2n)(pi t / tau - phi), in [0, 1], is 0 at end exhale and 1
// at end inhale, and the pose is
//     position = centre.position + b (s - 1/2) u,
//     roll     = centre.roll + tilt_amplitude (s - 1/2),
// with u the unit `direction` (the way the point moves as the subject breathes
// in): the motion spans b (peak-to-peak) centred on `centre`, and the tilt is a
// rotation about the centre pose's own x axis (chest rising about a
// left-right axis).
//
// Cycle-to-cycle variation (optional): each breath, from one end exhale to the
// next, has its own amplitude b (1 + amplitude_variation * U) and period
// tau (1 + period_variation * V), with U, V independent and uniform in
// [-1, 1], drawn per breath from std::mt19937_64(seed) (raw 64-bit outputs
// mapped to doubles here, not through std::uniform_real_distribution, so the
// sequence is the same with every standard library). The exhale position
// (s = 0) stays at centre - b/2 u for every breath, so changing breaths never
// makes the motion jump; only the depth of the inhale (and, in proportion,
// of the tilt) varies, as in real breathing. With both variations 0 the
// motion is exactly the formula above.

#include <cstdint>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

struct BreathingModelOptions {
  double amplitude = 0.01;               // b, peak-to-peak displacement [m], >= 0
  double period = 4.0;                   // tau [s], > 0
  double exponent = 2.0;                 // n, >= 1 (need not be an integer)
  double phase = 0.0;                    // phi [rad]; 0 starts at end inhale
  Vec3 direction = Vec3(0.0, 0.3, 1.0);  // displacement direction, normalised here; mostly z, some y
  double tilt_amplitude = 0.0;           // peak-to-peak rotation about the centre's x axis [rad]
  double duration = 60.0;                // [s], >= 0; samples at 0, 1/rate, ... up to duration
  double rate_hz = 100.0;                // samples per second, > 0
  Pose centre = Pose::Zero();            // the pose the motion is centred on, e.g. the home pose
  double amplitude_variation = 0.0;      // relative half-range of the per-breath amplitude, in [0, 1)
  double period_variation = 0.0;         // relative half-range of the per-breath period, in [0, 1)
  std::uint64_t seed = 1;                // of the per-breath variation
};

// The shortest breath, period * (1 - period_variation), must span at least
// this many samples: a shorter one is not sampled at all.
inline constexpr double kMinSamplesPerBreath = 4.0;

// Samples the breathing model. Throws InputError naming the parameter and its
// value for an invalid option (period <= 0, rate_hz <= 0, exponent < 1,
// amplitude < 0, duration < 0, a zero direction, a variation outside [0, 1),
// a non-finite value, more samples than trajectorySamples() accepts, a breath
// shorter than kMinSamplesPerBreath samples).
PoseTrajectory breathingTrajectory(const BreathingModelOptions& options);

// s(t) of the header for constant amplitude and period: cos^(2n)(pi t / tau - phi).
double breathingShape(double t, double period, double exponent, double phase);

}  // namespace stewart
