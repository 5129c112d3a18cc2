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

void checkOptions(const SimulationOptions& options, const Model& model) {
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

// ---- Default gains ----------------------------------------------------------

// The closed loop of one actuator seen as an inertia m: m e'' + kd e' + kp e
// + ki integral(e) = 0. kp = m wn^2 and kd = 2 zeta wn m place the PD pair;
// ki keeps the paper's ratio ki / kp = 0.1 / 500 per second ("PID with tiny
// I"): the feed-forward carries gravity and inertia, and a larger integral
// (tried: kp wn / 20) stores the start-up transient and releases it over
// 20 / wn seconds.
PidGains gainsForInertia(double inertia, double natural_hz, double zeta) {
  const double wn = 2.0 * std::numbers::pi * natural_hz;
  PidGains g;
  g.kp = inertia * wn * wn;
  g.kd = 2.0 * zeta * wn * inertia;
  g.ki = g.kp * (0.1 / 500.0);
  g.back_calculation_gain = 1.0 / (2.0 * zeta / wn + 0.01);  // anti-windup about as fast as the loop
  return g;
}

// Closed-loop targets per family (see simulate.hpp / defaultGains).
constexpr double kHexapodNaturalHz = 15.0, kLiftNaturalHz = 10.0, kAxisNaturalHz = 10.0, kZeta = 0.9;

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

class Simulation {
 public:
  Simulation(const Model& model, const PoseTrajectory& commanded, const SimulationOptions& options)
      : model_(model),
        options_(options),
        command_(commanded),
        n_(model.legCount()),
        axes_(static_cast<int>(model.serial_axes.size())),
        platform_(model, commanded.poses.front(), options.physics, {}, command_.startTwist()),
        pid_(n_),
        drive_(n_),
        axis_pid_(axes_) {
    gains_ = options.control.gains.empty() ? defaultGains(model) : options.control.gains;
    axis_gains_ = options.control.axis_gains;
    const PidGains zero;
    if (axis_gains_.kp == zero.kp && axis_gains_.ki == zero.ki && axis_gains_.kd == zero.kd)
      axis_gains_ = defaultAxisGains(model);
    setUpDiscretisation(options.control.discretisation, options.physics.step_s);
    axis_limit_.resize(axes_);
    for (int k = 0; k < axes_; ++k) {
      const SerialAxis& a = model.serial_axes[k];
      axis_limit_[k] = a.max_torque > 0.0 ? a.max_torque * a.gear_ratio : std::numeric_limits<double>::infinity();
    }
  }

  // Chooses the feedback discretisation and, for the implicit one, the
  // scaling M_q (M_q + dt Kd)^-1 in mechanism units.
  void setUpDiscretisation(FeedbackDiscretisation choice, double dt) {
    if (choice == FeedbackDiscretisation::Explicit) return;
    Eigen::VectorXd kd(n_);
    for (int i = 0; i < n_; ++i) kd[i] = gainsOf(i).kd * controllerToMechanism(model_);
    implicit_scaling_ = implicitFeedbackScaling(actuatorInertiaAtHome(model_), kd, dt, choice);
    implicit_ = implicit_scaling_.size() > 0;
  }

  const PidGains& gainsOf(int i) const { return gains_.size() == 1 ? gains_[0] : gains_[i]; }

  SimulationResult run(double start_time, double duration, const SimulationProgress& progress,
                       const std::atomic<bool>* cancel) {
    const double dt = options_.physics.step_s;
    const long steps = std::max(1L, std::lround(duration / dt));
    const int every = options_.record_every;
    const int capacity = static_cast<int>(steps / every + 2);
    SimulationResult result;
    result.implicit_feedback = implicit_;
    Recorder rec(result, capacity, n_, axes_);
    const long progress_every = std::max(1L, steps / 100);
    const auto wall_start = std::chrono::steady_clock::now();
    for (long k = 0; k <= steps; ++k) {
      const double t_rel = k * dt;
      const PlatformPhysicsState s = platform_.state();
      result.stop_time_s = start_time + t_rel;
      result.max_loop_drift_m = std::max(result.max_loop_drift_m, std::isfinite(s.loop_drift_m) ? s.loop_drift_m : 0.0);
      if (stopped(result, s, start_time + t_rel, cancel)) break;
      if (!control(start_time + t_rel, s, dt)) {
        result.status = SimulationStatus::Diverged;
        result.message = failure_;
        break;
      }
      if (k % every == 0 || k == steps) record(rec, start_time + t_rel, s);
      if (k < steps) {
        platform_.step(efforts_, axis_torques_);
        result.steps = k + 1;
      }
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
  // Divergence or cancellation at this step: sets the status and message.
  bool stopped(SimulationResult& result, const PlatformPhysicsState& s, double t, const std::atomic<bool>* cancel) {
    const bool finite = s.finite && std::isfinite(s.loop_drift_m) && s.actuator_positions.allFinite() &&
                        s.actuator_velocities.allFinite() && s.pose.allFinite();
    if (!finite) {
      result.status = SimulationStatus::Diverged;
      result.message = formatted("non-finite mechanism state at t = %.4f s", t);
      return true;
    }
    if (s.loop_drift_m > options_.loop_drift_tolerance_m) {
      result.status = SimulationStatus::Diverged;
      result.message = formatted("loop drift %.4g mm above %.4g mm at t = %.4f s", 1e3 * s.loop_drift_m,
                                 1e3 * options_.loop_drift_tolerance_m, t);
      return true;
    }
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      result.status = SimulationStatus::Cancelled;
      result.message = formatted("cancelled at t = %.4f s", t);
      return true;
    }
    return false;
  }

  // Command, feed-forward, PID and actuator models for the step at time t:
  // fills efforts_ and axis_torques_. False (with failure_) if the command
  // cannot be followed.
  bool control(double t, const PlatformPhysicsState& s, double dt) {
    Pose pose;
    Vec6 rates, accelerations;
    command_.evaluate(t, pose, rates, accelerations);
    commanded_pose_ = pose;
    const PlatformMotion motion = platformMotionFromPoseRates(pose, rates, accelerations);
    if (!actuatorMotion(model_, pose, motion.twist, motion.twist_dot, q_cmd_, qd_cmd_, qdd_cmd_)) {
      failure_ = formatted("commanded pose cannot be reached (a leg cannot close) at t = %.4f s", t);
      return false;
    }
    ff_arm_ = VecN::Zero(n_);
    std::vector<double> axis_ff(axes_, 0.0);
    if (options_.actuated && options_.control.feedforward) {
      const InverseDynamicsResult id = inverseDynamics(model_, motion, {}, gravityOptions());
      if (!id.valid) {
        failure_ = formatted("inverse dynamics failed at t = %.4f s: ", t) + id.failure;
        return false;
      }
      ff_arm_ = id.actuator_efforts;
      for (int k = 0; k < axes_ && k < static_cast<int>(id.axes.size()); ++k) axis_ff[k] = id.axes[k].joint_torque;
    }
    efforts_ = VecN::Zero(n_);
    ff_ = command_out_ = VecN::Zero(n_);
    delivered_.assign(n_, DeliveredEffort{});
    VecN feedback = VecN::Zero(n_);
    for (int i = 0; i < n_ && options_.actuated; ++i) {
      const double rate = s.actuator_velocities[i];
      ff_[i] = options_.control.feedforward ? commandForEffort(model_, i, ff_arm_[i], rate, t, drive_[i]) : 0.0;
      const double error = q_cmd_[i] - s.actuator_positions[i], error_rate = qd_cmd_[i] - rate;
      if (implicit_) {
        // Limits come after the scaling: the PID itself runs unclamped.
        const double inf = std::numeric_limits<double>::infinity();
        feedback[i] =
            pidUpdateWithRate(gainsOf(i), pid_[i], error + dt * error_rate, error_rate, dt, 0.0, -inf, inf).unsaturated;
      } else {
        const CommandRange range = commandRange(model_, i, rate);
        feedback[i] =
            pidUpdateWithRate(gainsOf(i), pid_[i], error, error_rate, dt, ff_[i], range.min, range.max).unsaturated -
            ff_[i];
      }
    }
    if (implicit_) feedback = implicit_scaling_ * feedback;
    for (int i = 0; i < n_; ++i) {
      const double rate = s.actuator_velocities[i];
      if (!options_.actuated) {
        delivered_[i].motor_speed = commandsMotorTorque(model_) ? model_.lift_drive->gear_ratio * rate : rate;
        continue;
      }
      command_out_[i] = ff_[i] + feedback[i];
      delivered_[i] = deliverEffort(model_, i, command_out_[i], rate, t, drive_[i]);
      efforts_[i] = delivered_[i].delivered;
    }
    axis_torques_.assign(axes_, 0.0);
    if (options_.actuated)
      for (int k = 0; k < axes_; ++k) {
        const double angle = k < static_cast<int>(s.axis_angles.size()) ? s.axis_angles[k] : 0.0;
        const double rate = k < static_cast<int>(s.axis_velocities.size()) ? s.axis_velocities[k] : 0.0;
        axis_torques_[k] = pidUpdateWithRate(axis_gains_, axis_pid_[k], 0.0 - angle, 0.0 - rate, dt, axis_ff[k],
                                             -axis_limit_[k], axis_limit_[k])
                               .output;
      }
    return true;
  }

  InverseDynamicsOptions gravityOptions() const {
    InverseDynamicsOptions o;
    o.gravity = options_.physics.gravity;
    return o;
  }

  void record(Recorder& rec, double t, const PlatformPhysicsState& s) {
    SimulationResult& r = rec.r;
    const int row = rec.rows++;
    r.time.push_back(t);
    r.commanded_position.row(row) = q_cmd_.transpose();
    r.actual_position.row(row) = s.actuator_positions.transpose();
    r.commanded_velocity.row(row) = qd_cmd_.transpose();
    r.actual_velocity.row(row) = s.actuator_velocities.transpose();
    for (int i = 0; i < n_; ++i) {
      r.feedforward(row, i) = ff_[i];
      r.command(row, i) = command_out_[i];
      r.effort(row, i) = delivered_[i].delivered;
      r.motor_speed(row, i) = delivered_[i].motor_speed;
      r.motor_torque(row, i) = delivered_[i].motor_torque;
      r.power(row, i) = delivered_[i].power;
      r.saturated(row, i) = delivered_[i].saturated ? 1 : 0;
    }
    r.commanded_pose.push_back(commanded_pose_);
    r.actual_pose.push_back(s.pose);
    for (int k = 0; k < axes_; ++k) {
      r.axis_commanded(row, k) = 0.0;
      r.axis_actual(row, k) = k < static_cast<int>(s.axis_angles.size()) ? s.axis_angles[k] : 0.0;
      r.axis_torque(row, k) = axis_torques_[k];
    }
    r.loop_drift_m[row] = s.loop_drift_m;
    r.energy_j[row] = s.kinetic_energy + s.potential_energy;
  }

  const Model& model_;
  const SimulationOptions& options_;
  CommandInterpolator command_;
  const int n_, axes_;
  BulletPlatform platform_;
  std::vector<PidGains> gains_;
  PidGains axis_gains_;
  std::vector<PidState> pid_;
  std::vector<ActuatorDriveState> drive_;
  std::vector<PidState> axis_pid_;
  std::vector<double> axis_limit_;
  bool implicit_ = false;
  Eigen::MatrixXd implicit_scaling_;  // M_q (M_q + dt Kd)^-1, implicit feedback only

  Pose commanded_pose_ = Pose::Zero();
  VecN q_cmd_, qd_cmd_, qdd_cmd_, ff_arm_, ff_, command_out_, efforts_;
  std::vector<DeliveredEffort> delivered_;
  std::vector<double> axis_torques_;
  std::string failure_;
};

}  // namespace

PidGains paper001Gains() {
  PidGains g;
  g.kp = 500.0;
  g.ki = 0.1;
  g.kd = 50.0;
  return g;
}

// From the inverse dynamics itself: a platform acceleration a = J^-1 e_i
// moves actuator i alone at unit acceleration.
Eigen::MatrixXd actuatorInertiaAtHome(const Model& model) {
  const int n = model.legCount();
  Eigen::MatrixXd inertia = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  const JacobianReport jac = analyzeJacobian(model, model.home);
  const std::vector<int> free = model.freeCoordinateIndices();
  const Eigen::MatrixXd& Jd = jac.dof_jacobian;  // n x dof
  if (Jd.rows() != n || Jd.cols() != static_cast<int>(free.size())) return inertia;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Jd);
  if (!lu.isInvertible()) return inertia;
  InverseDynamicsOptions no_gravity;
  no_gravity.gravity = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd free_acc = lu.solve(Eigen::VectorXd::Unit(n, i));
    Vec6 pose_acc = Vec6::Zero();
    for (std::size_t c = 0; c < free.size(); ++c) pose_acc[free[c]] = free_acc[c];
    const PlatformMotion motion = platformMotionFromPoseRates(model.home, Vec6::Zero(), pose_acc);
    const InverseDynamicsResult id = inverseDynamics(model, motion, {}, no_gravity);
    if (id.valid) inertia.col(i) = id.actuator_efforts;
  }
  return inertia;
}

