#include "engine/simulation/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Most projected Gauss-Seidel sweeps of the friction problem per step (it
// converges in a few where the joints are weakly coupled).
constexpr int kFrictionSweeps = 100;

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

// What an electric cylinder in torque mode delivers for a force command: the
// current i = F L / (2 pi eta k_t), through its current and speed limits
// (engine/control/servo_drive.hpp).
DeliveredEffort cylinderEffort(const ElectricCylinderParams& cylinder, double force_command, double rate) {
  const double current = force_command * cylinder.lead_m /
                         (2.0 * std::numbers::pi * cylinder.efficiency * cylinder.torque_constant_nm_per_a);
  const CylinderOutput out = electricCylinderForce(cylinder, current, rate);
  DeliveredEffort d;
  d.command = force_command;
  d.limited = out.force_n;
  d.delivered = out.force_n;
  d.motor_speed = out.motor_speed_rad_s;
  d.motor_torque = out.motor_torque_nm;
  d.power = out.motor_torque_nm * out.motor_speed_rad_s;
  d.saturated = out.saturated || out.speed_limited;
  return d;
}

// The physics of the plant: a geared servo's reflected rotor inertia (about
// 5 kg at each organ crank tip against a 0.35 kg platform) needs the
// constraint solver converged far tighter than the default early exit: with
// it the chain drifts apart by millimetres within a second (measured); with
// at least 500 iterations and a residual of 1e-7 it holds to 1e-10 m.
BulletSettings plantPhysics(const LoopSettings& settings) {
  BulletSettings physics = settings.physics;
  if (settings.plant.servo && hobbyServoReflectedInertia(*settings.plant.servo) > 0.0) {
    physics.solver_iterations = std::max(physics.solver_iterations, 500);
    physics.residual_velocity = std::min(physics.residual_velocity, 1e-7);
  }
  return physics;
}

ActuatorDynamics jointDynamics(const Model& model, const PlatformPhysicsState& s, const Vec3& gravity);

