#pragma once
// The closed-loop stepper: one control step of every actuator's controller
// (engine/control/pid.hpp) through the actuator models
// (engine/control/actuator_model.hpp) on the Bullet mechanism
// (bullet_platform.hpp), then one physics step. simulateTrajectory and every
// tuning experiment (engine/tuning/tuning.hpp) run through this one loop; they
// differ only in the reference they give it each step.
//
// Feedback discretisation (ControllerSettings::discretisation):
//
//   Explicit PID, per actuator, on the measured state at step n:
//     u = ff + Kp e + Ki int(e) + Kd e',  e = q_ref - q,  e' = qd_ref - qd
//   with the PID's limits and anti-windup. Unstable once Kd dt exceeds about
//   twice the actuator's effective inertia (the paper 001 gains on the organ
//   platform's cranks: Kd dt / M = 50 x 1e-3 / 3.3e-4 ~ 150).
//
//   Stable PD (after Tan, Liu and Turk 2011, "Stable proportional-derivative
//   controllers", IEEE CG&A 31(4)): the feedback acts on the error predicted
//   at the end of the step, as the plant's semi-implicit integrator will
//   produce it (qd+ = qd + dt qdd, q+ = q + dt qd+):
//     u = ff + Kp e+ + Ki int(e) + Kd e'+
//     e'+ = qd_ref(t + dt/2) - qd - dt qdd,   e+ = q_ref(t) - q + dt e'+
//   where qdd is the acceleration this very effort causes, solved from the
//   controller's model of the actuator-space dynamics at the measured state,
//     M(q) qdd = g u - f(qd) + e_known - b(q, qd)
//   (M: actuator-space inertia; b: gravity and velocity terms, both from the
//   inverse dynamics; f: drive friction; g: mechanism effort per unit
//   command, k_p eta for the lift's motor torque, else 1; e_known: external
//   efforts the model knows). The reference's rate is taken at mid-step
//   because the end-of-step rate of a semi-implicit step is the step's mean
//   rate. A held pose (qd = qdd = 0) has the full static stiffness Kp, and
//   the loop is stable for any gains. Limits and anti-windup (conditional
//   integration) apply after the solve.
//
//   Auto: stable PD where some actuator's g Kd dt exceeds half its inertia at
//   home, else explicit (identical results to the explicit loop for gains the
//   explicit loop handles).

#include <atomic>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "engine/control/actuator_model.hpp"
#include "engine/control/pid.hpp"
#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"
#include "engine/simulation/bullet_platform.hpp"
#include "engine/simulation/plant.hpp"

