#include "engine/optimization/ipopt_solve.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace stewart::optimization_detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

const char* solverReturnName(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED:
      return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED:
      return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP:
      return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP:
      return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND:
      return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES:
      return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE:
      return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION:
      return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    default:
      return "UNASSIGNED";
  }
}

class ProgramTnlp : public Ipopt::TNLP {
 public:
  ProgramTnlp(SmoothProgram& problem, const std::vector<double>& x0, const IpoptSettings& settings, IpoptOutcome& out)
      : problem_(problem), x0_(x0), settings_(settings), out_(out), started_(Clock::now()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.variableCount();
    m = problem_.constraintCount();
    nnz_jac_g = problem_.jacobianNonZeros();
    nnz_h_lag = 0;  // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    problem_.variableBounds(x_l, x_u);
    problem_.constraintBounds(g_l, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    ++out_.statistics.objective_evaluations;
    return problem_.objective(x, f);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    ++out_.statistics.gradient_evaluations;
    return problem_.objectiveGradient(x, grad);
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    ++out_.statistics.constraint_evaluations;
    if (!problem_.constraints(x, g)) return false;
    trackBestFeasible(n, x, m, g);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      problem_.jacobianStructure(rows, cols);
      return true;
    }
    ++out_.statistics.jacobian_evaluations;
    return problem_.constraintJacobian(x, values);
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number* g, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.statistics.status = stalled_ && status == Ipopt::USER_REQUESTED_STOP ? "STALLED" : solverReturnName(status);
    out_.statistics.converged =
        status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT || out_.statistics.status == "STALLED";
    out_.x.assign(x, x + n);
    out_.x_violation = m > 0 ? problem_.relativeViolation(g) : 0.0;
    if (m == 0) trackBestFeasible(n, x, m, g);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value, Number inf_pr, Number inf_du,
                             Number mu, Number, Number, Number, Number alpha_pr, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    out_.statistics.iterations = iter;
    out_.history.push_back({iter, -obj_value * problem_.scale(), inf_pr, inf_du, mu, alpha_pr});
    if (settings_.on_iteration) settings_.on_iteration(iter);
    if (settings_.cancel && settings_.cancel->load()) {
      out_.cancelled = true;
      return false;
    }
    if (hasStalled()) {
      stalled_ = true;
      return false;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
    return settings_.max_wall_time_s <= 0.0 || elapsed < settings_.max_wall_time_s;
  }

 private:
  // Any evaluated point within the constraints (variables are always within
  // their bounds in Ipopt) is a valid motion: keep the best one, so that a
  // solve that stops early still returns a labelled feasible result.
  void trackBestFeasible(Index n, const Number* x, Index m, const Number* g) {
    if (m > 0 && problem_.relativeViolation(g) > settings_.feasibility_tolerance) return;
    const double value = problem_.value(x);
    if (!std::isfinite(value)) return;
    if (!out_.best_feasible_x.empty() && problem_.sign() * value <= problem_.sign() * out_.best_feasible_value) return;
    out_.best_feasible_x.assign(x, x + n);
    out_.best_feasible_value = value;
  }

  // IpoptSettings::stall_iterations: the best feasible value (sign applied)
  // after each iteration, and the iterates' values, over the window.
  bool hasStalled() {
    const int window = settings_.stall_iterations;
    if (window <= 0) return false;
    const double sign = problem_.sign();
    best_after_.push_back(out_.best_feasible_x.empty() ? std::nan("") : sign * out_.best_feasible_value);
    const int n = static_cast<int>(best_after_.size());
    if (n <= window) return false;
    const double now = best_after_.back(), then = best_after_[n - 1 - window];
    if (!std::isfinite(now) || !std::isfinite(then)) return false;
    // Relative to the larger of the value and the problem's scale (the static
    // estimate), so a value passing near zero does not demand absolute stillness.
    const double tolerance = settings_.stall_tolerance * std::max(std::abs(now), problem_.scale());
    if (now - then > tolerance) return false;
    // Ipopt's iterates (history values are the maximised value, sign applied).
    for (int k = static_cast<int>(out_.history.size()) - window; k < static_cast<int>(out_.history.size()); ++k)
      if (k >= 0 && out_.history[k].objective > now + tolerance) return false;
    return true;
  }

  SmoothProgram& problem_;
  const std::vector<double>& x0_;
  const IpoptSettings& settings_;
  IpoptOutcome& out_;
  Clock::time_point started_;
  std::vector<double> best_after_;
  bool stalled_ = false;
};

}  // namespace

IpoptOutcome solveWithIpopt(SmoothProgram& problem, const std::vector<double>& x0, const IpoptSettings& settings) {
  IpoptOutcome out;
  const auto started = Clock::now();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("sb", "yes");  // no banner on stdout
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("hessian_approximation", "limited-memory");
  o.SetStringValue("linear_solver", "mumps");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("tol", settings.tolerance);
  o.SetNumericValue("constr_viol_tol", 0.1 * settings.feasibility_tolerance);
  o.SetNumericValue("acceptable_tol", 1e3 * settings.tolerance);
  o.SetNumericValue("acceptable_constr_viol_tol", 0.1 * settings.feasibility_tolerance);
  if (settings.derivative_test) {
    o.SetStringValue("derivative_test", "first-order");
    o.SetNumericValue("derivative_test_tol", 1e-4);
    o.SetNumericValue("derivative_test_perturbation", 1e-7);
  }
  if (!settings.log.empty()) {
    o.SetStringValue("output_file", settings.log.string());
    o.SetIntegerValue("file_print_level", settings.print_level);
  }
  // No options file: Initialize() would read an ipopt.opt in the working
  // folder, so a stray file there would change results. The options are the
  // project's and the CLI's only.
  if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
    out.statistics.status = "INVALID_OPTION";
    return out;
  }
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new ProgramTnlp(problem, x0, settings, out);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  if (out.statistics.status.empty())
    out.statistics.status = status == Ipopt::Invalid_Number_Detected ? "INVALID_NUMBER_DETECTED" : "ERROR";
  out.statistics.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return out;
}

}  // namespace stewart::optimization_detail
