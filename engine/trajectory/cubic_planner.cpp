// Clamped cubic spline per actuator, in the segment form of paper 001.

#include "engine/trajectory/cubic_planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

void checkKnots(std::span<const double> times, const Eigen::MatrixXd& values) {
  if (times.size() < 2) {
    throw InputError("cubic plan: needs at least 2 knot times, got " + std::to_string(times.size()));
  }
  if (static_cast<Eigen::Index>(times.size()) != values.rows()) {
    throw InputError("cubic plan: " + std::to_string(times.size()) + " knot times but " +
                     std::to_string(values.rows()) + " rows of values");
  }
  if (values.cols() < 1 || values.cols() > VecN::MaxRowsAtCompileTime) {
    throw InputError("cubic plan: " + std::to_string(values.cols()) + " actuator columns, expected 1 to " +
                     std::to_string(VecN::MaxRowsAtCompileTime));
  }
  for (size_t j = 0; j < times.size(); ++j) {
    std::ostringstream msg;
    if (!std::isfinite(times[j])) {
      msg << "cubic plan: knot time [" << j << "] = " << times[j] << " is not finite";
      throw InputError(msg.str());
    }
    if (j > 0 && !(times[j] > times[j - 1])) {
      msg << "cubic plan: knot time [" << j << "] = " << times[j] << " s is not greater than time [" << j - 1
          << "] = " << times[j - 1] << " s (times must be strictly increasing)";
      throw InputError(msg.str());
    }
  }
  for (Eigen::Index j = 0; j < values.rows(); ++j) {
    for (Eigen::Index i = 0; i < values.cols(); ++i) {
      if (!std::isfinite(values(j, i))) {
        std::ostringstream msg;
        msg << "cubic plan: value at knot " << j << ", actuator " << i << " is " << values(j, i)
            << " (expected a finite number)";
        throw InputError(msg.str());
      }
    }
  }
}

}  // namespace

CubicJointPlan CubicJointPlan::fit(std::span<const double> times, const Eigen::MatrixXd& values) {
  checkKnots(times, values);
  const int m = static_cast<int>(times.size()) - 1;  // segments
  const int n = static_cast<int>(values.cols());
  CubicJointPlan plan;
  plan.actuators_ = n;
  plan.times_.assign(times.begin(), times.end());
  plan.coef_.assign(static_cast<size_t>(m) * n * 4, 0.0);

  // Unknowns: the second derivatives M_0..M_m at the knots. Rows:
  //   2 h_0 M_0 + h_0 M_1                                 = 6 (d_0 - 0)
  //   h_{j-1} M_{j-1} + 2 (h_{j-1} + h_j) M_j + h_j M_{j+1} = 6 (d_j - d_{j-1})
  //   h_{m-1} M_{m-1} + 2 h_{m-1} M_m                     = 6 (0 - d_{m-1})
  // with d_j the chord slope of segment j; the zeros are the end slopes. The
  // matrix is the same for every actuator, so its forward sweep is done once.
  std::vector<double> h(m), c_prime(m + 1), inv_denom(m + 1);
  for (int j = 0; j < m; ++j) h[j] = times[j + 1] - times[j];
  auto sub = [&](int j) { return j == 0 ? 0.0 : h[j - 1]; };
  auto diag = [&](int j) { return 2.0 * ((j > 0 ? h[j - 1] : 0.0) + (j < m ? h[j] : 0.0)); };
  auto super = [&](int j) { return j < m ? h[j] : 0.0; };
  for (int j = 0; j <= m; ++j) {
    const double denom = diag(j) - (j > 0 ? sub(j) * c_prime[j - 1] : 0.0);
    inv_denom[j] = 1.0 / denom;
    c_prime[j] = super(j) * inv_denom[j];
  }

  std::vector<double> slope(m), rhs(m + 1), M(m + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) slope[j] = (values(j + 1, i) - values(j, i)) / h[j];
    for (int j = 0; j <= m; ++j) {
      const double right = j < m ? slope[j] : 0.0;
      const double left = j > 0 ? slope[j - 1] : 0.0;
      const double r = 6.0 * (right - left);
      rhs[j] = (r - (j > 0 ? sub(j) * rhs[j - 1] : 0.0)) * inv_denom[j];
    }
    M[m] = rhs[m];
    for (int j = m - 1; j >= 0; --j) M[j] = rhs[j] - c_prime[j] * M[j + 1];
    for (int j = 0; j < m; ++j) {
      double* a = &plan.coef_[(static_cast<size_t>(j) * n + i) * 4];
      a[0] = values(j, i);
      a[1] = slope[j] - h[j] * (2.0 * M[j] + M[j + 1]) / 6.0;
      a[2] = 0.5 * M[j];
      a[3] = (M[j + 1] - M[j]) / (6.0 * h[j]);
    }
  }
  return plan;
}

