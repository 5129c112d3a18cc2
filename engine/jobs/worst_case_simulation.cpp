#include "engine/jobs/worst_case_simulation.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/error.hpp"

namespace stewart {

WorstCaseSimulation simulateWorstCaseMotion(const Model& model, const MotorInputs& inputs,
                                            const WorstCaseObjective& objective, const Eigen::MatrixXd& control,
                                            int sign, const Vec3& gravity, double step_s) {
  if (objective.kind != WorstCaseObjective::Kind::AxisTorque)
    throw InputError("worst-case simulation: only an axis torque objective can be compared with a drive's torque");
  const double t_end = inputs.spline.endTime();
  const long steps = std::max(2L, std::lround(t_end / step_s));
  std::vector<double> times(static_cast<std::size_t>(steps) + 1);
  for (long k = 0; k <= steps; ++k) times[k] = k * step_s;
  const MotionSamples motion = sampleMotion(model, inputs, control, objective, times, gravity);
  WorstCaseSimulation out;
  if (!motion.failed_samples.empty()) {
    out.simulation.status = SimulationStatus::Diverged;
    out.simulation.message =
        "the motion's forward kinematics failed at t = " + std::to_string(times[motion.failed_samples.front()]) + " s";
    return out;
  }
  PoseTrajectory command{times, motion.poses, "worst-case motion"};
  SimulationOptions options;
  options.physics.step_s = step_s;
  options.physics.gravity = gravity;
  const int axes = static_cast<int>(model.serial_axes.size());
  options.axes.times = times;
  options.axes.angle = motion.position.rightCols(axes);
  options.axes.velocity = motion.velocity.rightCols(axes);
  options.axes.acceleration = motion.acceleration.rightCols(axes);
  out.simulation = simulateTrajectory(model, command, options);
  const SimulationResult& r = out.simulation;

  const int a = objective.axis;
  double largest = 0.0, sum_squares = 0.0;
  for (int row = 0; row < r.samples(); ++row) {
    const auto k = static_cast<Eigen::Index>(std::min<long>(std::lround(r.time[row] / step_s), steps));
    const double id = motion.axis_torques(k, a), delivered = r.axis_torque(row, a);
    if (!std::isfinite(out.id_peak) || sign * id > sign * out.id_peak) {
      out.id_peak = id;
      out.id_peak_time = r.time[row];
    }
    if (!std::isfinite(out.delivered_peak) || sign * delivered > sign * out.delivered_peak) {
      out.delivered_peak = delivered;
      out.delivered_peak_time = r.time[row];
    }
    sum_squares += (delivered - id) * (delivered - id);
    if (std::abs(delivered - id) >= largest) {
      largest = std::abs(delivered - id);
      out.largest_difference_time = r.time[row];
    }
  }
  if (std::isfinite(out.id_peak) && out.id_peak != 0.0) {
    out.peak_difference = sign * (out.delivered_peak - out.id_peak) / std::abs(out.id_peak);
    out.largest_difference = largest / std::abs(out.id_peak);
    out.rms_difference = std::sqrt(sum_squares / r.samples()) / std::abs(out.id_peak);
  }
  if (r.samples() > 0) {
    out.max_axis_error_rad = (r.axis_commanded - r.axis_actual).cwiseAbs().maxCoeff();
    Eigen::Index row = 0, column = 0;
    out.max_leg_error = (r.commanded_position - r.actual_position).cwiseAbs().maxCoeff(&row, &column);
    out.max_leg_error_time = r.time[row];
    out.saturated_samples = (r.saturated.rowwise().maxCoeff().array() > 0).count();
    out.max_leg_command = r.command.cwiseAbs().maxCoeff(&row, &column);
    out.max_leg_command_time = r.time[row];
  }
  return out;
}

}  // namespace stewart
