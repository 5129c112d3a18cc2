#include "engine/trajectory/test_signals.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>

#include "engine/core/resource_limits.hpp"
#include "engine/core/text_number.hpp"

namespace stewart {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void require(bool ok, const std::string& what, double got, const std::string& expected) {
  if (!ok) throw InputError(what + ": got " + std::to_string(got) + ", expected " + expected);
}

void requireFinite(std::initializer_list<double> values, const std::string& what) {
  for (const double v : values)
    if (!std::isfinite(v)) throw InputError(what + ": expected finite parameters");
}

double chirpPhase(const ChirpSignal& c, double t) {
  const double ts = std::min(t, c.sweep_time);
  const double during = kTwoPi * (c.f0 * ts + (c.f1 - c.f0) * ts * ts / (2.0 * c.sweep_time));
  return during + kTwoPi * c.f1 * (t - ts);
}

}  // namespace

void validateTestSignal(const TestSignal& signal) {
  if (const auto* s = std::get_if<SineSignal>(&signal)) {
    requireFinite({s->amplitude, s->frequency, s->phase, s->offset}, "sine signal");
    require(s->frequency >= 0.0, "sine frequency", s->frequency, ">= 0 Hz");
  } else if (const auto* c = std::get_if<ChirpSignal>(&signal)) {
    requireFinite({c->amplitude, c->f0, c->f1, c->sweep_time, c->phase, c->offset}, "chirp signal");
    require(c->f0 >= 0.0, "chirp f0", c->f0, ">= 0 Hz");
    require(c->f1 >= 0.0, "chirp f1", c->f1, ">= 0 Hz");
    require(c->sweep_time > 0.0, "chirp sweep_time", c->sweep_time, "> 0 s");
  } else {
    const auto& st = std::get<StepSignal>(signal);
    requireFinite({st.time, st.height, st.ramp_time}, "step signal");
    require(st.ramp_time >= 0.0, "step ramp_time", st.ramp_time, ">= 0 s");
  }
}

double evaluateTestSignal(const TestSignal& signal, double t) {
  if (const auto* s = std::get_if<SineSignal>(&signal))
    return s->offset + s->amplitude * std::sin(kTwoPi * s->frequency * t + s->phase);
  if (const auto* c = std::get_if<ChirpSignal>(&signal))
    return c->offset + c->amplitude * std::sin(chirpPhase(*c, t) + c->phase);
  const auto& st = std::get<StepSignal>(signal);
  if (t < st.time) return 0.0;
  if (t >= st.time + st.ramp_time) return st.height;
  const double s = (t - st.time) / st.ramp_time;
  return st.height * 0.5 * (1.0 - std::cos(std::numbers::pi * s));
}

std::vector<double> sampleTimes(const SignalSampling& sampling) {
  require(std::isfinite(sampling.rate) && sampling.rate > 0.0, "test signal sample rate", sampling.rate, "> 0 Hz");
  require(std::isfinite(sampling.duration) && sampling.duration >= 0.0, "test signal duration", sampling.duration,
          ">= 0 s");
  requireWithinLimit(trajectorySamples(), sampling.duration * sampling.rate, "test signal",
                     numberText(sampling.duration) + " s at " + numberText(sampling.rate) + " Hz");
  // The small tolerance keeps t = duration when duration * rate is whole up to rounding.
  const auto last = static_cast<long>(std::floor(sampling.duration * sampling.rate + 1e-9));
  std::vector<double> times(last + 1);
  for (long k = 0; k <= last; ++k) times[k] = static_cast<double>(k) / sampling.rate;
  return times;
}

std::vector<double> sampleTestSignal(const TestSignal& signal, const SignalSampling& sampling) {
  validateTestSignal(signal);
  std::vector<double> values;
  for (const double t : sampleTimes(sampling)) values.push_back(evaluateTestSignal(signal, t));
  return values;
}

PoseTrajectory testSignalTrajectory(const TestSignal& signal, const SignalSampling& sampling, int axis,
                                    const Pose& centre) {
  if (axis < kX || axis > kYaw)
    throw InputError("test signal axis: got " + std::to_string(axis) + ", expected 0..5 (x .. yaw)");
  PoseTrajectory trajectory;
  trajectory.origin = "test signal";
  trajectory.times = sampleTimes(sampling);
  const std::vector<double> values = sampleTestSignal(signal, sampling);
  for (const double v : values) {
    Pose pose = centre;
    pose[axis] += v;
    trajectory.poses.push_back(pose);
  }
  return trajectory;
}

ActuatorSignalTable actuatorTestSignals(const std::vector<TestSignal>& signals, const SignalSampling& sampling,
                                        const Eigen::VectorXd& centre_values) {
  if (static_cast<Eigen::Index>(signals.size()) != centre_values.size())
    throw InputError("actuator test signals: got " + std::to_string(signals.size()) + " signals, expected " +
                     std::to_string(centre_values.size()) + " (one per actuator)");
  ActuatorSignalTable table;
  table.times = sampleTimes(sampling);
  table.values.resize(static_cast<Eigen::Index>(table.times.size()), centre_values.size());
  for (Eigen::Index i = 0; i < centre_values.size(); ++i) {
    const std::vector<double> v = sampleTestSignal(signals[i], sampling);
    for (Eigen::Index k = 0; k < table.values.rows(); ++k) table.values(k, i) = centre_values[i] + v[k];
  }
  return table;
}

ActuatorSignalTable actuatorTestSignal(const TestSignal& signal, int actuator, const SignalSampling& sampling,
                                       const Eigen::VectorXd& centre_values) {
  if (actuator < 0 || actuator >= centre_values.size())
    throw InputError("actuator test signal: actuator " + std::to_string(actuator) + " out of range, expected 0.." +
                     std::to_string(centre_values.size() - 1));
  std::vector<TestSignal> signals(centre_values.size(), StepSignal{});
  signals[actuator] = signal;
  return actuatorTestSignals(signals, sampling, centre_values);
}

}  // namespace stewart
