#include "engine/simulation/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/core/error.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string formatted(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// Entry i of a per-actuator vector that may be empty (= zeros).
double entry(const VecN& v, int i) {
  return v.size() > i ? v[i] : 0.0;
}
double entry(const std::vector<double>& v, int k) {
  return static_cast<int>(v.size()) > k ? v[k] : 0.0;
}

// Whether actuator i runs open loop this step (a relay experiment).
bool openLoop(const LoopReference& r, int i) {
  return r.open_loop_command.size() > i && !std::isnan(r.open_loop_command[i]);
}

std::vector<PidGains> resolvedGains(const Model& model, const std::vector<PidGains>& gains) {
  if (gains.empty()) return defaultGains(model);
  if (gains.size() != 1 && static_cast<int>(gains.size()) != model.legCount())
    throw InputError("controller: " + std::to_string(gains.size()) + " gain sets for " +
                     std::to_string(model.legCount()) + " actuators (give one per actuator, or one for all)");
  return gains;
}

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

// Closed-loop targets per family (see defaultGains).
constexpr double kHexapodNaturalHz = 15.0, kLiftNaturalHz = 10.0, kAxisNaturalHz = 10.0, kZeta = 0.9;

}  // namespace

const char* feedbackDiscretisationName(FeedbackDiscretisation d) {
  switch (d) {
    case FeedbackDiscretisation::Auto:
      return "auto";
    case FeedbackDiscretisation::Explicit:
      return "explicit";
    case FeedbackDiscretisation::StablePd:
      return "stable_pd";
  }
  return "unknown";
}

std::optional<FeedbackDiscretisation> feedbackDiscretisationFromName(const std::string& name) {
  for (FeedbackDiscretisation d :
       {FeedbackDiscretisation::Auto, FeedbackDiscretisation::Explicit, FeedbackDiscretisation::StablePd})
    if (name == feedbackDiscretisationName(d)) return d;
  return std::nullopt;
}

bool usesStablePd(const Model& model, const std::vector<PidGains>& gains, double dt, FeedbackDiscretisation choice) {
  if (choice != FeedbackDiscretisation::Auto) return choice == FeedbackDiscretisation::StablePd;
  const Eigen::MatrixXd inertia = actuatorInertiaAtHome(model);
  if (!inertia.allFinite()) return false;
  const double g = controllerToMechanism(model);
  for (int i = 0; i < model.legCount(); ++i) {
    const PidGains& k = gains.size() == 1 ? gains[0] : gains[i];
    if (g * k.kd * dt > 0.5 * std::abs(inertia(i, i))) return true;
  }
  return false;
}

ClosedLoop::ClosedLoop(const Model& model, const LoopSettings& settings, const Pose& pose, const Twist& twist)
    : model_(model),
      settings_(settings),
      dt_(settings.physics.step_s),
      n_(model.legCount()),
      axes_(static_cast<int>(model.serial_axes.size())),
      to_mechanism_(controllerToMechanism(model)),
      gains_(resolvedGains(model, settings.control.gains)),
      platform_(model, pose, settings.physics, {}, twist),
      pid_(n_),
      drive_(n_),
      axis_pid_(axes_) {
  if (!(dt_ > 0.0)) throw InputError("controller: step_s must be > 0 (got " + std::to_string(dt_) + ")");
  axis_gains_ = settings.control.axis_gains;
  if (axis_gains_.kp == 0.0 && axis_gains_.ki == 0.0 && axis_gains_.kd == 0.0) axis_gains_ = defaultAxisGains(model);
  for (const SerialAxis& a : model.serial_axes)
    axis_limit_.push_back(a.max_torque > 0.0 ? a.max_torque * a.gear_ratio : kInf);
  stable_pd_ = settings.actuated && usesStablePd(model, gains_, dt_, settings.control.discretisation);
  state_ = platform_.state();
  output_.feedforward = output_.command = output_.effort = output_.predicted_acceleration = VecN::Zero(n_);
  output_.delivered.assign(n_, DeliveredEffort{});
  output_.axis_torque.assign(axes_, 0.0);
  plant_efforts_ = VecN::Zero(n_);
}

void ClosedLoop::step(double t, const LoopReference& reference) {
  controlActuators(t, reference);
  controlAxes(reference);
  platform_.step(plant_efforts_, output_.axis_torque);
  state_ = platform_.state();
}

