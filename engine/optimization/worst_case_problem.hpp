#pragma once
// Internal to engine/optimization: the nonlinear program of one worst-case
// solve (one sign, one peak instant t*, one set of path-constraint instants:
// joint cones, the model's motion limits and, with limit_leg_forces, the
// actuators' force and force-speed limits)
// with exact first derivatives, free of Ipopt so that tests can check it on
// its own. Minimises f = -sign * value(t*) / scale over the free control
// points (worst_case.hpp explains the constraints).

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/motor_inputs.hpp"
#include "engine/optimization/smooth_program.hpp"
#include "engine/optimization/worst_case.hpp"

namespace stewart::optimization_detail {

class WorstCaseProblem : public SmoothProgram {
 public:
  WorstCaseProblem(const Model& model, const MotorInputs& inputs, const WorstCaseObjective& objective, int sign,
                   double peak_time, double objective_scale, std::vector<double> path_times, const Vec3& gravity,
                   bool limit_leg_forces = false);

  int variableCount() const override { return static_cast<int>(variables_.size()); }
  int constraintCount() const override { return static_cast<int>(rows_.size()); }
  int jacobianNonZeros() const override { return static_cast<int>(jacobian_rows_.size()); }
  void variableBounds(double* lower, double* upper) const override;
  void constraintBounds(double* lower, double* upper) const override;
  void jacobianStructure(int* rows, int* cols) const override;

  // Control points (N x motors) from the variables, fixed points at neutral, and back.
  Eigen::MatrixXd controlPoints(const double* x) const;
  void variables(const Eigen::MatrixXd& control, double* x) const;

  // False where the platform pose cannot be found (forward kinematics fails).
  bool objective(const double* x, double& f) override;
  bool objectiveGradient(const double* x, double* gradient) override;
  bool constraints(const double* x, double* g) override;
  bool constraintJacobian(const double* x, double* values) override;
  // The objective's quantity at t* (no sign, no scale); NaN where FK fails.
  double value(const double* x) override;
  // Largest violation of the constraint values g relative to the limits
  // (velocity, acceleration: of the limit; cone angles: of the angle limit;
  // pose ranges: of the range; condition number: of the bound; leg forces:
  // of max_force).
  double relativeViolation(const double* g) const override;

  int sign() const override { return sign_; }
  double scale() const override { return scale_; }
  double peakTime() const { return peak_time_; }
  const std::vector<double>& pathTimes() const { return path_times_; }

 private:
  struct Term {
    int motor, point;
    double coefficient;
    int variable;  // -1 if the point is fixed
  };
  // What a constraint row bounds. Linear rows are the motors' own limits on
  // control points; the others are evaluated at one path sample. LegForce:
  // f_i / max_force in [-1, 1]; LegForceSpeed: (f_i + max_force q'_i /
  // max_velocity) / max_force in [-1, 1], which with LegForce is the linear
  // derating of engine/control/actuator_model.hpp (the side in the direction
  // of motion falls to zero at max_velocity).
  enum class RowType { Linear, Cone, PoseRange, Velocity, Acceleration, Condition, LegForce, LegForceSpeed };
  struct Row {
    RowType type = RowType::Linear;
    double lower = 0.0, upper = 0.0;
    std::vector<Term> terms;  // linear rows
    int sample = -1;          // path rows: sample index
    int leg = 0;              // cone and leg-force rows: leg; cone rows: which joint
    bool upper_joint = false;
    double cone_limit = 0.0;  // rad
    int coordinate = 0;       // pose range and rate rows: pose or twist component
    double scale = 1.0;       // the relative violation is the excess over this
  };
  // One instant of the path constraints (cone angles and the motion limits).
  struct PathSample {
    int first = 0;  // first control point of the span
    double basis[4] = {0, 0, 0, 0}, basis_rate[4] = {0, 0, 0, 0}, basis_acceleration[4] = {0, 0, 0, 0};
    Pose pose = Pose::Zero();  // also the warm start of the next FK
    Eigen::Matrix<double, 6, 1> lower_cos, upper_cos;
    // d cos / d leg length (rows: 6 lower then 6 upper).
    Eigen::Matrix<double, 12, 6> cos_by_length;
    Eigen::Matrix<double, 6, 6> pose_by_length;  // d p / d q = (d q / d p)^-1
    double inverse_condition = 1.0;              // of homogenisedJacobianT
    Eigen::Matrix<double, 1, 6> inverse_condition_by_length;
    // Twist and twist derivative (v, w, a, alpha) and their derivatives by
    // the legs' (q, q', q''); only when a rate is limited.
    Eigen::Matrix<double, 12, 1> motion;
    Eigen::Matrix<double, 12, 18> motion_by_legs;
    // The legs' forces (the inverse dynamics with the legs' masses) and their
    // derivatives by the legs' (q, q', q'') and by the axes' (angle, rate,
    // acceleration); the legs' rates. Only with limit_leg_forces.
    Eigen::Matrix<double, 6, 1> leg_force, leg_rate;
    Eigen::Matrix<double, 6, 18> leg_force_by_legs;
    Eigen::Matrix<double, 6, 6> leg_force_by_axes;
  };

  void addLinearRows();
  void addPathRows();
  void addPathRow(Row row, const std::vector<int>& columns);
  double pathRowValue(const Row& row) const;
  void addLinearRow(std::vector<Term> terms, double lower, double upper);
  bool updateSamples(const double* x);
  bool updatePeak(const double* x);
  bool sameAsCached(const double* x, std::vector<double>& cache) const;

  const Model& model_;
  const MotorInputs& inputs_;
  WorstCaseObjective objective_;
  int sign_;
  double peak_time_;
  double scale_;
  std::vector<double> path_times_;
  Vec3 gravity_;

  std::vector<std::pair<int, int>> variables_;  // (motor, point)
  Eigen::MatrixXi variable_index_;              // N x motors, -1 if fixed
  std::vector<Row> rows_;
  std::vector<int> jacobian_rows_, jacobian_cols_;
  std::vector<int> row_jacobian_begin_;
  std::vector<PathSample> samples_;
  bool rates_limited_ = false;       // legs move and a motion-limit rate is set
  bool leg_forces_limited_ = false;  // legs move, limit_leg_forces and a max_force is set
  // Per sample: variable of (motor, j) as motor * 4 + j (legs, then axes), -1 if fixed.
  std::vector<std::vector<int>> sample_columns_;

  std::vector<double> samples_x_, peak_x_;
  bool samples_ok_ = false, peak_ok_ = false;
  Pose peak_pose_ = Pose::Zero();
  double peak_value_ = 0.0;
  std::vector<double> peak_gradient_;  // d value / d variable
};

}  // namespace stewart::optimization_detail