int CubicJointPlan::segmentAt(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int j = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(j, 0, segmentCount() - 1);
}

void CubicJointPlan::evaluateSegment(int segment, double t, VecN& q, VecN& qd, VecN& qdd) const {
  q.resize(actuators_);
  qd.resize(actuators_);
  qdd.resize(actuators_);
  const double dt = t - times_[segment];
  const double* a = &coef_[static_cast<size_t>(segment) * actuators_ * 4];
  for (int i = 0; i < actuators_; ++i, a += 4) {
    q[i] = a[0] + dt * (a[1] + dt * (a[2] + dt * a[3]));
    qd[i] = a[1] + dt * (2.0 * a[2] + 3.0 * dt * a[3]);
    qdd[i] = 2.0 * a[2] + 6.0 * dt * a[3];
  }
}

// Outside the knots: at rest at the nearer end value.
void CubicJointPlan::holdEnd(double t, VecN& q, VecN& qd, VecN& qdd) const {
  if (t < startTime()) {
    evaluateSegment(0, startTime(), q, qd, qdd);
  } else {
    evaluateSegment(segmentCount() - 1, endTime(), q, qd, qdd);
  }
  qd.setZero();
  qdd.setZero();
}

void CubicJointPlan::evaluate(double t, VecN& q, VecN& qd, VecN& qdd) const {
  if (t < startTime() || t > endTime()) {
    holdEnd(t, q, qd, qdd);
    return;
  }
  evaluateSegment(segmentAt(t), t, q, qd, qdd);
}

void CubicJointPlan::Sampler::evaluate(double t, VecN& q, VecN& qd, VecN& qdd) {
  const CubicJointPlan& p = *plan_;
  if (t < p.startTime() || t > p.endTime()) {
    p.holdEnd(t, q, qd, qdd);
    return;
  }
  if (t < p.times_[segment_]) segment_ = p.segmentAt(t);
  const int last = p.segmentCount() - 1;
  while (segment_ < last && t >= p.times_[segment_ + 1]) ++segment_;
  p.evaluateSegment(segment_, t, q, qd, qdd);
}

void CubicJointPlan::sample(std::span<const double> times, Eigen::MatrixXd& q, Eigen::MatrixXd& qd,
                            Eigen::MatrixXd& qdd) const {
  const auto rows = static_cast<Eigen::Index>(times.size());
  q.resize(rows, actuators_);
  qd.resize(rows, actuators_);
  qdd.resize(rows, actuators_);
  // The segment walk of Sampler, writing straight into the matrices (no VecN copies).
  Sampler sampler(*this);
  VecN a, b, c;
  int segment = 0;
  const int last = segmentCount() - 1;
  for (Eigen::Index k = 0; k < rows; ++k) {
    const double t = times[k];
    if (t < startTime() || t > endTime()) {
      sampler.evaluate(t, a, b, c);
      q.row(k) = a.transpose();
      qd.row(k) = b.transpose();
      qdd.row(k) = c.transpose();
      continue;
    }
    if (t < times_[segment]) segment = segmentAt(t);
    while (segment < last && t >= times_[segment + 1]) ++segment;
    const double dt = t - times_[segment];
    const double* p = &coef_[static_cast<size_t>(segment) * actuators_ * 4];
    for (int i = 0; i < actuators_; ++i, p += 4) {
      q(k, i) = p[0] + dt * (p[1] + dt * (p[2] + dt * p[3]));
      qd(k, i) = p[1] + dt * (2.0 * p[2] + 3.0 * dt * p[3]);
      qdd(k, i) = 2.0 * p[2] + 6.0 * dt * p[3];
    }
  }
}

Eigen::MatrixXd CubicJointPlan::coefficients(int actuator) const {
  const int m = segmentCount();
  Eigen::MatrixXd out(m, 4);
  for (int j = 0; j < m; ++j) {
    const double* a = &coef_[(static_cast<size_t>(j) * actuators_ + actuator) * 4];
    for (int k = 0; k < 4; ++k) out(j, k) = a[k];
  }
  return out;
}

}  // namespace stewart
