#include "engine/simulation/simulate.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/control/actuator_model.hpp"
#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/core/text_number.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"

namespace stewart {
namespace {

// ---- Command interpolation ------------------------------------------------

// The pose samples with angles unwrapped (consecutive differences within pi,
// so a yaw passing +-pi interpolates the short way) and their rates by
// second-order differences on the (possibly non-uniform) grid.
class CommandInterpolator {
 public:
  explicit CommandInterpolator(const PoseTrajectory& trajectory)
      : times_(trajectory.times), poses_(trajectory.poses), rates_(poses_.size()) {
    for (std::size_t k = 1; k < poses_.size(); ++k)
      for (int c = kRoll; c <= kYaw; ++c) {
        const double step = wrapAngle(poses_[k][c] - poses_[k - 1][c]);
        poses_[k][c] = poses_[k - 1][c] + step;
      }
    const std::size_t n = poses_.size();
    if (n == 2) {
      rates_[0] = rates_[1] = (poses_[1] - poses_[0]) / (times_[1] - times_[0]);
      return;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const ThreePointWeights w = threePointWeights(times_, static_cast<int>(k));
      const std::size_t c = w.centre;
      rates_[k] = w.first[0] * poses_[c - 1] + w.first[1] * poses_[c] + w.first[2] * poses_[c + 1];
    }
  }

  // The platform's twist at the first sample: the run starts on the
  // trajectory, moving as commanded (at rest if the command starts at rest).
  Twist startTwist() const { return twistFromPoseRates(poses_.front(), rates_.front()); }

  // Pose, rates and accelerations at t (clamped to the samples' span).
  void evaluate(double t, Pose& pose, Vec6& rates, Vec6& accelerations) {
    t = std::clamp(t, times_.front(), times_.back());
    while (segment_ + 2 < times_.size() && t > times_[segment_ + 1]) ++segment_;
    while (segment_ > 0 && t < times_[segment_]) --segment_;
    const std::size_t k = segment_;
    const double h = times_[k + 1] - times_[k];
    const double s = (t - times_[k]) / h;
    const Vec6 &p0 = poses_[k], &p1 = poses_[k + 1];
    const Vec6 m0 = rates_[k] * h, m1 = rates_[k + 1] * h;
    // Cubic Hermite basis and its derivatives in s.
    const double s2 = s * s, s3 = s2 * s;
    pose = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    rates = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
    accelerations = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  }