namespace stewart {

enum class FeedbackDiscretisation { Auto, Explicit, StablePd };
const char* feedbackDiscretisationName(FeedbackDiscretisation d);  // "auto", "explicit", "stable_pd"
// Parses a name of feedbackDiscretisationName; nullopt if it is none.
std::optional<FeedbackDiscretisation> feedbackDiscretisationFromName(const std::string& name);

struct ControllerSettings {
  std::vector<PidGains> gains;  // one per actuator, or one for all; empty = defaultGains(model)
  bool feedforward = true;      // add the inverse dynamics effort (through the drive model) to the PID output
  PidGains axis_gains;          // serial axes (hexapod); zero = defaultAxisGains(model)
  FeedbackDiscretisation discretisation = FeedbackDiscretisation::Auto;
  // Paper 001's cascaded position/velocity scheme on its hardware: over a
  // hobby-servo plant (Plant::servo), a PID per crank whose output is the
  // servo's position setpoint, closed on the plant's sensor:
  //   setpoint = q_ref + Kp e + Ki int(e) + Kd e',  e = q_ref - q, e' = qd_ref - qd
  // (kp in rad of setpoint per rad of error, ki in 1/s, kd in s), clamped to
  // the angles of the pulse range (anti-windup as the PID's). The servo's
  // inner loop turns the setpoint's pulse into torque. Unset: the pulse of
  // q_ref itself (the servos alone, as paper 001's rig ran).
  std::optional<PidGains> servo_loop;
};

// What the loop is asked to do in one step. Vectors have one entry per
// actuator (or serial axis); an empty vector means zeros.
struct LoopReference {
  VecN position;      // q_ref [m or rad]
  VecN velocity;      // qd_ref [m/s or rad/s]
  VecN acceleration;  // qdd_ref (used by the stable PD's one-step-ahead rate)
  // Feed-forward effort at the mechanism (N, N m: the inverse dynamics'),
  // turned into a controller-side command through the drive model at the
  // measured rate and added to the feedback.
  VecN feedforward_effort;
  // A controller-side feed-forward command added as it is (a constant static
  // load in the tuning experiments, friction not compensated).
  VecN feedforward_command;
  // Controller-side commands that replace the feedback of single actuators
  // this step (a relay experiment); NaN = under its controller. The entry's
  // feed-forward is not added.
  VecN open_loop_command;
  // Efforts at the mechanism (N along a leg, N m about a crank) applied to the
  // plant besides the actuators' own, and known to the controller's model.
  VecN external_effort;
  // Efforts at the mechanism applied to the plant that the controller's
  // model does not know (a disturbance, an unmodelled load).
  VecN disturbance_effort;
  std::vector<double> axis_angle;        // serial axes' commanded angle [rad]
  std::vector<double> axis_velocity;     // and rate [rad/s] (the D term acts on the rate error)
  std::vector<double> axis_feedforward;  // N m at the axis
};

// What the controller did in the last step.
struct LoopOutput {
  VecN feedforward;                        // controller side
  VecN command;                            // ff + feedback, before the actuator's limits
  VecN effort;                             // delivered at the mechanism
  std::vector<DeliveredEffort> delivered;  // per actuator, from the actuator model
  std::vector<double> axis_torque;         // N m at the serial axes
  VecN predicted_acceleration;             // stable PD's qdd (zero for explicit)
  bool any_saturated = false;
};

struct LoopSettings {
  BulletSettings physics;  // step_s is the control and physics step
  ControllerSettings control;
  bool actuated = true;  // false: zero efforts, controllers off (passive runs, energy checks)
  // How the simulated machine differs from the model the controller uses
  // (plant.hpp); ideal by default. The controller sees only the measured
  // positions and rates; the stable PD's model terms (inertia, gravity and
  // velocity terms) are evaluated at the mechanism's pose, whose difference
  // from the pose the measurements imply is of the order of the sensor error.
  Plant plant;
};

// Which discretisation `choice` resolves to for these gains (mechanism
// units after controllerToMechanism) and inertia at home.
bool usesStablePd(const Model& model, const std::vector<PidGains>& gains, double dt, FeedbackDiscretisation choice);

// Dynamics at a state in actuator space (or joint space: the serial axes
// after the actuators): M qdd = efforts - bias (closed_loop.cpp).
struct ActuatorDynamics {
  Eigen::MatrixXd inertia;
  VecN bias;
  bool valid = false;
};

class ClosedLoop {
 public:
  // The mechanism assembled at `pose` moving with `twist`, every controller
  // at rest. Gains as ControllerSettings (empty = defaultGains). Throws
  // InputError if the pose cannot be assembled or the gains do not match the
  // actuators.
  // Starts at `pose` moving with `twist`, the serial axes at `axis_angles`
  // (empty: 0), at rest relative to their parents.
  ClosedLoop(const Model& model, const LoopSettings& settings, const Pose& pose, const Twist& twist = Twist::Zero(),
             const std::vector<double>& axis_angles = {});

  // The mechanism's state now (before the next step): the truth, not what
  // the controller measures (measuredPosition, measuredVelocity).
  const PlatformPhysicsState& state() const { return state_; }
  // What the controller measured for the last step it controlled.
  const VecN& measuredPosition() const { return measured_position_; }
  const VecN& measuredVelocity() const { return measured_velocity_; }

