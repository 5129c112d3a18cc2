#include "engine/optimization/worst_case_wire.hpp"

#include <stdexcept>

#include "engine/core/process_pool.hpp"

namespace stewart::optimization_detail {
namespace {

void putMatrix(ByteWriter& w, const Eigen::MatrixXd& m) {
  w.put(static_cast<std::int64_t>(m.rows()));
  w.put(static_cast<std::int64_t>(m.cols()));
  w.put(std::vector<double>(m.data(), m.data() + m.size()));
}

Eigen::MatrixXd matrix(ByteReader& r) {
  const auto rows = r.integer(), cols = r.integer();
  const std::vector<double> values = r.reals();
  if (static_cast<std::int64_t>(values.size()) != rows * cols) throw std::logic_error("decodeRun: matrix size");
  return Eigen::Map<const Eigen::MatrixXd>(values.data(), rows, cols);
}

void putStatistics(ByteWriter& w, const SolveStatistics& s) {
  w.put(s.status);
  w.put(s.converged);
  w.put(s.iterations);
  w.put(s.objective_evaluations);
  w.put(s.gradient_evaluations);
  w.put(s.constraint_evaluations);
  w.put(s.jacobian_evaluations);
  w.put(s.wall_time_s);
}

SolveStatistics statistics(ByteReader& r) {
  SolveStatistics s;
  s.status = r.text();
  s.converged = r.flag();
  s.iterations = static_cast<int>(r.integer());
  s.objective_evaluations = static_cast<int>(r.integer());
  s.gradient_evaluations = static_cast<int>(r.integer());
  s.constraint_evaluations = static_cast<int>(r.integer());
  s.jacobian_evaluations = static_cast<int>(r.integer());
  s.wall_time_s = r.real();
  return s;
}

void putLimits(ByteWriter& w, const LimitCheck& l) {
  w.put(l.max_relative_violation);
  w.put(l.worst);
  w.put(l.path_violation_times);
  w.put(static_cast<std::int64_t>(l.active.size()));
  for (const ActiveLimit& a : l.active) {
    w.put(a.motor);
    w.put(a.limit);
    w.put(a.first_s);
    w.put(a.last_s);
    w.put(a.fraction);
    w.put(a.at_peak);
  }
}

LimitCheck limits(ByteReader& r) {
  LimitCheck l;
  l.max_relative_violation = r.real();
  l.worst = r.text();
  l.path_violation_times = r.reals();
  for (auto n = r.integer(); n > 0; --n) {
    ActiveLimit a;
    a.motor = r.text();
    a.limit = r.text();
    a.first_s = r.real();
    a.last_s = r.real();
    a.fraction = r.real();
    a.at_peak = r.flag();
    l.active.push_back(std::move(a));
  }
  return l;
}

}  // namespace

std::string encodeRun(const WorstCaseRun& run) {
  ByteWriter w;
  w.put(run.start);
  w.put(run.sign);
  w.put(run.peak_instant_s);
  putStatistics(w, run.solve);
  w.put(static_cast<std::int64_t>(run.history.size()));
  for (const IpoptIterate& it : run.history) {
    w.put(it.iteration);
    w.put(it.objective);
    w.put(it.primal_infeasibility);
    w.put(it.dual_infeasibility);
    w.put(it.barrier);
    w.put(it.step);
  }
  w.put(run.refinements);
  w.put(run.peak_moves);
  w.put(run.constraint_samples);
  w.put(run.best_iterate);
  w.put(run.feasible);
  w.put(run.optimiser_value);
  w.put(run.peak_value);
  w.put(run.peak_time_s);
  putLimits(w, run.limits);
  putMatrix(w, run.control);
  return w.bytes();
}

WorstCaseRun decodeRun(const std::string& bytes) {
  ByteReader r(bytes);
  WorstCaseRun run;
  run.start = static_cast<int>(r.integer());
  run.sign = static_cast<int>(r.integer());
  run.peak_instant_s = r.real();
  run.solve = statistics(r);
  for (auto n = r.integer(); n > 0; --n) {
    IpoptIterate it;
    it.iteration = static_cast<int>(r.integer());
    it.objective = r.real();
    it.primal_infeasibility = r.real();
    it.dual_infeasibility = r.real();
    it.barrier = r.real();
    it.step = r.real();
    run.history.push_back(it);
  }
  run.refinements = static_cast<int>(r.integer());
  run.peak_moves = static_cast<int>(r.integer());
  run.constraint_samples = static_cast<int>(r.integer());
  run.best_iterate = r.flag();
  run.feasible = r.flag();
  run.optimiser_value = r.real();
  run.peak_value = r.real();
  run.peak_time_s = r.real();
  run.limits = limits(r);
  run.control = matrix(r);
  if (!r.done()) throw std::logic_error("decodeRun: bytes left over");
  return run;
}

}  // namespace stewart::optimization_detail