void ClosedLoop::controlActuators(double t, const LoopReference& r) {
  output_.any_saturated = false;
  output_.predicted_acceleration.setZero(n_);
  if (!settings_.actuated) {
    output_.feedforward.setZero(n_);
    output_.command.setZero(n_);
    output_.effort.setZero(n_);
    for (int i = 0; i < n_; ++i) {
      const double rate = state_.actuator_velocities[i];
      output_.delivered[i] = DeliveredEffort{};
      output_.delivered[i].motor_speed = commandsMotorTorque(model_) ? model_.lift_drive->gear_ratio * rate : rate;
      plant_efforts_[i] = entry(r.external_effort, i) + entry(r.disturbance_effort, i);
    }
    return;
  }
  for (int i = 0; i < n_; ++i) {
    const double effort = entry(r.feedforward_effort, i);
    output_.feedforward[i] =
        (effort != 0.0 ? commandForEffort(model_, i, effort, state_.actuator_velocities[i], t, drive_[i]) : 0.0) +
        entry(r.feedforward_command, i);
  }
  if (stable_pd_)
    controlStablePd(t, r);
  else
    controlExplicit(t, r);
}

void ClosedLoop::controlExplicit(double t, const LoopReference& r) {
  VecN command(n_);
  for (int i = 0; i < n_; ++i) {
    if (openLoop(r, i)) {
      command[i] = r.open_loop_command[i];
      continue;
    }
    const double rate = state_.actuator_velocities[i];
    const double error = entry(r.position, i) - state_.actuator_positions[i];
    const double error_rate = entry(r.velocity, i) - rate;
    const CommandRange range = commandRange(model_, i, rate);
    command[i] =
        pidUpdateWithRate(gainsOf(i), pid_[i], error, error_rate, dt_, output_.feedforward[i], range.min, range.max)
            .unsaturated;
  }
  deliver(t, r, command);
}

// (M + C) qdd = g base - f + e_known - tau0 + M qdd0, where the command is
// u = base - (C / g) qdd, tau0 the inverse dynamics of the measured state at
// zero platform acceleration and qdd0 the actuator accelerations of that
// motion (closed_loop.hpp has the derivation's starting point).
void ClosedLoop::controlStablePd(double t, const LoopReference& r) {
  const PlatformPhysicsState& s = state_;
  Eigen::MatrixXd inertia = actuatorInertia(model_, s.pose);
  if (!inertia.allFinite()) inertia = actuatorInertiaAtHome(model_);
  PlatformMotion coasting;
  coasting.pose = s.pose;
  coasting.twist = s.twist;
  SerialAxesMotion axes;
  axes.angle = s.axis_angles;
  axes.velocity = s.axis_velocities;
  axes.acceleration.assign(s.axis_angles.size(), 0.0);
  InverseDynamicsOptions gravity;
  gravity.gravity = settings_.physics.gravity;
  const InverseDynamicsResult id = inverseDynamics(model_, coasting, axes, gravity);
  VecN q, qd, coasting_acceleration;
  const bool known_motion = actuatorMotion(model_, s.pose, s.twist, Twist::Zero(), q, qd, coasting_acceleration);
  const bool model_valid = id.valid && known_motion && inertia.allFinite();

  VecN base(n_), implicit_damping = VecN::Zero(n_), rhs(n_);
  std::vector<double> error(n_), step_rate_error(n_);
  for (int i = 0; i < n_; ++i) {
    const double rate = s.actuator_velocities[i];
    const double friction = to_mechanism_ * commandForEffort(model_, i, 0.0, rate, t, drive_[i]);
    if (openLoop(r, i)) {
      base[i] = r.open_loop_command[i];
    } else {
      error[i] = entry(r.position, i) - s.actuator_positions[i];
      // The reference's rate at mid-step: Bullet's semi-implicit integrator
      // carries the position over the step with the end-of-step rate, which
      // is therefore the step's mean rate, not the rate at its end (tried:
      // qd_ref + dt qdd_ref leaves a tracking error of about dt (Kd / Kp)
      // qdd_ref that no gain removes).
      step_rate_error[i] = entry(r.velocity, i) + 0.5 * dt_ * entry(r.acceleration, i) - rate;
      const StablePdTerms terms = stablePdTerms(gainsOf(i), pid_[i], error[i], step_rate_error[i], dt_);
      base[i] = output_.feedforward[i] + terms.base;
      implicit_damping[i] = to_mechanism_ * terms.acceleration_gain;
    }
    rhs[i] = to_mechanism_ * base[i] - friction + entry(r.external_effort, i);
  }
  VecN acceleration = VecN::Zero(n_);
  if (model_valid) {
    rhs += inertia * coasting_acceleration - id.actuator_efforts;
    Eigen::MatrixXd damped = inertia;
    damped.diagonal() += implicit_damping;
    acceleration = damped.partialPivLu().solve(rhs);
    if (!acceleration.allFinite()) acceleration.setZero();
  }
  VecN command(n_);
  for (int i = 0; i < n_; ++i) command[i] = base[i] - implicit_damping[i] / to_mechanism_ * acceleration[i];
  output_.predicted_acceleration = acceleration;
  deliver(t, r, command);
  for (int i = 0; i < n_; ++i) {
    if (openLoop(r, i)) continue;
    const DeliveredEffort& d = output_.delivered[i];
    const double ki_error = gainsOf(i).ki * error[i];
    const bool deeper =
        d.saturated && ((d.command > d.limited && ki_error > 0.0) || (d.command < d.limited && ki_error < 0.0));
    stablePdCommit(gainsOf(i), pid_[i], error[i], step_rate_error[i], acceleration[i], dt_, deeper);
  }
}

