#include "engine/simulation/tracking_metrics.hpp"

#include <cmath>
#include <limits>

namespace stewart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// First recorded sample at or after from_s.
int firstSample(const SimulationResult& run, double from_s) {
  int k = 0;
  while (k < run.samples() && run.time[k] < from_s) ++k;
  return k;
}

// Trapezoidal integral of f(k)^2 and largest |f(k)| over samples [first, last].
template <class F>
void accumulate(const SimulationResult& run, int first, F&& f, double& integral_sq, double& max_abs) {
  integral_sq = 0.0;
  max_abs = 0.0;
  for (int k = first; k < run.samples(); ++k) {
    const double v = f(k);
    max_abs = std::max(max_abs, std::abs(v));
    if (k > first) {
      const double previous = f(k - 1);
      integral_sq += 0.5 * (v * v + previous * previous) * (run.time[k] - run.time[k - 1]);
    }
  }
}

template <class F>
ErrorStats errorStats(const SimulationResult& run, int first, F&& error) {
  ErrorStats s;
  accumulate(run, first, error, s.ise, s.max_abs);
  const double span = run.time.back() - run.time[first];
  s.rms = span > 0.0 ? std::sqrt(s.ise / span) : 0.0;
  return s;
}

}  // namespace

double rSquared(std::span<const double> actual, std::span<const double> reference) {
  if (actual.size() != reference.size() || reference.size() < 2) return kNaN;
  double mean = 0.0, scale = 0.0;
  for (double r : reference) {
    mean += r;
    scale = std::max(scale, std::abs(r));
  }
  mean /= static_cast<double>(reference.size());
  double residual = 0.0, total = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    residual += (actual[k] - reference[k]) * (actual[k] - reference[k]);
    total += (reference[k] - mean) * (reference[k] - mean);
  }
  const double flat = 1e-12 * std::max(scale, 1e-12);
  if (total <= flat * flat * static_cast<double>(reference.size())) return kNaN;
  return 1.0 - residual / total;
}

TrackingMetrics trackingMetrics(const Model& model, const SimulationResult& run, double from_s) {
  TrackingMetrics m;
  const int n = static_cast<int>(run.actual_position.cols());
  const int first = firstSample(run, from_s);
  m.position_error.resize(n);
  m.velocity_error.resize(n);
  m.motor_speed_error.resize(n);
  m.peak_effort.assign(n, 0.0);
  m.peak_motor_torque.assign(n, 0.0);
  m.peak_power.assign(n, 0.0);
  m.moe_effort.assign(n, 0.0);
  m.moe_motor_torque.assign(n, 0.0);
  m.moe_power.assign(n, 0.0);
  m.saturated_fraction.assign(n, 0.0);
  m.pose_r_squared.fill(kNaN);
  if (run.samples() - first < 2) return m;
  m.from_s = run.time[first];
  m.to_s = run.time.back();

  for (int i = 0; i < n; ++i) {
    m.position_error[i] =
        errorStats(run, first, [&](int k) { return run.commanded_position(k, i) - run.actual_position(k, i); });
    m.velocity_error[i] =
        errorStats(run, first, [&](int k) { return run.commanded_velocity(k, i) - run.actual_velocity(k, i); });
    const double ratio = model.lift_drive ? model.lift_drive->gear_ratio : 1.0;
    m.motor_speed_error[i] =
        errorStats(run, first, [&](int k) { return ratio * run.commanded_velocity(k, i) - run.motor_speed(k, i); });
    accumulate(
        run, first, [&](int k) { return run.effort(k, i); }, m.moe_effort[i], m.peak_effort[i]);
    accumulate(
        run, first, [&](int k) { return run.motor_torque(k, i); }, m.moe_motor_torque[i], m.peak_motor_torque[i]);
    accumulate(
        run, first, [&](int k) { return run.power(k, i); }, m.moe_power[i], m.peak_power[i]);
    int saturated = 0;
    for (int k = first; k < run.samples(); ++k) saturated += run.saturated(k, i) != 0;
    m.saturated_fraction[i] = static_cast<double>(saturated) / (run.samples() - first);
  }
  for (int c = 0; c < 6; ++c) {
    m.pose_error[c] = errorStats(run, first, [&](int k) { return run.commanded_pose[k][c] - run.actual_pose[k][c]; });
    std::vector<double> actual, reference;
    for (int k = first; k < run.samples(); ++k) {
      actual.push_back(run.actual_pose[k][c]);
      reference.push_back(run.commanded_pose[k][c]);
    }
    m.pose_r_squared[c] = rSquared(actual, reference);
  }
  return m;
}

}  // namespace stewart
