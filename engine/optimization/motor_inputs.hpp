#pragma once
// The motor inputs of paper 000's trajectory optimisation: one cubic B-spline
// (engine/trajectory/bspline.hpp) per motor, the six hexapod actuators (leg
// lengths, m) and the serial axes (angles, rad), with N control points spread
// evenly over [0, t_end]. The first and last three control points of every
// motor equal its neutral value, so each motor starts and ends at the neutral
// configuration (home leg lengths, axis angles 0) at rest: zero velocity and
// acceleration.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/model/model.hpp"
#include "engine/trajectory/bspline.hpp"

namespace stewart {

struct MotorInput {
  std::string id;                 // "leg1".."leg6", "axis7", "axis8"
  std::string name;               // "leg 1", "axis 7 (yaw turntable)": for messages
  bool rotary = false;            // rad (serial axis) or m (leg length)
  double neutral = 0.0;           // m or rad
  bool moving = true;             // false: held at neutral (no optimisation variables)
  bool bounded = true;            // false for an endless axis
  double min = 0.0, max = 0.0;    // m or rad, if bounded
  double max_velocity = 0.0;      // m/s or rad/s; 0 = not limited
  double max_acceleration = 0.0;  // m/s^2 or rad/s^2; 0 = not limited
  const char* unit() const { return rotary ? "rad" : "m"; }
};

struct MotorInputs {
  CubicBSpline spline{4, 1.0};
  std::vector<MotorInput> motors;  // the legs, then the serial axes in model order
  int leg_count = 0;

  int motorCount() const { return static_cast<int>(motors.size()); }
  int axisCount() const { return motorCount() - leg_count; }
  // N x motors, every control point at the motor's neutral value.
  Eigen::MatrixXd neutralControlPoints() const;
  // Positions, velocities and accelerations of every motor at time t [s].
  void sample(const Eigen::MatrixXd& control, double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
              Eigen::VectorXd& qdd) const;
};

// The inputs of a hexapod with serial axes: limits from the model (stroke,
// actuator velocity and acceleration; axis range unless endless, velocity and
// acceleration). move_axes has one flag per serial axis (empty: all move).
// Throws InputError unless the model is a 6-UPS hexapod with at least one
// serial axis, or if control_points < 7 (three fixed at each end and one free).
MotorInputs motorInputs(const Model& model, int control_points, double t_end, bool move_hexapod = true,
                        const std::vector<bool>& move_axes = {});

}  // namespace stewart