 private:
  std::vector<double> times_;
  std::vector<Pose> poses_;
  std::vector<Vec6> rates_;
  std::size_t segment_ = 0;
};

void checkTrajectory(const PoseTrajectory& commanded) {
  if (commanded.sampleCount() < 2 || commanded.poses.size() != commanded.times.size())
    throw InputError("simulation: the commanded trajectory needs at least 2 samples with one pose per time (got " +
                     std::to_string(commanded.times.size()) + " times, " + std::to_string(commanded.poses.size()) +
                     " poses)");
  for (int k = 1; k < commanded.sampleCount(); ++k)
    if (!(commanded.times[k] > commanded.times[k - 1]))
      throw InputError("simulation: trajectory times must increase strictly; sample " + std::to_string(k) + " at " +
                       std::to_string(commanded.times[k]) + " s follows " + std::to_string(commanded.times[k - 1]) +
                       " s");
}

std::vector<double> axisAnglesAt(const SerialAxesCommand& c, Eigen::Index row) {
  std::vector<double> angles(static_cast<std::size_t>(c.angle.cols()));
  for (Eigen::Index a = 0; a < c.angle.cols(); ++a) angles[a] = c.angle(row, a);
  return angles;
}

void checkAxesCommand(const SerialAxesCommand& c, const Model& model) {
  if (c.empty()) return;
  const auto samples = static_cast<Eigen::Index>(c.times.size());
  const auto axes = static_cast<Eigen::Index>(model.serial_axes.size());
  for (const Eigen::MatrixXd* m : {&c.angle, &c.velocity, &c.acceleration})
    if (m->rows() != samples || m->cols() != axes)
      throw InputError("simulation: the serial axes' command has " + std::to_string(m->rows()) + " x " +
                       std::to_string(m->cols()) + " values, expected " + std::to_string(samples) + " samples x " +
                       std::to_string(axes) + " axes");
  for (Eigen::Index k = 1; k < samples; ++k)
    if (!(c.times[k] > c.times[k - 1]))
      throw InputError("simulation: the serial axes' command times must increase strictly; sample " +
                       std::to_string(k) + " at " + numberText(c.times[k]) + " s");
  if (!c.angle.allFinite() || !c.velocity.allFinite() || !c.acceleration.allFinite())
    throw InputError("simulation: the serial axes' command has a non-finite value");
}

void checkOptions(const SimulationOptions& options, const Model& model) {
  checkAxesCommand(options.axes, model);
  if (!(options.physics.step_s > 0.0))
    throw InputError("simulation: step_s must be > 0 (got " + std::to_string(options.physics.step_s) + ")");
  const double drift = options.loop_drift_tolerance_m;
  if (!(drift > 0.0 && drift <= kMaxLoopDriftToleranceM))
    throw InputError("simulation: loop_drift_tolerance_m is " + numberText(drift) + ", expected a number in (0, " +
                     numberText(kMaxLoopDriftToleranceM) +
                     "] m (a NaN or huge tolerance would switch the divergence "
                     "guard off)");
  if (options.record_every < 1)
    throw InputError("simulation: record_every must be >= 1 (got " + std::to_string(options.record_every) + ")");
  const std::size_t n = options.control.gains.size();
  if (n > 1 && static_cast<int>(n) != model.legCount())
    throw InputError("simulation: " + std::to_string(n) + " controller gains for " + std::to_string(model.legCount()) +
                     " actuators (give one per actuator, or one for all)");
}

// ---- The loop ---------------------------------------------------------------

struct Recorder {
  SimulationResult& r;
  int rows = 0;

  Recorder(SimulationResult& result, int capacity, int legs, int axes) : r(result) {
    for (Eigen::MatrixXd* m : {&r.commanded_position, &r.actual_position, &r.commanded_velocity, &r.actual_velocity,
                               &r.feedforward, &r.command, &r.effort, &r.motor_speed, &r.motor_torque, &r.power})
      m->setZero(capacity, legs);
    r.saturated.setZero(capacity, legs);
    for (Eigen::MatrixXd* m : {&r.axis_commanded, &r.axis_actual, &r.axis_torque}) m->setZero(capacity, axes);
    r.loop_drift_m.setZero(capacity);
    r.energy_j.setZero(capacity);
    r.time.reserve(capacity);
    r.commanded_pose.reserve(capacity);
    r.actual_pose.reserve(capacity);
  }