void ClosedLoop::deliver(double t, const LoopReference& r, const VecN& command) {
  output_.command = command;
  for (int i = 0; i < n_; ++i) {
    output_.delivered[i] = deliverEffort(model_, i, command[i], state_.actuator_velocities[i], t, drive_[i]);
    output_.effort[i] = output_.delivered[i].delivered;
    output_.any_saturated = output_.any_saturated || output_.delivered[i].saturated;
    plant_efforts_[i] = output_.effort[i] + entry(r.external_effort, i) + entry(r.disturbance_effort, i);
  }
}

void ClosedLoop::controlAxes(const LoopReference& r) {
  for (int k = 0; k < axes_; ++k) {
    if (!settings_.actuated) {
      output_.axis_torque[k] = 0.0;
      continue;
    }
    const double angle = entry(state_.axis_angles, k);
    const double rate = entry(state_.axis_velocities, k);
    output_.axis_torque[k] = pidUpdateWithRate(axis_gains_, axis_pid_[k], entry(r.axis_angle, k) - angle, -rate, dt_,
                                               entry(r.axis_feedforward, k), -axis_limit_[k], axis_limit_[k])
                                 .output;
  }
}

std::optional<LoopStop> loopStop(const PlatformPhysicsState& s, double t, double loop_drift_tolerance_m,
                                 const std::atomic<bool>* cancel) {
  const bool finite = s.finite && std::isfinite(s.loop_drift_m) && s.actuator_positions.allFinite() &&
                      s.actuator_velocities.allFinite() && s.pose.allFinite();
  if (!finite) return LoopStop{false, formatted("non-finite mechanism state at t = %.4f s", t)};
  if (s.loop_drift_m > loop_drift_tolerance_m)
    return LoopStop{false, formatted("loop drift %.4g mm above %.4g mm at t = %.4f s", 1e3 * s.loop_drift_m,
                                     1e3 * loop_drift_tolerance_m, t)};
  if (cancel && cancel->load(std::memory_order_relaxed)) return LoopStop{true, formatted("cancelled at t = %.4f s", t)};
  return std::nullopt;
}

// From the inverse dynamics itself: a platform acceleration a = J^-1 e_i
// moves actuator i alone at unit acceleration.
Eigen::MatrixXd actuatorInertia(const Model& model, const Pose& pose) {
  const int n = model.legCount();
  Eigen::MatrixXd inertia = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  const JacobianReport jac = analyzeJacobian(model, pose);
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
    const PlatformMotion motion = platformMotionFromPoseRates(pose, Vec6::Zero(), pose_acc);
    const InverseDynamicsResult id = inverseDynamics(model, motion, {}, no_gravity);
    if (id.valid) inertia.col(i) = id.actuator_efforts;
  }
  return inertia;
}

double controllerToMechanism(const Model& model) {
  return commandsMotorTorque(model) ? model.lift_drive->gear_ratio * model.lift_drive->efficiency : 1.0;
}

PidGains paper001Gains() {
  PidGains g;
  g.kp = 500.0;
  g.ki = 0.1;
  g.kd = 50.0;
  return g;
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
    // Fall back to the paper's gains if the model cannot be inverted at home;
    // a consistent model never does this.
    const double m = inertia[i];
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

}  // namespace stewart
