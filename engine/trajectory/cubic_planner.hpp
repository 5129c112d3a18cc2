#pragma once
// Joint-space trajectory planner of paper 001: per actuator, cubic polynomial
// segments between knots,
//     q(t_j + dt) = a_j0 + a_j1 dt + a_j2 dt^2 + a_j3 dt^3,   0 <= dt <= t_{j+1} - t_j,
// interpolating every knot, at rest at the first and the last knot, with
// velocity continuous between segments. The segments are those of the clamped
// cubic spline (end slopes zero), which also makes the acceleration continuous;
// it is one tridiagonal solve per actuator (Thomas algorithm, O(m)).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "engine/kinematics/kinematics.hpp"

namespace stewart {

class CubicJointPlan {
 public:
  // Knot times t_0 < ... < t_m [s] (m >= 1) and the actuator values at them,
  // values(j, i) = actuator i at t_j (SI), at most 8 actuators (VecN). Throws
  // InputError naming the first time that does not increase, a size mismatch or
  // a non-finite value.
  static CubicJointPlan fit(std::span<const double> times, const Eigen::MatrixXd& values);

  int actuatorCount() const { return actuators_; }
  int segmentCount() const { return static_cast<int>(times_.size()) - 1; }
  double startTime() const { return times_.front(); }
  double endTime() const { return times_.back(); }
  const std::vector<double>& knotTimes() const { return times_; }

  // Positions, velocities and accelerations of every actuator at t. The segment
  // is found by binary search. Before t_0 and after t_m the plan holds the end
  // values with zero velocity and zero acceleration (the acceleration jumps to
  // zero there: the clamped spline ends at rest but not with zero curvature).
  void evaluate(double t, VecN& q, VecN& qd, VecN& qdd) const;

  // Segment j's coefficients for actuator i as rows [a_j0 a_j1 a_j2 a_j3] in the
  // local time dt = t - t_j: a (segmentCount() x 4) matrix.
  Eigen::MatrixXd coefficients(int actuator) const;

  // Index of the segment that holds t, clamped to [0, segmentCount() - 1].
  int segmentAt(double t) const;

  // Evaluates at non-decreasing times in O(1) amortised per sample by walking
  // the segments forward instead of searching (it falls back to a search when
  // time goes backwards). Holds a reference to the plan.
  class Sampler {
   public:
    explicit Sampler(const CubicJointPlan& plan) : plan_(&plan) {}
    void evaluate(double t, VecN& q, VecN& qd, VecN& qdd);

   private:
    const CubicJointPlan* plan_;
    int segment_ = 0;
  };

  // Samples the plan at non-decreasing times into (samples x n) matrices.
  void sample(std::span<const double> times, Eigen::MatrixXd& q, Eigen::MatrixXd& qd, Eigen::MatrixXd& qdd) const;

 private:
  void evaluateSegment(int segment, double t, VecN& q, VecN& qd, VecN& qdd) const;
  void holdEnd(double t, VecN& q, VecN& qd, VecN& qdd) const;

  int actuators_ = 0;
  std::vector<double> times_;
  // coef_[(segment * actuators_ + actuator) * 4 + k] = a_k: the actuators of a
  // segment are adjacent, so one evaluation reads one contiguous block.
  std::vector<double> coef_;
};

}  // namespace stewart
