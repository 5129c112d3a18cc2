// Forward kinematics: Newton's method on the free pose coordinates, and the
// search for every real assembly mode by many seeded, damped solves.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "engine/core/fast_math.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/leg_closure.hpp"

namespace stewart {

namespace {

using MatNN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

// Leg-closure residuals and their derivatives with respect to the free pose
// coordinates, for N legs and N free coordinates known at compile time (the
// Newton loop runs with fixed-size matrices: no allocation, unrolled solves).
template <int N>
struct Closure {
  Eigen::Matrix<double, N, 1> r;
  Eigen::Matrix<double, N, N> Jc;
  double max_abs = 0.0;  // largest |r_i|; infinity when one is NaN, so a NaN step never looks like progress
};

template <int N>
void evaluate(const Model& model, const Pose& x, const VecN& q, Closure<N>& c) {
  // R and the angular-velocity map E share one set of sines and cosines.
  double sr, cr, sp, cp, sy, cy;
  fastSinCos(x[kRoll], sr, cr);
  fastSinCos(x[kPitch], sp, cp);
  fastSinCos(x[kYaw], sy, cy);
  const Mat3 R = rotationFromSinCos(sr, cr, sp, cp, sy, cy);
  Mat3 E;
  E << cy * cp, -sy, 0, sy * cp, cy, 0, -sp, 0, 1;
  const Vec3 t = x.head<3>();
  int free_idx[6];
  int nfree = 0;
  for (int k = 0; k < 6; ++k)
    if (model.free_coordinates[k]) free_idx[nfree++] = k;
  c.max_abs = 0.0;
  for (int i = 0; i < N; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 rp = R * leg.platform;
    const Vec3 s = t + rp - detail::lowerJoint(model, leg, q[i]);
    const double len = s.norm();
    c.r[i] = len - (model.isRotary() ? leg.rod_length : q[i]);
    const double error = std::abs(c.r[i]);
    if (!(error <= c.max_abs)) c.max_abs = std::isnan(error) ? std::numeric_limits<double>::infinity() : error;
    const Vec3 n_hat = s / len;
    // d r / d(rpy) = (rp x n_hat)^T E
    const Vec3 m = E.transpose() * rp.cross(n_hat);
    double row[6] = {n_hat.x(), n_hat.y(), n_hat.z(), m.x(), m.y(), m.z()};
    for (int k = 0; k < N; ++k) c.Jc(i, k) = row[free_idx[k]];
  }
}

template <int N>
void addToFree(const Model& model, Pose& x, const Eigen::Matrix<double, N, 1>& delta) {
  int k = 0;
  for (int c = 0; c < 6; ++c)
    if (model.free_coordinates[c]) x[c] += delta[k++];
}

Pose zeroFixed(const Model& model, Pose x) {
  for (int c = 0; c < 6; ++c)
    if (!model.free_coordinates[c]) x[c] = 0.0;
  return x;
}

// Roll and yaw back to (-pi, pi], pitch to [-pi/2, pi/2] via the rotation matrix.
Pose normalizeAngles(const Model& model, Pose x) {
  if (model.dof() == 6) {
    x.tail<3>() = rpyFromRotation(rotationOf(x));
  } else {
    x[kRoll] = wrapAngle(x[kRoll]);
    x[kPitch] = wrapAngle(x[kPitch]);
    x[kYaw] = wrapAngle(x[kYaw]);
  }
  return x;
}

// Solves A x = b by Gaussian elimination with partial pivoting, written out for
// the fixed sizes used here (Eigen's PartialPivLU runs its generic blocked code
// even for 6x6 and costs more than the rest of a Newton step). Returns false if
// a pivot falls below 1e-13 of the largest one: the Jacobian is singular.
template <int N>
bool solveLinear(Eigen::Matrix<double, N, N> A, Eigen::Matrix<double, N, 1> b, Eigen::Matrix<double, N, 1>& x) {
  double largest = 0.0;
  for (int col = 0; col < N; ++col) {
    int pivot = col;
    for (int row = col + 1; row < N; ++row)
      if (std::abs(A(row, col)) > std::abs(A(pivot, col))) pivot = row;
    if (pivot != col) {
      A.row(col).swap(A.row(pivot));
      std::swap(b[col], b[pivot]);
    }
    const double p = A(col, col);
    largest = std::max(largest, std::abs(p));
    if (!(std::abs(p) > 1e-13 * largest)) return false;
    for (int row = col + 1; row < N; ++row) {
      const double f = A(row, col) / p;
      for (int k = col + 1; k < N; ++k) A(row, k) -= f * A(col, k);
      b[row] -= f * b[col];
    }
  }
  for (int row = N - 1; row >= 0; --row) {
    double sum = b[row];
    for (int k = row + 1; k < N; ++k) sum -= A(row, k) * x[k];
    x[row] = sum / A(row, row);
  }
  return true;
}

// Largest closure error accepted per leg (FkOptions::tolerance): relative to
// the length the leg must reach, never below tolerance * 1 m.
template <int N>
Eigen::Matrix<double, N, 1> legTolerances(const Model& model, const VecN& q, double tolerance) {
  Eigen::Matrix<double, N, 1> tol;
  for (int i = 0; i < N; ++i)
    tol[i] = tolerance * std::max(1.0, std::abs(model.isRotary() ? model.legs[i].rod_length : q[i]));
  return tol;
}

// Every leg closed within its tolerance; false if an error is NaN.
template <int N>
bool allClosed(const Closure<N>& c, const Eigen::Matrix<double, N, 1>& tol) {
  for (int i = 0; i < N; ++i)
    if (!(std::abs(c.r[i]) <= tol[i])) return false;
  return true;
}

// Newton's method with backtracking when a full step makes the closure worse.
template <int N>
FkResult newton(const Model& model, const VecN& q, const Pose& guess, const FkOptions& options) {
  FkResult result;
  Pose x = zeroFixed(model, guess);
  Closure<N> c, trial;
  const Eigen::Matrix<double, N, 1> tol = legTolerances<N>(model, q, options.tolerance);
  evaluate(model, x, q, c);
  int it = 0;
  for (;; ++it) {
    if (allClosed<N>(c, tol)) {
      result.status = FkStatus::Converged;
      break;
    }
    if (it == options.max_iterations) {
      result.status = FkStatus::MaxIterations;
      break;
    }
    Eigen::Matrix<double, N, 1> delta;
    if (!solveLinear<N>(c.Jc, -c.r, delta)) {
      result.status = FkStatus::Singular;
      break;
    }
    double step = 1.0;
    Pose x_trial;
    for (int halvings = 0; halvings < 12; ++halvings, step *= 0.5) {
      x_trial = x;
      addToFree<N>(model, x_trial, step * delta);
      evaluate(model, x_trial, q, trial);
      if (trial.max_abs < c.max_abs) break;
    }
    x = x_trial;
    std::swap(c, trial);
  }
  result.pose = normalizeAngles(model, x);
  result.iterations = it;
  result.residual = c.max_abs;
  return result;
}

bool legsClosable(const VecN& q) {
  return q.allFinite();
}

}  // namespace

const char* fkStatusName(FkStatus s) {
  switch (s) {
    case FkStatus::Converged:
      return "converged";
    case FkStatus::MaxIterations:
      return "max_iterations";
    case FkStatus::Singular:
      return "singular";
    case FkStatus::Unreachable:
      return "unreachable";
  }
  return "?";
}

FkResult forwardKinematics(const Model& model, const VecN& q, const Pose& guess, const FkOptions& options) {
  if (q.size() != model.legCount() || !legsClosable(q)) {
    FkResult result;
    result.status = FkStatus::Unreachable;
    result.pose = guess;
    result.residual = std::numeric_limits<double>::infinity();
    return result;
  }
  assert(model.dof() == model.legCount());
  return model.legCount() == 6 ? newton<6>(model, q, guess, options) : newton<3>(model, q, guess, options);
}

namespace {

// Distance between two poses: position distance [m] plus rotation angle [rad].
double poseDistance(const Pose& a, const Pose& b) {
  const Mat3 dR = rotationOf(a).transpose() * rotationOf(b);
  const double angle = std::acos(std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0));
  return (a.head<3>() - b.head<3>()).norm() + angle;
}

// Upper bound of the distance between the base and platform frame origins.
double reach(const Model& model, const VecN& q) {
  double max_b = 0, max_p = 0, max_leg = 0;
  for (int i = 0; i < model.legCount(); ++i) {
    const Leg& leg = model.legs[i];
    max_b = std::max(max_b, leg.base.norm());
    max_p = std::max(max_p, leg.platform.norm());
    max_leg = std::max(max_leg, model.isRotary() ? leg.crank_length + leg.rod_length : q[i]);
  }
  return max_b + max_p + max_leg;
}

Pose randomSeed(const Model& model, double bound, bool upper_half, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Pose x = Pose::Zero();
  x[kX] = bound * unit(rng);
  x[kY] = bound * unit(rng);
  x[kZ] = upper_half ? bound * 0.5 * (unit(rng) + 1.0) : bound * unit(rng);
  if (model.dof() == 6) {
    // Uniform rotation from a normalised 4-D Gaussian (a uniform quaternion).
    std::normal_distribution<double> gauss;
    Eigen::Quaterniond qr(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    x.tail<3>() = rpyFromRotation(qr.normalized().toRotationMatrix());
  } else {
    x[kRoll] = std::numbers::pi * unit(rng);
    x[kPitch] = std::numbers::pi * unit(rng);
    x[kYaw] = std::numbers::pi * unit(rng);
  }
  return zeroFixed(model, x);
}

// Levenberg-Marquardt from a far-away seed; returns true when the closure is
// below `tolerance` (the caller polishes with Newton).
template <int N>
bool dampedSolve(const Model& model, const VecN& q, Pose& x, double tolerance) {
  using MatNN = Eigen::Matrix<double, N, N>;
  using VecNN = Eigen::Matrix<double, N, 1>;
  Closure<N> c, trial;
  evaluate(model, x, q, c);
  double cost = c.r.squaredNorm();
  double lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    if (c.max_abs <= tolerance) return true;
    const MatNN JtJ = c.Jc.transpose() * c.Jc;
    const VecNN g = c.Jc.transpose() * c.r;
    MatNN A = JtJ;
    A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-12).matrix();
    VecNN delta;
    if (!solveLinear<N>(A, -g, delta)) return false;
    Pose x_trial = x;
    addToFree<N>(model, x_trial, delta);
    evaluate(model, x_trial, q, trial);
    const double trial_cost = trial.r.squaredNorm();
    if (trial_cost < cost) {
      x = x_trial;
      std::swap(c, trial);
      cost = trial_cost;
      lambda = std::max(lambda / 5.0, 1e-12);
    } else {
      lambda *= 4.0;
      if (lambda > 1e12) return false;
    }
  }
  return c.max_abs <= tolerance;
}

}  // namespace

