#pragma once
// Test signals for identification and acceptance runs: sine, linear chirp and
// (optionally smoothed) step, sampled uniformly, applied to one pose coordinate
// around a centre pose or to actuators around given actuator values.
//
// Sampling: t_k = k / rate for k = 0 .. floor(duration * rate) (t = 0 and, when
// duration * rate is whole, t = duration included). Values are in the unit of
// the target: m or rad for pose coordinates, m (prismatic) or rad (rotary) for actuators.

#include <Eigen/Core>
#include <variant>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

// offset + amplitude * sin(2 pi frequency t + phase).
struct SineSignal {
  double amplitude = 0.0;
  double frequency = 1.0;  // Hz
  double phase = 0.0;      // rad
  double offset = 0.0;
};

// Linear chirp: the instantaneous frequency goes from f0 at t = 0 to f1 at
// t = sweep_time and stays at f1 after; value = offset + amplitude * sin(phi(t) + phase),
// phi(t) = 2 pi (f0 t + (f1 - f0) t^2 / (2 sweep_time)) during the sweep.
struct ChirpSignal {
  double amplitude = 0.0;
  double f0 = 0.1;          // Hz
  double f1 = 1.0;          // Hz
  double sweep_time = 1.0;  // s
  double phase = 0.0;       // rad
  double offset = 0.0;
};

// 0 before `time`, `height` after time + ramp_time; in between a cosine ramp
// height * (1 - cos(pi s)) / 2, s = (t - time) / ramp_time (velocity continuous).
// ramp_time = 0 is an ideal step (the value at t = time is height).
struct StepSignal {
  double time = 0.0;  // s
  double height = 0.0;
  double ramp_time = 0.0;  // s
};

using TestSignal = std::variant<SineSignal, ChirpSignal, StepSignal>;

struct SignalSampling {
  double duration = 1.0;  // s, >= 0
  double rate = 100.0;    // Hz, > 0
};

// InputError if a parameter is out of range (negative frequency, sweep_time <= 0, ...).
void validateTestSignal(const TestSignal& signal);

// The signal's value at time t.
double evaluateTestSignal(const TestSignal& signal, double t);

// Sample times as documented above.
std::vector<double> sampleTimes(const SignalSampling& sampling);

// The signal at sampleTimes(sampling).
std::vector<double> sampleTestSignal(const TestSignal& signal, const SignalSampling& sampling);

// centre with pose[axis] += signal(t) at each sample time (axis kX..kYaw).
PoseTrajectory testSignalTrajectory(const TestSignal& signal, const SignalSampling& sampling, int axis,
                                    const Pose& centre);

// Actuator test runs: values(k, i) = centre_values[i] + signal_i(times[k]);
// rows are samples, columns actuators (the layout of the cubic planner's knots).
struct ActuatorSignalTable {
  std::vector<double> times;
  Eigen::MatrixXd values;  // times.size() x n
};

// One signal per actuator (signals.size() == centre_values.size()).
ActuatorSignalTable actuatorTestSignals(const std::vector<TestSignal>& signals, const SignalSampling& sampling,
                                        const Eigen::VectorXd& centre_values);

// One signal on actuator `actuator`; the others hold their centre values.
ActuatorSignalTable actuatorTestSignal(const TestSignal& signal, int actuator, const SignalSampling& sampling,
                                       const Eigen::VectorXd& centre_values);

}  // namespace stewart
