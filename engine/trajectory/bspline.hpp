#pragma once
// Cubic B-spline motor inputs of paper 000: each motor's trajectory is a
// degree-3 B-spline whose N control points are spread evenly over [0, t_end]
// (the paper uses N = 30). The knot vector is clamped (open uniform):
//     0, 0, 0, 0, h, 2h, ..., (N-4)h, t_end, t_end, t_end, t_end,   h = t_end / (N - 3),
// so q(0) = c_0 and q(t_end) = c_{N-1}. Only the uniform knot vector is stored:
// the span of a time is found by one division, and a sample costs O(1).

#include <span>

namespace stewart {

class CubicBSpline {
 public:
  static constexpr int kDegree = 3;
  // Control points at each end that must equal the end value for the motion to
  // start and stop at rest (zero velocity and acceleration): q'(0) depends on
  // c_0, c_1 and q''(0) on c_0, c_1, c_2 (likewise at t_end).
  static constexpr int kRestControlPoints = 3;

  // Throws InputError unless control_points >= 4 and t_end > 0 is finite.
  CubicBSpline(int control_points, double t_end);

  int controlPointCount() const { return count_; }
  double endTime() const { return t_end_; }
  int spanCount() const { return count_ - kDegree; }
  double knotSpacing() const { return h_; }
  // Knot k of the clamped vector, k in [0, N + 3].
  double knot(int k) const;
  // Greville abscissa of control point k (mean of its three inner knots): the
  // time the control point "sits at", e.g. to initialise control points from a
  // sampled trajectory.
  double grevilleAbscissa(int k) const;
  // True for the first and the last kRestControlPoints control points.
  bool isRestControlPoint(int k) const { return k < kRestControlPoints || k >= count_ - kRestControlPoints; }

  // The 4 basis functions that are non-zero at t, N_first .. N_first+3, with
  // their first and second derivatives in time [1/s, 1/s^2]. t is clamped to
  // [0, t_end]; the last span is closed at t_end.
  void basis(double t, int& first, double N[4], double dN[4], double ddN[4]) const;

  // q(t), q'(t), q''(t) of the spline with the given control points (size N).
  void evaluate(std::span<const double> control, double t, double& q, double& qd, double& qdd) const;
  double value(std::span<const double> control, double t) const;
  double derivative(std::span<const double> control, double t) const;
  double secondDerivative(std::span<const double> control, double t) const;

 private:
  int span(double t) const;  // index s of the knot interval [U_s, U_{s+1}) holding t, s in [3, N - 1]

  int count_;
  double t_end_;
  double h_;
};

}  // namespace stewart
