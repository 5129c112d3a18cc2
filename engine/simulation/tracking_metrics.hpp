#pragma once
// Quality figures of a simulated run against its command: RMS, largest and
// integral squared error (ISE) per actuator and per pose axis, R^2 of the
// actual pose against the commanded one per axis (paper 001's accuracy
// measure), and the energy-type indices of paper 002: MOE = integral of the
// squared motor torque and of the squared power. Integrals are trapezoidal
// over the recorded samples from `from_s` on.

#include <array>
#include <span>
#include <vector>

#include "engine/simulation/simulate.hpp"

namespace stewart {

struct ErrorStats {
  double rms = 0.0;      // unit
  double max_abs = 0.0;  // unit
  double ise = 0.0;      // unit^2 s
};

struct TrackingMetrics {
  double from_s = 0.0, to_s = 0.0;
  std::vector<ErrorStats> position_error;  // per actuator, m or rad (commanded - actual)
  std::vector<ErrorStats> velocity_error;  // per actuator, m/s or rad/s
  // Per actuator: commanded minus actual motor speed [rad/s]; the commanded
  // motor speed is the commanded rate times the lift's gear ratio (1 otherwise).
  std::vector<ErrorStats> motor_speed_error;
  std::array<ErrorStats, 6> pose_error{};  // per pose coordinate, m or rad
  // R^2 = 1 - sum (actual - commanded)^2 / sum (commanded - mean)^2 per pose
  // coordinate; NaN where the command does not move (no variance to explain).
  std::array<double, 6> pose_r_squared{};
  std::vector<double> peak_effort;         // max |effort| per actuator (N or N m)
  std::vector<double> peak_motor_torque;   // N m
  std::vector<double> peak_power;          // max |power| per actuator, W
  std::vector<double> moe_effort;          // integral effort^2 dt, (N or N m)^2 s
  std::vector<double> moe_motor_torque;    // integral motor torque^2 dt, N^2 m^2 s
  std::vector<double> moe_power;           // integral power^2 dt, W^2 s
  std::vector<double> saturated_fraction;  // share of the time a limit cut the command
};

// Metrics of a run over [from_s, its end]; a run with fewer than 2 samples in
// that window gives zeros (and NaN R^2).
TrackingMetrics trackingMetrics(const Model& model, const SimulationResult& run, double from_s = 0.0);

// R^2 of `actual` against `reference` as above (NaN if the reference is flat
// within 1e-12 of its scale or the sizes differ or are below 2).
double rSquared(std::span<const double> actual, std::span<const double> reference);

}  // namespace stewart
