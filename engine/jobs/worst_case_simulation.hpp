#pragma once
// A worst-case motion (engine/optimization/worst_case.hpp) followed in the
// Bullet simulation with all eight motors: the hexapod's legs along the
// motion's platform poses, axes 7 and 8 along their own angles, each under
// its controller with inverse-dynamics feed-forward and its torque limit.
// The axis torque the simulated drive delivers is set beside the inverse
// dynamics' torque of the optimised motion: a check of the optimiser's
// dynamics against an independent multibody integration, and of whether a
// controller can deliver the motion at all.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "engine/model/model.hpp"
#include "engine/optimization/motor_inputs.hpp"
#include "engine/optimization/worst_case.hpp"
#include "engine/simulation/simulate.hpp"

namespace stewart {

struct WorstCaseSimulation {
  SimulationResult simulation;  // one row per step
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double delivered_peak = kNaN;  // N m: the delivered torque's extreme in the sign's direction
  double delivered_peak_time = kNaN;
  double id_peak = kNaN;  // N m: the inverse dynamics' extreme on the same rows
  double id_peak_time = kNaN;
  double peak_difference = kNaN;     // sign (delivered_peak - id_peak) / |id_peak|: > 0, the drive delivers more
  double rms_difference = kNaN;      // RMS over rows of (delivered - id) / |id_peak|
  double largest_difference = kNaN;  // max over rows |delivered - id| / |id_peak|
  double largest_difference_time = kNaN;
  double max_axis_error_rad = kNaN;  // largest |commanded - actual| angle of any serial axis
  double max_leg_error = kNaN;       // m or rad: largest |commanded - actual| actuator position
  double max_leg_error_time = kNaN;  // s
  long saturated_samples = 0;        // rows where an actuator's limit cut its command
  double max_leg_command = kNaN;     // largest |command| of any leg's controller (before its limit)
  double max_leg_command_time = kNaN;
  bool completed() const { return simulation.completed(); }
};

// Simulates the motion of `control` (MotorInputs' control points) for an
// axis objective, sampled at the simulation step. `sign` picks the direction
// of the peaks. Throws InputError for a load-case objective; a simulation
// that diverges is a status in the result.
WorstCaseSimulation simulateWorstCaseMotion(const Model& model, const MotorInputs& inputs,
                                            const WorstCaseObjective& objective, const Eigen::MatrixXd& control,
                                            int sign, const Vec3& gravity, double step_s = 1e-3);

}  // namespace stewart