  void finish() {
    for (Eigen::MatrixXd* m : {&r.commanded_position, &r.actual_position, &r.commanded_velocity, &r.actual_velocity,
                               &r.feedforward, &r.command, &r.effort, &r.motor_speed, &r.motor_torque, &r.power,
                               &r.axis_commanded, &r.axis_actual, &r.axis_torque})
      m->conservativeResize(rows, m->cols());
    r.saturated.conservativeResize(rows, r.saturated.cols());
    r.loop_drift_m.conservativeResize(rows);
    r.energy_j.conservativeResize(rows);
  }
};

std::string formatted(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

LoopSettings loopSettings(const SimulationOptions& o) {
  LoopSettings l;
  l.physics = o.physics;
  l.control = o.control;
  l.actuated = o.actuated;
  l.plant = o.plant;
  return l;
}

// Interpolates the command to each step, adds the inverse-dynamics
// feed-forward, and runs the closed loop; records every k-th step.
class Simulation {
 public:
  Simulation(const Model& model, const PoseTrajectory& commanded, const SimulationOptions& options)
      : model_(model),
        options_(options),
        command_(commanded),
        n_(model.legCount()),
        axes_(static_cast<int>(model.serial_axes.size())),
        loop_(model, loopSettings(options), commanded.poses.front(), command_.startTwist(),
              options.axes.empty() ? std::vector<double>{} : axisAnglesAt(options.axes, 0)) {}

  SimulationResult run(double start_time, double duration, const SimulationProgress& progress,
                       const std::atomic<bool>* cancel) {
    const double dt = options_.physics.step_s;
    const long steps = std::max(1L, std::lround(duration / dt));
    const int every = options_.record_every;
    const int capacity = static_cast<int>(steps / every + 2);
    SimulationResult result;
    result.stable_pd = loop_.stablePd();
    result.hobby_servos = options_.plant.servo.has_value();
    result.servo_loop = options_.control.servo_loop.has_value();
    Recorder rec(result, capacity, n_, axes_);
    const long progress_every = std::max(1L, steps / 100);
    const auto wall_start = std::chrono::steady_clock::now();
    for (long k = 0; k <= steps; ++k) {
      const double t = start_time + k * dt;
      const PlatformPhysicsState s = loop_.state();
      result.stop_time_s = t;
      result.max_loop_drift_m = std::max(result.max_loop_drift_m, std::isfinite(s.loop_drift_m) ? s.loop_drift_m : 0.0);
      if (const auto stop = loopStop(s, t, options_.loop_drift_tolerance_m, cancel)) {
        result.status = stop->cancelled ? SimulationStatus::Cancelled : SimulationStatus::Diverged;
        result.message = stop->message;
        break;
      }
      if (!reference(t)) {
        result.status = SimulationStatus::Diverged;
        result.message = failure_;
        break;
      }
      if (k < steps) {
        loop_.step(t, reference_);
        result.steps = k + 1;
      }
      if (k % every == 0 || k == steps) record(rec, t, s);
      if (progress && (k % progress_every == 0 || k == steps)) progress(static_cast<double>(k) / steps);
    }
    rec.finish();
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const double simulated = result.steps * dt;
    result.real_time_factor = result.wall_time_s > 0.0 ? simulated / result.wall_time_s : 0.0;
    if (result.completed())
      result.message = formatted("completed %.3f s in %.0f steps", simulated, static_cast<double>(result.steps));
    return result;
  }

 private:
  // The loop's reference at time t: interpolated pose, actuator motion by
  // IK, and the inverse-dynamics feed-forward. False (with failure_) if the
  // command cannot be followed.
  bool reference(double t) {
    Pose pose;
    Vec6 rates, accelerations;
    command_.evaluate(t, pose, rates, accelerations);
    commanded_pose_ = pose;
    const PlatformMotion motion = platformMotionFromPoseRates(pose, rates, accelerations);
    LoopReference& r = reference_;
    if (!actuatorMotion(model_, pose, motion.twist, motion.twist_dot, r.position, r.velocity, r.acceleration)) {
      failure_ = formatted("commanded pose cannot be reached (a leg cannot close) at t = %.4f s", t);
      return false;
    }
    r.feedforward_effort = VecN::Zero(n_);
    r.axis_feedforward.assign(axes_, 0.0);
    const SerialAxesMotion axes = axisCommand(t);
    r.axis_angle = axes.angle;
    r.axis_velocity = axes.velocity;
    if (options_.actuated && options_.control.feedforward) {
      InverseDynamicsOptions gravity;
      gravity.gravity = options_.physics.gravity;
      const InverseDynamicsResult id = inverseDynamics(model_, motion, axes, gravity);
      if (!id.valid) {
        failure_ = formatted("inverse dynamics failed at t = %.4f s: ", t) + id.failure;
        return false;
      }
      r.feedforward_effort = id.actuator_efforts;
      for (int k = 0; k < axes_ && k < static_cast<int>(id.axes.size()); ++k)
        r.axis_feedforward[k] = id.axes[k].joint_torque;
    }
    return true;
  }

  // The serial axes' command at t: linear between the samples (clamped to
  // their span); all at rest at 0 without a command.
  SerialAxesMotion axisCommand(double t) {
    SerialAxesMotion m;
    m.angle.assign(axes_, 0.0);
    m.velocity.assign(axes_, 0.0);
    m.acceleration.assign(axes_, 0.0);
    const SerialAxesCommand& c = options_.axes;
    if (c.empty()) return m;
    t = std::clamp(t, c.times.front(), c.times.back());
    while (axis_segment_ + 2 < c.times.size() && t > c.times[axis_segment_ + 1]) ++axis_segment_;
    while (axis_segment_ > 0 && t < c.times[axis_segment_]) --axis_segment_;
    const std::size_t k = axis_segment_;
    const double h = c.times.size() > 1 ? c.times[k + 1] - c.times[k] : 1.0;
    const double w = c.times.size() > 1 ? (t - c.times[k]) / h : 0.0;
    const auto row = static_cast<Eigen::Index>(k),
               next = static_cast<Eigen::Index>(std::min(k + 1, c.times.size() - 1));
    for (int a = 0; a < axes_; ++a) {
      m.angle[a] = (1.0 - w) * c.angle(row, a) + w * c.angle(next, a);
      m.velocity[a] = (1.0 - w) * c.velocity(row, a) + w * c.velocity(next, a);
      m.acceleration[a] = (1.0 - w) * c.acceleration(row, a) + w * c.acceleration(next, a);
    }
    return m;
  }

  // One row: the measured state s before a step and what the controller
  // did in that step (the last row, where no step follows, repeats the
  // previous step's output).
  void record(Recorder& rec, double t, const PlatformPhysicsState& s) {
    SimulationResult& r = rec.r;
    const LoopOutput& out = loop_.output();
    const int row = rec.rows++;
    r.time.push_back(t);
    r.commanded_position.row(row) = reference_.position.transpose();
    r.actual_position.row(row) = s.actuator_positions.transpose();
    r.commanded_velocity.row(row) = reference_.velocity.transpose();
    r.actual_velocity.row(row) = s.actuator_velocities.transpose();
    for (int i = 0; i < n_; ++i) {
      const DeliveredEffort& d = out.delivered[i];
      r.feedforward(row, i) = out.feedforward[i];
      r.command(row, i) = out.command[i];
      r.effort(row, i) = d.delivered;
      r.motor_speed(row, i) = d.motor_speed;
      r.motor_torque(row, i) = d.motor_torque;
      r.power(row, i) = d.power;
      r.saturated(row, i) = d.saturated ? 1 : 0;
    }
    r.commanded_pose.push_back(commanded_pose_);
    r.actual_pose.push_back(s.pose);
    for (int k = 0; k < axes_; ++k) {
      r.axis_commanded(row, k) = k < static_cast<int>(reference_.axis_angle.size()) ? reference_.axis_angle[k] : 0.0;
      r.axis_actual(row, k) = k < static_cast<int>(s.axis_angles.size()) ? s.axis_angles[k] : 0.0;
      r.axis_torque(row, k) = out.axis_torque[k];
    }
    r.loop_drift_m[row] = s.loop_drift_m;
    r.energy_j[row] = s.kinetic_energy + s.potential_energy;
  }

  const Model& model_;
  const SimulationOptions& options_;
  std::size_t axis_segment_ = 0;
  CommandInterpolator command_;
  const int n_, axes_;
  ClosedLoop loop_;
  LoopReference reference_;
  Pose commanded_pose_ = Pose::Zero();
  std::string failure_;
};

}  // namespace

SimulationOptions onIdealPlant(SimulationOptions options) {
  options.plant = Plant{};
  options.control.servo_loop.reset();
  return options;
}

const char* simulationStatusName(SimulationStatus s) {
  switch (s) {
    case SimulationStatus::Completed:
      return "completed";
    case SimulationStatus::Diverged:
      return "diverged";
    case SimulationStatus::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

SimulationResult simulateTrajectory(const Model& model, const PoseTrajectory& commanded,
                                    const SimulationOptions& options, const SimulationProgress& progress,
                                    const std::atomic<bool>* cancel) {
  checkTrajectory(commanded);
  checkOptions(options, model);
  // Refused before any state is allocated; the request names duration and step.
  requireWithinLimit(simulationSteps(), commanded.duration() / options.physics.step_s, "simulation",
                     numberText(commanded.duration()) + " s at a " + numberText(options.physics.step_s) + " s step",
                     "; simulate a shorter trajectory (crop it) or use a longer step");
  Simulation simulation(model, commanded, options);  // throws InputError if the first pose cannot be assembled
  return simulation.run(commanded.times.front(), commanded.duration(), progress, cancel);
}

}  // namespace stewart