// The actuator-space dynamics of `model` at the mechanism's state s, the
// serial axes locked (held by their controllers): the actuators' block of
// jointDynamics, M(q) qdd = tau - bias.
ActuatorDynamics actuatorDynamics(const Model& model, const PlatformPhysicsState& s, const Vec3& gravity) {
  ActuatorDynamics d = jointDynamics(model, s, gravity);
  if (!d.valid) return d;
  const int n = model.legCount();
  d.inertia = Eigen::MatrixXd(d.inertia.topLeftCorner(n, n));
  d.bias = VecN(d.bias.head(n));
  return d;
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

ClosedLoop::ClosedLoop(const Model& model, const LoopSettings& settings, const Pose& pose, const Twist& twist,
                       const std::vector<double>& axis_angles)
    : model_(model),
      settings_(settings),
      plant_model_(plantModel(model, settings.plant)),
      dt_(settings.physics.step_s),
      n_(model.legCount()),
      axes_(static_cast<int>(model.serial_axes.size())),
      to_mechanism_(controllerToMechanism(model)),
      gains_(resolvedGains(model, settings.control.gains)),
      platform_(plant_model_, pose, plantPhysics(settings), axis_angles, twist),
      pid_(n_),
      drive_(n_),
      axis_pid_(axes_) {
  if (!(dt_ > 0.0)) throw InputError("controller: step_s must be > 0 (got " + std::to_string(dt_) + ")");
  axis_gains_ = settings.control.axis_gains;
  if (axis_gains_.kp == 0.0 && axis_gains_.ki == 0.0 && axis_gains_.kd == 0.0) axis_gains_ = defaultAxisGains(model);
  for (const SerialAxis& a : model.serial_axes)
    axis_limit_.push_back(a.max_torque > 0.0 ? a.max_torque * a.gear_ratio : kInf);
  stable_pd_ = settings.actuated && usesStablePd(model, gains_, dt_, settings.control.discretisation);
  validatePlant(model, settings.plant, dt_, settings.control.servo_loop.has_value());
  if (settings.control.servo_loop && !settings.plant.servo)
    throw InputError("control.servo_loop: an outer loop over hobby servos needs a hobby-servo plant (plant.servo)");
  if (settings.plant.servo) {
    VecN home;
    if (!actuatorCoordinates(model, model.home, home))
      throw InputError("plant.servo: the cranks' home angles cannot be computed (home is not reachable)");
    for (int i = 0; i < n_; ++i) {
      servo_params_.push_back(*settings.plant.servo);
      servo_params_.back().neutral_angle_rad = home[i];
    }
    servo_.assign(n_, HobbyServoState{});
    stable_pd_ = false;
  }
  state_ = platform_.state();
  measured_position_ = state_.actuator_positions;
  measured_velocity_ = state_.actuator_velocities;
  gap_ = gap_rate_ = VecN::Zero(n_);
  noise_.seed(settings.plant.seed);
  pipeline_.assign(static_cast<std::size_t>(std::lround(settings.plant.delay_s / dt_)), VecN());
  output_.feedforward = output_.command = output_.effort = output_.predicted_acceleration = VecN::Zero(n_);
  output_.delivered.assign(n_, DeliveredEffort{});
  output_.axis_torque.assign(axes_, 0.0);
  plant_efforts_ = VecN::Zero(n_);
}

void ClosedLoop::step(double t, const LoopReference& reference) {
  sense();
  controlActuators(t, reference);
  controlAxes(reference);
  addJointEfforts();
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
  if (!servo_.empty()) {  // the servos close the inner loops: no feed-forward or effort feedback of ours
    controlServos(t, r);
    return;
  }
  for (int i = 0; i < n_; ++i) {
    const double effort = entry(r.feedforward_effort, i);
    output_.feedforward[i] =
        (effort != 0.0 ? commandForEffort(model_, i, effort, measured_velocity_[i], t, drive_[i]) : 0.0) +
        entry(r.feedforward_command, i);
  }
  if (stable_pd_)
    controlStablePd(t, r);
  else
    controlExplicit(t, r);
}

// The hobby-servo plant (plant.hpp): each servo gets the pulse of its
// setpoint (the commanded angle, or the outer loop's output; a relay's
// open-loop command is taken as a pulse) and closes its own loop on the
// crank angle; its torque reaches the crank through the play, if any. No
// feed-forward of ours.
void ClosedLoop::controlServos(double t, const LoopReference& r) {
  VecN pulses(n_);
  for (int i = 0; i < n_; ++i)
    pulses[i] = openLoop(r, i) ? r.open_loop_command[i] : pulseForAngle(servo_params_[i], servoSetpoint(r, i)).value;
  output_.feedforward.setZero(n_);
  output_.command = pulses;
  VecN delayed_pulses;
  const VecN& acting = pipeline_.empty() ? pulses : (delayed_pulses = delayed(pulses));
  for (int i = 0; i < n_; ++i) {
    const HobbyServoParams& params = servo_params_[i];
    const double rate = state_.actuator_velocities[i];
    const HobbyServoOutput servo = hobbyServoStep(params, servo_[i], t, acting[i], state_.actuator_positions[i], rate);
    DeliveredEffort& d = output_.delivered[i];
    d = DeliveredEffort{};
    d.command = servo.held_pulse_us;
    d.limited = servo.torque_nm;
    d.delivered = drivesThroughPlay(i, servo.torque_nm) ? servo.torque_nm : 0.0;
    d.motor_speed = params.gear_ratio * rate;
    d.motor_torque = servo.torque_nm / params.gear_ratio;
    d.power = servo.torque_nm * rate;
    d.saturated = servo.saturated;
    output_.effort[i] = d.delivered;
    output_.any_saturated = output_.any_saturated || d.saturated;
    plant_efforts_[i] = d.delivered + entry(r.external_effort, i) + entry(r.disturbance_effort, i);
  }
}

// The angle crank i's servo is sent: the reference, or the cascaded outer
// loop's output (ControllerSettings::servo_loop) on the measured crank.
double ClosedLoop::servoSetpoint(const LoopReference& r, int i) {
  const double reference = entry(r.position, i);
  if (!settings_.control.servo_loop) return reference;
  const HobbyServoParams& params = servo_params_[i];
  const double a = angleForPulse(params, params.pulse_min_us).value;
  const double b = angleForPulse(params, params.pulse_max_us).value;
  const double error = reference - measured_position_[i];
  const double error_rate = entry(r.velocity, i) - measured_velocity_[i];
  return pidUpdateWithRate(*settings_.control.servo_loop, pid_[i], error, error_rate, dt_, reference, std::min(a, b),
                           std::max(a, b))
      .output;
}

void ClosedLoop::controlExplicit(double t, const LoopReference& r) {
  VecN command(n_);
  for (int i = 0; i < n_; ++i) {
    if (openLoop(r, i)) {
      command[i] = r.open_loop_command[i];
      continue;
    }
    const double rate = measured_velocity_[i];
    const double error = entry(r.position, i) - measured_position_[i];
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
  const ActuatorDynamics model = actuatorDynamics(model_, state_, settings_.physics.gravity);
  VecN base(n_), implicit_damping = VecN::Zero(n_), rhs(n_);
  std::vector<double> error(n_), step_rate_error(n_);
  for (int i = 0; i < n_; ++i) {
    const double rate = measured_velocity_[i];
    const double friction = to_mechanism_ * commandForEffort(model_, i, 0.0, rate, t, drive_[i]);
    if (openLoop(r, i)) {
      base[i] = r.open_loop_command[i];
    } else {
      error[i] = entry(r.position, i) - measured_position_[i];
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
  if (model.valid) {
    rhs -= model.bias;
    Eigen::MatrixXd damped = model.inertia;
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

// The command through the plant's delay, dead band and play to the drive,
// then the drive's limits (actuator_model.hpp).
void ClosedLoop::deliver(double t, const LoopReference& r, const VecN& command) {
  output_.command = command;
  const double dead_band = settings_.plant.dead_band;
  VecN delayed_command;
  const VecN& acting = pipeline_.empty() ? command : (delayed_command = delayed(command));
  for (int i = 0; i < n_; ++i) {
    const double rate = state_.actuator_velocities[i];
    const double c = acting[i];
    const double past_dead_band = std::abs(c) <= dead_band ? 0.0 : c - std::copysign(dead_band, c);
    DeliveredEffort& d = output_.delivered[i];
    if (drivesThroughPlay(i, past_dead_band)) {
      d = settings_.plant.cylinder ? cylinderEffort(*settings_.plant.cylinder, past_dead_band, rate)
                                   : deliverEffort(plant_model_, i, past_dead_band, rate, t, drive_[i]);
    } else {
      d = DeliveredEffort{};  // the drive side is crossing the play: nothing reaches the joint
      d.command = past_dead_band;
    }
    output_.effort[i] = d.delivered;
    output_.any_saturated = output_.any_saturated || d.saturated;
    plant_efforts_[i] = d.delivered + entry(r.external_effort, i) + entry(r.disturbance_effort, i);
  }
}

// The plant's joint friction on top of every other effort, and the drive's
// moving mass (plant.hpp): with the rotors' reflected mass m_r on each leg,
// (M + m_r I) a = efforts - bias, and Bullet, whose legs do not carry m_r,
// gets efforts - m_r a.
void ClosedLoop::addJointEfforts() {
  const Plant& plant = settings_.plant;
  if (plant.viscous_friction > 0.0) plant_efforts_ -= plant.viscous_friction * state_.actuator_velocities;
  const double reflected = plant.cylinder ? cylinderReflectedMass(*plant.cylinder) : 0.0;
  if (plant.coulomb_friction == 0.0 && reflected == 0.0) return;
  ActuatorDynamics plant_dynamics = jointDynamics(plant_model_, state_, settings_.physics.gravity);
  if (plant_dynamics.valid) plant_dynamics.inertia.diagonal().head(n_).array() += reflected;
  if (plant.coulomb_friction > 0.0) plant_efforts_ += coulombFriction(plant_efforts_, plant_dynamics);
  if (reflected > 0.0 && plant_dynamics.valid) {
    const VecN acceleration =
        plant_dynamics.inertia.partialPivLu().solve(jointEfforts(plant_efforts_, plant_dynamics) - plant_dynamics.bias);
    if (acceleration.allFinite()) plant_efforts_ -= reflected * acceleration.head(n_);
  }
}

// Actuator efforts followed by the serial axes' torques of this step.
VecN ClosedLoop::jointEfforts(const VecN& efforts, const ActuatorDynamics& dynamics) const {
  const int a = static_cast<int>(dynamics.inertia.rows()) - n_;
  VecN joint(n_ + a);
  joint.head(n_) = efforts;
  for (int k = 0; k < a; ++k) joint[n_ + k] = entry(output_.axis_torque, k);
  return joint;
}

namespace {

// The joint-space dynamics of `model` at the mechanism's state s, actuators
// first, then the serial axes (free; actuatorDynamics takes the actuators'
// block, which is the dynamics with the axes locked):
// M [qdd; add] = [efforts; axis torques] - bias. Column i: the inverse
// dynamics at rest at this pose of a unit acceleration of joint i alone.
// The friction needs the axes free: with them locked, the hexapod's leg
// rates one step on were mispredicted by 20-100 % and stuck legs went into
// a growing oscillation with the turntable's controller (measured).
ActuatorDynamics jointDynamics(const Model& model, const PlatformPhysicsState& s, const Vec3& gravity) {
  const int n = model.legCount(), a = static_cast<int>(s.axis_angles.size());
  ActuatorDynamics d;
  d.inertia = Eigen::MatrixXd::Zero(n + a, n + a);
  const JacobianReport jac = analyzeJacobian(model, s.pose);
  const std::vector<int> free = model.freeCoordinateIndices();
  const Eigen::MatrixXd& Jd = jac.dof_jacobian;
  if (Jd.rows() != n || Jd.cols() != static_cast<int>(free.size())) return d;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Jd);
  if (!lu.isInvertible()) return d;
  InverseDynamicsOptions no_gravity;
  no_gravity.gravity = Vec3::Zero();
  auto column = [&](const InverseDynamicsResult& id, int c) {
    if (!id.valid || static_cast<int>(id.axes.size()) != a) return false;
    d.inertia.col(c).head(n) = id.actuator_efforts;
    for (int k = 0; k < a; ++k) d.inertia(n + k, c) = id.axes[k].joint_torque;
    return true;
  };
  SerialAxesMotion axes;
  axes.angle = s.axis_angles;
  axes.velocity.assign(a, 0.0);
  for (int c = 0; c < n + a; ++c) {
    Vec6 pose_acc = Vec6::Zero();
    axes.acceleration.assign(a, 0.0);
    if (c < n) {
      const Eigen::VectorXd free_acc = lu.solve(Eigen::VectorXd::Unit(n, c));
      for (std::size_t f = 0; f < free.size(); ++f) pose_acc[free[f]] = free_acc[f];
    } else {
      axes.acceleration[c - n] = 1.0;
    }
    if (!column(inverseDynamics(model, platformMotionFromPoseRates(s.pose, Vec6::Zero(), pose_acc), axes, no_gravity),
                c))
      return d;
  }
  PlatformMotion coasting;
  coasting.pose = s.pose;
  coasting.twist = s.twist;
  axes.velocity = s.axis_velocities;
  axes.acceleration.assign(a, 0.0);
  InverseDynamicsOptions options;
  options.gravity = gravity;
  const InverseDynamicsResult id = inverseDynamics(model, coasting, axes, options);
  VecN q, qd, coasting_acceleration;
  if (!id.valid || static_cast<int>(id.axes.size()) != a ||
      !actuatorMotion(model, s.pose, s.twist, Twist::Zero(), q, qd, coasting_acceleration))
    return d;
  VecN at_rest(n + a), coasting_joints = VecN::Zero(n + a);
  at_rest.head(n) = id.actuator_efforts;
  for (int k = 0; k < a; ++k) at_rest[n + k] = id.axes[k].joint_torque;
  coasting_joints.head(n) = coasting_acceleration;
  d.bias = at_rest - d.inertia * coasting_joints;
  d.valid = d.inertia.allFinite() && d.bias.allFinite();
  return d;
}

}  // namespace

// Coulomb friction at the actuator joints for the efforts `efforts`, as a
// box-constrained complementarity problem in actuator space on the plant's
// dynamics (the friction of rigid-body solvers, e.g. Stewart and Trinkle
// 1996, reduced to the joints): with v = qd + dt M^-1 (efforts - bias + f)
// the end-of-step rates, each joint either sticks (v_i = 0, |f_i| <= Fc)
// or slips against its motion (f_i = -Fc sgn v_i). Projected Gauss-Seidel on
// the 6 x 6 problem, warm-started from the last step; Bullet's semi-implicit
// step then produces that v up to the agreement of the inverse dynamics with
// Bullet. (A Bullet joint motor held at zero speed was tried: with every
// joint stuck the chain is a rigid truss of redundant constraints, and the
// sequential-impulse solver needs about 1000 iterations to hold it.)
VecN ClosedLoop::coulombFriction(const VecN& efforts, const ActuatorDynamics& plant) {
  const double bound = settings_.plant.coulomb_friction;
  VecN& f = friction_;
  if (f.size() != n_) f = VecN::Zero(n_);
  if (!plant.valid) {
    // No model to predict with: kinetic friction against the present motion.
    for (int i = 0; i < n_; ++i)
      f[i] = -bound * ((state_.actuator_velocities[i] > 0.0) - (state_.actuator_velocities[i] < 0.0));
    return f;
  }
  // End-of-step joint rates per unit effort, and without friction.
  const Eigen::MatrixXd joint_mobility = dt_ * plant.inertia.inverse();
  const Eigen::MatrixXd mobility = joint_mobility.topLeftCorner(n_, n_);
  const VecN free_rate =
      state_.actuator_velocities + (joint_mobility * (jointEfforts(efforts, plant) - plant.bias)).head(n_);
  f = f.cwiseMax(-bound).cwiseMin(bound);
  for (int sweep = 0; sweep < kFrictionSweeps; ++sweep) {
    double change = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double rate = free_rate[i] + mobility.row(i).dot(f);
      const double next = std::clamp(f[i] - rate / mobility(i, i), -bound, bound);
      change = std::max(change, std::abs(next - f[i]));
      f[i] = next;
    }
    if (change <= 1e-12 * bound) break;
  }
  return f;
}

// The command that reaches the drive this step: the one given delay_s ago
// (the pipeline starts full of the first command: the machine held its pose
// before the run).
VecN ClosedLoop::delayed(const VecN& command) {
  if (!pipeline_filled_) {
    for (VecN& slot : pipeline_) slot = command;
    pipeline_filled_ = true;
  }
  VecN oldest = std::move(pipeline_[pipeline_next_]);
  pipeline_[pipeline_next_] = command;
  pipeline_next_ = (pipeline_next_ + 1) % pipeline_.size();
  return oldest;
}

// Moves the drive side of actuator i's play for a command and says whether
// it bears on the joint: with the command's sign it presses one flank;
// otherwise it travels towards that flank at the crossing speed (or, with no
// command, stays where the joint leaves it, dragged along at the flanks).
bool ClosedLoop::drivesThroughPlay(int i, double command) {
  const double half = 0.5 * settings_.plant.backlash;
  if (half == 0.0) return true;
  const double rate = state_.actuator_velocities[i];
  const double side = (command > 0.0) - (command < 0.0);
  double& gap = gap_[i];
  const double before = gap;
  bool bears = false;
  if (side != 0.0 && gap * side >= half * (1.0 - 1e-12)) {
    gap = side * half;
    bears = true;
  } else {
    const double drive_rate = side * playCrossingSpeed(plant_model_, i);
    gap = std::clamp(gap + (drive_rate - rate) * dt_, -half, half);
  }
  gap_rate_[i] = (gap - before) / dt_;
  return bears;
}

// What the controller measures (plant.hpp): the joint or the drive side of
// the play, quantised, with noise; the rate differenced and filtered when
// the position is not exact.
void ClosedLoop::sense() {
  const PlantSensor& sensor = settings_.plant.sensor;
  const bool at_drive = sensor.side == SensorSide::Drive;
  if (sensor.exact() && !at_drive) {  // the ideal sensor: the joint itself (no copies on this hot path)
    measured_position_ = state_.actuator_positions;
    measured_velocity_ = state_.actuator_velocities;
    return;
  }
  VecN position = state_.actuator_positions, rate = state_.actuator_velocities;
  if (at_drive) {
    position += gap_;
    rate += gap_rate_;
  }
  if (sensor.exact()) {
    measured_position_ = position;
    measured_velocity_ = rate;
    return;
  }
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < n_; ++i) {
    if (sensor.resolution > 0.0) position[i] = sensor.resolution * std::round(position[i] / sensor.resolution);
    if (sensor.noise_rms > 0.0) position[i] += sensor.noise_rms * gauss(noise_);
  }
  if (!sensed_) {
    // The drive's estimate had settled on the true rate before the run.
    sensed_ = true;
    measured_velocity_ = rate;
  } else {
    const double tau = 1.0 / (2.0 * std::numbers::pi * sensor.velocity_filter_hz);
    const double alpha = dt_ / (dt_ + tau);
    measured_velocity_ += alpha * ((position - sensed_position_) / dt_ - measured_velocity_);
  }
  sensed_position_ = position;
  measured_position_ = position;
}

void ClosedLoop::controlAxes(const LoopReference& r) {
  for (int k = 0; k < axes_; ++k) {
    if (!settings_.actuated) {
      output_.axis_torque[k] = 0.0;
      continue;
    }
    const double angle = entry(state_.axis_angles, k);
    const double rate = entry(state_.axis_velocities, k);
    output_.axis_torque[k] =
        pidUpdateWithRate(axis_gains_, axis_pid_[k], entry(r.axis_angle, k) - angle, entry(r.axis_velocity, k) - rate,
                          dt_, entry(r.axis_feedforward, k), -axis_limit_[k], axis_limit_[k])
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
