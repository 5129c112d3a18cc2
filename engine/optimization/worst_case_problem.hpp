#pragma once
// Internal to engine/optimization: the nonlinear program of one worst-case
// solve (one sign, one peak instant t*, one set of path-constraint instants:
// joint cones and the model's motion limits)
// with exact first derivatives, free of Ipopt so that tests can check it on
// its own. Minimises f = -sign * value(t*) / scale over the free control
// points (worst_case.hpp explains the constraints).

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/motor_inputs.hpp"
#include "engine/optimization/worst_case.hpp"

namespace stewart::optimization_detail {

class WorstCaseProblem {
 public:
  WorstCaseProblem(const Model& model, const MotorInputs& inputs, const WorstCaseObjective& objective, int sign,
                   double peak_time, double objective_scale, std::vector<double> path_times, const Vec3& gravity);

  int variableCount() const { return static_cast<int>(variables_.size()); }
  int constraintCount() const { return static_cast<int>(rows_.size()); }
  int jacobianNonZeros() const { return static_cast<int>(jacobian_rows_.size()); }
  void variableBounds(double* lower, double* upper) const;
  void constraintBounds(double* lower, double* upper) const;
  void jacobianStructure(int* rows, int* cols) const;

  // Control points (N x motors) from the variables, fixed points at neutral, and back.
  Eigen::MatrixXd controlPoints(const double* x) const;
  void variables(const Eigen::MatrixXd& control, double* x) const;

  // False where the platform pose cannot be found (forward kinematics fails).
  bool objective(const double* x, double& f);
  bool objectiveGradient(const double* x, double* gradient);
  bool constraints(const double* x, double* g);
  bool constraintJacobian(const double* x, double* values);
  // The objective's quantity at t* (no sign, no scale); NaN where FK fails.
  double value(const double* x);
  // Largest violation of the constraint values g relative to the limits
  // (velocity, acceleration: of the limit; cone angles: of the angle limit;
  // pose ranges: of the range; condition number: of the bound).
  double relativeViolation(const double* g) const;

  int sign() const { return sign_; }
  double scale() const { return scale_; }
  double peakTime() const { return peak_time_; }
  const std::vector<double>& pathTimes() const { return path_times_; }

 private:
  struct Term {
    int motor, point;
    double coefficient;
    int variable;  // -1 if the point is fixed
  };
  // What a constraint row bounds. Linear rows are the motors' own limits on
  // control points; the others are evaluated at one path sample.
  enum class RowType { Linear, Cone, PoseRange, Velocity, Acceleration, Condition };
  struct Row {
    RowType type = RowType::Linear;
    double lower = 0.0, upper = 0.0;
    std::vector<Term> terms;  // linear rows
    int sample = -1;          // path rows: sample index
    int leg = 0;              // cone rows: leg and which joint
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
  bool rates_limited_ = false;                    // legs move and a motion-limit rate is set
  std::vector<std::vector<int>> sample_columns_;  // per sample: variable of (leg, j) as leg * 4 + j, -1 if fixed

  std::vector<double> samples_x_, peak_x_;
  bool samples_ok_ = false, peak_ok_ = false;
  Pose peak_pose_ = Pose::Zero();
  double peak_value_ = 0.0;
  std::vector<double> peak_gradient_;  // d value / d variable
};

}  // namespace stewart::optimization_detail