double controllerToMechanism(const Model& model) {
  return commandsMotorTorque(model) ? model.lift_drive->gear_ratio * model.lift_drive->efficiency : 1.0;
}

// tau = f - dt Kd qdd with qdd = M^-1 tau gives tau = M (M + dt Kd)^-1 f.
Eigen::MatrixXd implicitFeedbackScaling(const Eigen::MatrixXd& inertia, const Eigen::VectorXd& kd, double dt,
                                        FeedbackDiscretisation choice) {
  if (choice == FeedbackDiscretisation::Explicit || !inertia.allFinite()) return {};
  bool needed = false;
  for (Eigen::Index i = 0; i < kd.size(); ++i) needed = needed || kd[i] * dt > 0.5 * std::abs(inertia(i, i));
  if (choice == FeedbackDiscretisation::Auto && !needed) return {};
  Eigen::MatrixXd damped = inertia;
  damped.diagonal() += dt * kd;
  const Eigen::MatrixXd scaling = inertia * damped.inverse();
  return scaling.allFinite() ? scaling : Eigen::MatrixXd();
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

// Organ platform (rss6): the paper 001 gains exactly, the reference its
// experiments used. Hexapod and lift: the closed loop of each actuator on its
// effective inertia at home placed at 15 Hz (hexapod) or 10 Hz (lift) with
// zeta = 0.9; for the lift, whose controller commands motor torque, the arm
// gains are divided by k_p eta (arm torque = k_p eta T_s).
std::vector<PidGains> defaultGains(const Model& model) {
  const int n = model.legCount();
  if (model.family == Family::Rss6) return std::vector<PidGains>(n, paper001Gains());
  const double hz = model.family == Family::Hexapod ? kHexapodNaturalHz : kLiftNaturalHz;
  const Eigen::VectorXd inertia = actuatorInertiaAtHome(model).diagonal();
  const double to_controller = 1.0 / controllerToMechanism(model);
  std::vector<PidGains> gains(n);
  for (int i = 0; i < n; ++i) {
    // Fall back to the mean of the others (or the paper's gains) if the
    // model cannot be inverted at home; a consistent model never does this.
    double m = inertia[i];
    if (!(std::isfinite(m) && m > 0.0)) return std::vector<PidGains>(n, paper001Gains());
    PidGains g = gainsForInertia(m, hz, kZeta);
    g.kp *= to_controller;
    g.ki *= to_controller;
    g.kd *= to_controller;
    gains[i] = g;
  }
  return gains;
}

// One set for every serial axis, placed at 10 Hz, zeta 0.9 on the largest
// effective axis inertia (the axis with the platform at rest, from the serial
// inverse dynamics, reflected motor and gear inertia included); lighter axes
// then sit higher and better damped.
PidGains defaultAxisGains(const Model& model) {
  const int axes = static_cast<int>(model.serial_axes.size());
  double largest = 0.0;
  InverseDynamicsOptions no_gravity;
  no_gravity.gravity = Vec3::Zero();
  for (int k = 0; k < axes; ++k) {
    SerialAxesMotion motion;
    motion.angle.assign(axes, 0.0);
    motion.velocity.assign(axes, 0.0);
    motion.acceleration.assign(axes, 0.0);
    motion.acceleration[k] = 1.0;
    PlatformMotion platform;
    platform.pose = model.home;
    const InverseDynamicsResult id = inverseDynamics(model, platform, motion, no_gravity);
    if (id.valid && k < static_cast<int>(id.axes.size()))
      largest = std::max(largest, std::abs(id.axes[k].joint_torque));
  }
  if (!(largest > 0.0)) return paper001Gains();
  return gainsForInertia(largest, kAxisNaturalHz, kZeta);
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