std::vector<AssemblyMode> allAssemblyModes(const Model& model, const VecN& q, const AssemblyModeOptions& options) {
  std::vector<AssemblyMode> modes;
  if (q.size() != model.legCount() || !legsClosable(q)) return modes;
  std::mt19937_64 rng(options.random_seed);
  const double bound = reach(model, q);
  FkOptions polish;
  polish.tolerance = std::min(options.residual_tolerance, 1e-12);
  polish.max_iterations = 20;
  for (int s = 0; s < options.seeds; ++s) {
    Pose x = randomSeed(model, bound, options.upper_half_only, rng);
    const bool solved = model.legCount() == 6 ? dampedSolve<6>(model, q, x, 1e-6) : dampedSolve<3>(model, q, x, 1e-6);
    if (!solved) continue;
    const FkResult fk = forwardKinematics(model, q, x, polish);
    if (fk.residual > options.residual_tolerance) continue;
    if (options.upper_half_only && fk.pose[kZ] <= 0.0) continue;
    const bool known = std::any_of(modes.begin(), modes.end(), [&](const AssemblyMode& m) {
      return poseDistance(m.pose, fk.pose) < options.distance_tolerance;
    });
    if (known) continue;
    std::vector<LimitViolation> violations;
    detail::appendLimitViolations(model, fk.pose, q, violations);
    modes.push_back({fk.pose, fk.residual, violations.empty()});
  }
  std::sort(modes.begin(), modes.end(), [&](const AssemblyMode& a, const AssemblyMode& b) {
    return poseDistance(a.pose, model.home) < poseDistance(b.pose, model.home);
  });
  return modes;
}

}  // namespace stewart
