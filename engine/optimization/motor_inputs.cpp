#include "engine/optimization/motor_inputs.hpp"

#include <string>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/optimization/load_case.hpp"

namespace stewart {

Eigen::MatrixXd MotorInputs::neutralControlPoints() const {
  Eigen::MatrixXd control(spline.controlPointCount(), motorCount());
  for (int m = 0; m < motorCount(); ++m) control.col(m).setConstant(motors[m].neutral);
  return control;
}

void MotorInputs::sample(const Eigen::MatrixXd& control, double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                         Eigen::VectorXd& qdd) const {
  int first = 0;
  double N[4], dN[4], ddN[4];
  spline.basis(t, first, N, dN, ddN);
  q.setZero(motorCount());
  qd.setZero(motorCount());
  qdd.setZero(motorCount());
  for (int m = 0; m < motorCount(); ++m)
    for (int j = 0; j < 4; ++j) {
      const double c = control(first + j, m);
      q[m] += N[j] * c;
      qd[m] += dN[j] * c;
      qdd[m] += ddN[j] * c;
    }
}

MotorInputs motorInputs(const Model& model, int control_points, double t_end, bool move_hexapod,
                        const std::vector<bool>& move_axes) {
  if (model.family != Family::Hexapod || model.legCount() != 6 || model.serial_axes.empty())
    throw InputError("worst-case optimisation: model '" + model.name +
                     "' is not a 6-UPS hexapod with serial axes (paper 000's 8-DOF platform)");
  if (control_points < 2 * CubicBSpline::kRestControlPoints + 1)
    throw InputError("worst-case optimisation: " + std::to_string(control_points) +
                     " control points per motor, expected at least 7 (3 fixed at each end, 1 free)");
  if (!move_axes.empty() && move_axes.size() != model.serial_axes.size())
    throw InputError("worst-case optimisation: " + std::to_string(move_axes.size()) + " axis flags for " +
                     std::to_string(model.serial_axes.size()) + " serial axes");
  MotorInputs inputs;
  inputs.spline = CubicBSpline(control_points, t_end);
  inputs.leg_count = model.legCount();
  VecN home;
  if (!actuatorCoordinates(model, model.home, home))
    throw InputError("worst-case optimisation: the home pose of model '" + model.name + "' cannot be reached");
  for (int i = 0; i < model.legCount(); ++i) {
    const ActuatorLimits& lim = model.actuator_limits[i];
    MotorInput m;
    m.id = "leg" + std::to_string(i + 1);
    m.name = "leg " + std::to_string(i + 1);
    m.neutral = home[i];
    m.moving = move_hexapod;
    m.min = lim.min;
    m.max = lim.max;
    m.max_velocity = lim.max_velocity;
    m.max_acceleration = lim.max_acceleration;
    inputs.motors.push_back(m);
  }
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k) {
    const SerialAxis& axis = model.serial_axes[k];
    MotorInput m;
    m.id = serialAxisId(static_cast<int>(k));
    m.name = axis.name.empty() ? m.id : axis.name;
    m.rotary = true;
    m.neutral = 0.0;
    m.moving = move_axes.empty() || move_axes[k];
    m.bounded = !axis.endless;
    m.min = axis.min;
    m.max = axis.max;
    m.max_velocity = axis.max_velocity;
    m.max_acceleration = axis.max_acceleration;
    inputs.motors.push_back(m);
  }
  return inputs;
}

}  // namespace stewart