  // Controls for the reference at time t (s, used by time-dependent drive
  // friction), then advances the mechanism one step.
  void step(double t, const LoopReference& reference);

  const LoopOutput& output() const { return output_; }
  bool stablePd() const { return stable_pd_; }
  const std::vector<PidGains>& gains() const { return gains_; }
  double stepSeconds() const { return dt_; }

 private:
  const PidGains& gainsOf(int i) const { return gains_.size() == 1 ? gains_[0] : gains_[i]; }
  void controlActuators(double t, const LoopReference& r);
  void controlExplicit(double t, const LoopReference& r);
  void controlServos(double t, const LoopReference& r);
  double servoSetpoint(const LoopReference& r, int i);
  void controlStablePd(double t, const LoopReference& r);
  void deliver(double t, const LoopReference& r, const VecN& command);
  void controlAxes(const LoopReference& r);
  void sense();
  VecN delayed(const VecN& command);
  bool drivesThroughPlay(int i, double command);
  VecN coulombFriction(const VecN& efforts, const ActuatorDynamics& plant);
  VecN jointEfforts(const VecN& efforts, const ActuatorDynamics& dynamics) const;
  void addJointEfforts();

  const Model& model_;
  LoopSettings settings_;
  Model plant_model_;  // what Bullet simulates
  double dt_ = 0.0;
  int n_ = 0, axes_ = 0;
  double to_mechanism_ = 1.0;
  std::vector<PidGains> gains_;
  PidGains axis_gains_;
  std::vector<double> axis_limit_;
  bool stable_pd_ = false;
  BulletPlatform platform_;
  PlatformPhysicsState state_;
  std::vector<PidState> pid_;
  std::vector<ActuatorDriveState> drive_;
  std::vector<PidState> axis_pid_;
  LoopOutput output_;
  VecN plant_efforts_;
  // Plant state: what the sensors read, the command pipeline of the delay,
  // the drive side's place in each transmission's play.
  VecN measured_position_, measured_velocity_, sensed_position_;
  bool sensed_ = false;
  std::vector<VecN> pipeline_;
  std::size_t pipeline_next_ = 0;
  bool pipeline_filled_ = false;
  VecN gap_, gap_rate_;
  VecN friction_;                               // last step's Coulomb friction (warm start)
  std::vector<HobbyServoParams> servo_params_;  // per crank: the plant's servo centred on its home angle
  std::vector<HobbyServoState> servo_;
  std::mt19937_64 noise_;
};

// A diverging or cancelled run, checked on the measured state before each
// step: the status and message ("non-finite mechanism state at t = ...",
// "loop drift ... above ...", "cancelled at ..."), or nullopt to go on.
struct LoopStop {
  bool cancelled = false;  // else diverged
  std::string message;
};
std::optional<LoopStop> loopStop(const PlatformPhysicsState& s, double t, double loop_drift_tolerance_m,
                                 const std::atomic<bool>* cancel);

// Actuator-space inertia at `pose`, M_q = J^-T M J^-1 (legs and locked
// serial axes included): column i holds the efforts (gravity off, at rest)
// that move actuator i alone at unit acceleration. NaN if the model cannot be
// inverted there.
Eigen::MatrixXd actuatorInertia(const Model& model, const Pose& pose);
inline Eigen::MatrixXd actuatorInertiaAtHome(const Model& model) {
  return actuatorInertia(model, model.home);
}

// Mechanism effort per unit controller command: k_p eta where the controller
// commands the lift's motor torque, else 1.
double controllerToMechanism(const Model& model);

// Paper 001's PID gains for the organ platform's servos: Kp 500 N m/rad,
// Ki 0.1 N m/(rad s), Kd 50 N m s/rad.
PidGains paper001Gains();

// Gains that track the model's trajectories well out of the box: the paper
// 001 gains (Kp 500, Ki 0.1, Kd 50) scaled to the family's effort and inertia
// (see the .cpp for how).
std::vector<PidGains> defaultGains(const Model& model);
PidGains defaultAxisGains(const Model& model);

}  // namespace stewart
