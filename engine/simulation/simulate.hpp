#pragma once
// Trajectory-following simulation: the closed-loop stepper (closed_loop.hpp:
// the Bullet mechanism driven by one PID or stable PD per actuator through
// the actuator models) with optional inverse-dynamics feed-forward, at a
// fixed step. The serial axes of
// the hexapod follow their commanded angle (SimulationOptions::axes; held at
// 0 unless given) under PIDs of their own, with feed-forward from the
// serial-axis inverse dynamics of the commanded motion, through their torque
// limit (max_torque times the gear ratio; the reflected drive inertia is in
// their bodies).
//
// The command: the pose trajectory is interpolated to the step (cubic Hermite
// through the samples, rates by second-order differences), actuator positions
// by IK of the interpolated pose, actuator rates and accelerations exactly
// from the pose rates (actuatorMotion).
//
// A run stops early with a status, never an exception, when the mechanism
// diverges (a non-finite state, or a loop drift above the tolerance) or the
// caller cancels.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "engine/control/pid.hpp"
#include "engine/core/pose.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/simulation/bullet_platform.hpp"
#include "engine/simulation/closed_loop.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

// The serial axes' commanded motion, so that all eight motors of an 8-DOF
// platform follow a motion (a worst-case motion). Linear interpolation
// between the samples (sample at the step for an exact command); the axes
// start at their first angle, at rest. Empty: every axis held at 0.
struct SerialAxesCommand {
  std::vector<double> times;                      // s, increasing
  Eigen::MatrixXd angle, velocity, acceleration;  // samples x serial axes: rad, rad/s, rad/s^2 (to the parent)
  bool empty() const { return times.empty(); }
};

struct SimulationOptions {
  BulletSettings physics;  // step_s is the control and physics step
  ControllerSettings control;
  double loop_drift_tolerance_m = 1e-3;  // larger drift = divergence; in (0, kMaxLoopDriftToleranceM]
  int record_every = 1;                  // record every k-th step (and the last)
  bool actuated = true;                  // false: zero efforts, controllers off (passive runs, energy checks)
  Plant plant;                           // the simulated machine's differences from the model (plant.hpp)
  SerialAxesCommand axes;                // the serial axes' command; empty: held at 0
};

// The same run on the ideal plant (the controller's model itself): the plant
// reset, and with it the outer loop over hobby servos, which only exists for
// a servo plant (the model's own actuators are then under the PID).
SimulationOptions onIdealPlant(SimulationOptions options);

enum class SimulationStatus { Completed, Diverged, Cancelled };
const char* simulationStatusName(SimulationStatus s);  // "completed", "diverged", "cancelled"

// Recorded time series, one row per recorded step, one column per actuator
// (or serial axis, or pose coordinate).
// The largest loop-drift tolerance accepted: a gap of 10 cm at a closing joint
// is a broken mechanism, whatever the platform's size.
inline constexpr double kMaxLoopDriftToleranceM = 0.1;

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Completed;
  double stop_time_s = 0.0;  // time of the last step (where it diverged, if it did)
  std::string message;       // what happened, e.g. "loop drift 1.3 mm above 1 mm at t = 2.431 s"

  std::vector<double> time;                             // s
  Eigen::MatrixXd commanded_position, actual_position;  // m or rad
  Eigen::MatrixXd commanded_velocity, actual_velocity;  // m/s or rad/s
  Eigen::MatrixXd feedforward;   // controller-side feed-forward (N, N m, or motor N m for the lift)
  Eigen::MatrixXd command;       // controller output before the actuator's limits
  Eigen::MatrixXd effort;        // delivered at the mechanism: N or N m
  Eigen::MatrixXd motor_speed;   // rad/s at the motor (lift) or the actuator rate
  Eigen::MatrixXd motor_torque;  // N m at the motor (lift), else the limited command
  Eigen::MatrixXd power;         // W
  Eigen::MatrixXi saturated;     // 1 where a limit cut the command
  std::vector<Pose> commanded_pose, actual_pose;
  Eigen::MatrixXd axis_commanded, axis_actual, axis_torque;  // serial axes: rad, rad, N m at the axis
  Eigen::VectorXd loop_drift_m;
  Eigen::VectorXd energy_j;  // kinetic + potential of the mechanism

  double max_loop_drift_m = 0.0;
  long steps = 0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  // simulated seconds per wall second
  bool stable_pd = false;         // which feedback discretisation ran (ControllerSettings::discretisation)
  bool hobby_servos = false;      // the plant's servos closed the loops (Plant::servo), not our controller
  bool servo_loop = false;        // with the cascaded outer loop over them (ControllerSettings::servo_loop)

  bool completed() const { return status == SimulationStatus::Completed; }
  int samples() const { return static_cast<int>(time.size()); }
};

using SimulationProgress = std::function<void(double fraction)>;

// Simulates following `commanded` (at least 2 samples, times increasing) for
// its whole duration, starting on it: at its first pose, moving with its
// first rates (at rest if it starts at rest), so that a recording cut
// mid-motion or a sine does not begin with a velocity jump. Throws InputError if the
// first pose cannot be assembled; everything later is a status.
SimulationResult simulateTrajectory(const Model& model, const PoseTrajectory& commanded,
                                    const SimulationOptions& options = {}, const SimulationProgress& progress = {},
                                    const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
