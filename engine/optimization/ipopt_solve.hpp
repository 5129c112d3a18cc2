#pragma once
// Internal to engine/optimization: one Ipopt solve of a SmoothProgram (the
// worst-case motion, a combined excursion) through Ipopt's TNLP interface (MUMPS, limited-memory Hessian). The only
// place that includes Ipopt's headers.

#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "engine/optimization/smooth_program.hpp"
#include "engine/optimization/worst_case.hpp"

namespace stewart::optimization_detail {

struct IpoptSettings {
  int max_iterations = 1000;
  double tolerance = 1e-7;
  double max_wall_time_s = 0.0;         // 0 = none
  double feasibility_tolerance = 1e-6;  // relative, for the best feasible point
  // Stall stop: after stall_iterations iterations, stop ("STALLED", counted
  // as converged) once the best feasible value has improved by no more than
  // stall_tolerance (relative to the larger of the value and the problem's
  // scale) over the last stall_iterations iterations and
  // no iterate of that window reached beyond it by more than that: the value
  // has settled although Ipopt's optimality measure has not (0 = off).
  int stall_iterations = 0;
  double stall_tolerance = 1e-5;
  bool derivative_test = false;
  std::filesystem::path log;  // Ipopt's output file; empty = none
  int print_level = 5;        // of the log file
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int iteration)> on_iteration;
};

struct IpoptOutcome {
  SolveStatistics statistics;
  std::vector<IpoptIterate> history;
  std::vector<double> x;     // Ipopt's final point
  double x_violation = 0.0;  // its relative constraint violation
  // The feasible point (relative violation within the tolerance) with the
  // largest sign * value among all points evaluated; empty if none.
  std::vector<double> best_feasible_x;
  double best_feasible_value = 0.0;  // value there (no sign)
  bool cancelled = false;
};

IpoptOutcome solveWithIpopt(SmoothProgram& problem, const std::vector<double>& x0, const IpoptSettings& settings);

}  // namespace stewart::optimization_detail
