#pragma once
// Internal to engine/optimization: a smooth nonlinear program as
// ipopt_solve.hpp solves it: minimise f(x) subject to variable bounds and
// constraint rows g(x) within bounds, with exact first derivatives (the
// Hessian is Ipopt's limited-memory one). The worst-case motion
// (worst_case_problem.hpp) and the combined excursions of the motion
// envelope (combined_envelope.cpp) are such programs.

namespace stewart::optimization_detail {

// A bound Ipopt takes as none (its default nlp_lower/upper_bound_inf).
constexpr double kNoBound = 1e19;

class SmoothProgram {
 public:
  virtual ~SmoothProgram() = default;

  virtual int variableCount() const = 0;
  virtual int constraintCount() const = 0;
  virtual int jacobianNonZeros() const = 0;
  virtual void variableBounds(double* lower, double* upper) const = 0;
  virtual void constraintBounds(double* lower, double* upper) const = 0;
  virtual void jacobianStructure(int* rows, int* cols) const = 0;

  // f = -sign() * value(x) / scale(); false where it cannot be evaluated.
  virtual bool objective(const double* x, double& f) = 0;
  virtual bool objectiveGradient(const double* x, double* gradient) = 0;
  virtual bool constraints(const double* x, double* g) = 0;
  virtual bool constraintJacobian(const double* x, double* values) = 0;
  // The maximised quantity (no sign, no scale); NaN where it cannot be evaluated.
  virtual double value(const double* x) = 0;
  // Largest violation of the constraint values g, relative to each limit's size.
  virtual double relativeViolation(const double* g) const = 0;

  virtual int sign() const = 0;      // +1: maximise value; -1: minimise it
  virtual double scale() const = 0;  // of the value, > 0
};

}  // namespace stewart::optimization_detail
