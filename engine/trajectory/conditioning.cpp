#include "engine/trajectory/conditioning.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"

namespace stewart {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Samples x 6: x, y, z, then roll, pitch, yaw.
using Coordinates = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string poseText(const Pose& p) {
  // Appended piece by piece: "(" + std::string inlined into a g++ 12 -Wrestrict false positive.
  std::string text = "(";
  for (int c = 0; c < 6; ++c) {
    if (c > 0) text += ", ";
    text += num(p[c]);
  }
  return text + ")";
}

std::string named(const PoseTrajectory& t) {
  return t.origin.empty() ? std::string("trajectory") : "'" + t.origin + "'";
}

[[noreturn]] void fault(const char* function, std::string parameter, std::string detail) {
  throw ConditioningError(function, std::move(parameter), std::move(detail));
}

// Always-on checks of a trajectory handed to a conditioning function.
void checkTrajectory(const char* function, const PoseTrajectory& t, int min_samples) {
  const std::string who = named(t);
  if (t.times.size() != t.poses.size())
    fault(function, "",
          who + " has " + std::to_string(t.times.size()) + " times but " + std::to_string(t.poses.size()) + " poses");
  if (t.sampleCount() < min_samples)
    fault(
        function, "",
        who + " has " + std::to_string(t.sampleCount()) + " samples, expected at least " + std::to_string(min_samples));
  for (int k = 0; k < t.sampleCount(); ++k) {
    if (!std::isfinite(t.times[k]))
      fault(function, "",
            who + ": time of sample " + std::to_string(k) + " is " + num(t.times[k]) + ", expected finite");
    if (k > 0 && !(t.times[k] > t.times[k - 1]))
      fault(function, "",
            who + ": times must increase strictly, sample " + std::to_string(k) + " at " + num(t.times[k]) +
                " s follows " + num(t.times[k - 1]) + " s");
    if (!t.poses[k].allFinite())
      fault(function, "", who + ": pose of sample " + std::to_string(k) + " is not finite " + poseText(t.poses[k]));
  }
}

// The angle equivalent to `a` (mod 2 pi) nearest to `reference`.
double unwrapNear(double a, double reference) {
  return a + kTwoPi * std::round((reference - a) / kTwoPi);
}

// Coordinates with roll, pitch and yaw unwrapped over time from the first sample.
Coordinates unwrappedCoordinates(const PoseTrajectory& t) {
  const int n = t.sampleCount();
  Coordinates c(n, 6);
  for (int k = 0; k < n; ++k) {
    c.row(k) = t.poses[k].transpose();
    if (k > 0)
      for (int a = 3; a < 6; ++a) c(k, a) = unwrapNear(c(k, a), c(k - 1, a));
  }
  return c;
}

PoseTrajectory fromCoordinates(std::vector<double> times, const Coordinates& c, std::string origin) {
  PoseTrajectory out;
  out.times = std::move(times);
  out.poses.resize(c.rows());
  for (Eigen::Index k = 0; k < c.rows(); ++k) out.poses[k] = c.row(k).transpose();
  out.origin = std::move(origin);
  return out;
}

std::string appendNote(const std::string& origin, const std::string& note) {
  return origin.empty() ? note : origin + " | " + note;
}

// --- Cubic spline -----------------------------------------------------------

// Second derivatives M (n x 6) of the not-a-knot cubic spline through (t, y).
// n >= 4. Rows 1..n-2 are the usual continuity of the first derivative; rows 0
// and n-1 ask the third derivative to be continuous at t[1] and t[n-2].
Coordinates splineSecondDerivatives(const std::vector<double>& t, const Coordinates& y) {
  const int n = static_cast<int>(t.size());
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i];
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(3 * n + 2);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 6);
  entries.emplace_back(0, 0, h[1]);
  entries.emplace_back(0, 1, -(h[0] + h[1]));
  entries.emplace_back(0, 2, h[0]);
  for (int i = 1; i + 1 < n; ++i) {
    entries.emplace_back(i, i - 1, h[i - 1]);
    entries.emplace_back(i, i, 2.0 * (h[i - 1] + h[i]));
    entries.emplace_back(i, i + 1, h[i]);
    rhs.row(i) = 6.0 * ((y.row(i + 1) - y.row(i)) / h[i] - (y.row(i) - y.row(i - 1)) / h[i - 1]);
  }
  entries.emplace_back(n - 1, n - 3, h[n - 2]);
  entries.emplace_back(n - 1, n - 2, -(h[n - 3] + h[n - 2]));
  entries.emplace_back(n - 1, n - 1, h[n - 3]);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) fault("resample", "", "the spline system is singular (times too close?)");
  const Eigen::MatrixXd m = lu.solve(rhs);
  return m;
}

// --- Butterworth biquads ---------------------------------------------------

struct Biquad {
  double b0, b1, b2, a1, a2;
};

// Low-pass Butterworth of even `order` as order/2 sections, bilinear transform
// with the cutoff prewarped: K = tan(pi fc / fs).
std::vector<Biquad> butterworthSections(double cutoff_hz, double sample_rate_hz, int order) {
  const double K = std::tan(kPi * cutoff_hz / sample_rate_hz);
  std::vector<Biquad> sections;
  for (int k = 0; k < order / 2; ++k) {
    const double q = 1.0 / (2.0 * std::cos(kPi * (2 * k + 1) / (2.0 * order)));
    const double a0 = 1.0 + K / q + K * K;
    Biquad s;
    s.b0 = K * K / a0;
    s.b1 = 2.0 * s.b0;
    s.b2 = s.b0;
    s.a1 = 2.0 * (K * K - 1.0) / a0;
    s.a2 = (1.0 - K / q + K * K) / a0;
    sections.push_back(s);
  }
  return sections;
}

// Samples for the slowest pole's impulse-response envelope to fall to 1 %.
int settlingSamples(const std::vector<Biquad>& sections) {
  double r = 0.0;
  for (const Biquad& s : sections) {
    const double disc = s.a1 * s.a1 - 4.0 * s.a2;
    if (disc < 0) {
      r = std::max(r, std::sqrt(s.a2));
    } else {
      const double sq = std::sqrt(disc);
      r = std::max({r, std::abs((-s.a1 + sq) / 2.0), std::abs((-s.a1 - sq) / 2.0)});
    }
  }
  if (r <= 0.0) return 1;
  if (r >= 1.0) return 1 << 30;
  return static_cast<int>(std::ceil(std::log(0.01) / std::log(r)));
}

// Runs the cascade over x in place (direct form II transposed), each section
// starting from its steady state for a constant input x[0] (unit DC gain, so
// every section sees x[0] in steady state).
void runCascade(const std::vector<Biquad>& sections, std::vector<double>& x) {
  if (x.empty()) return;
  const double x0 = x[0];
  for (const Biquad& s : sections) {
    double z1 = (1.0 - s.b0) * x0;
    double z2 = (s.b2 - s.a2) * x0;
    for (double& v : x) {
      const double in = v;
      const double out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
}

// Forward-backward filtering with odd extension of `pad` samples at both ends.
void filtfilt(const std::vector<Biquad>& sections, int pad, std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (int k = pad; k >= 1; --k) ext.push_back(2.0 * x[0] - x[k]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (int k = 1; k <= pad; ++k) ext.push_back(2.0 * x[n - 1] - x[n - 1 - k]);
  runCascade(sections, ext);
  std::reverse(ext.begin(), ext.end());
  runCascade(sections, ext);
  std::reverse(ext.begin(), ext.end());
  std::copy(ext.begin() + pad, ext.begin() + pad + n, x.begin());
}

// --- Scaling ----------------------------------------------------------------

Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 rotationFromVector(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

// Poses of a trajectory scaled about a centre by a factor u.
class ScaledMotion {
 public:
  ScaledMotion(const Model& model, const PoseTrajectory& t, const Pose& centre) : centre_(centre) {
    linear_rpy_ = !model.free_coordinates[kRoll] || !model.free_coordinates[kPitch] || !model.free_coordinates[kYaw];
    const int n = t.sampleCount();
    offsets_.resize(n);
    const Mat3 Rc_t = rotationOf(centre).transpose();
    Coordinates c = unwrappedCoordinates(t);
    for (int a = 3; a < 6 && n > 0; ++a) {
      const double shift = unwrapNear(c(0, a), centre[a]) - c(0, a);
      c.col(a).array() += shift;
    }
    for (int k = 0; k < n; ++k) {
      Vec6& o = offsets_[k];
      o.head<3>() = t.poses[k].head<3>() - centre.head<3>();
      if (linear_rpy_)
        o.tail<3>() = c.row(k).tail<3>().transpose() - centre.tail<3>();
      else
        o.tail<3>() = rotationVector(Rc_t * rotationOf(t.poses[k]));
    }
    Rc_ = rotationOf(centre);
  }

  int size() const { return static_cast<int>(offsets_.size()); }

  Pose at(int k, double u) const {
    const Vec6& o = offsets_[k];
    Pose p;
    p.head<3>() = centre_.head<3>() + u * o.head<3>();
    if (linear_rpy_)
      p.tail<3>() = centre_.tail<3>() + u * o.tail<3>();
    else
      p.tail<3>() = rpyFromRotation(Rc_ * rotationFromVector(u * o.tail<3>()));
    return p;
  }

 private:
  Pose centre_;
  Mat3 Rc_;
  bool linear_rpy_ = false;
  std::vector<Vec6> offsets_;  // position offset, then rotation vector (or rpy offset)
};

// The first limit one sample crosses.
struct SampleFailure {
  TrajectoryViolation::Kind kind = TrajectoryViolation::Kind::Position;  // Position: an IK limit
  int actuator = 0;
  double value = 0.0, limit = 0.0;  // Velocity, Acceleration: the signed rate and the bound on its side
};

// Checks a sampled motion against the limits scaleToFit keeps: every IK limit
// at each sample and, with three samples or more, the actuators' velocity and
// acceleration limits on the three-point differences actuatorTrajectory takes
// (the same weights, so a fitted result passes the limit check of the built
// trajectory). A sample's rates need its stencil, the neighbours at both
// sides (two on one side at the ends), so a check in time order judges sample
// k once the IK of sample k + 1 is known.
class FitCheck {
 public:
  using PoseAt = std::function<Pose(int)>;

  FitCheck(const Model& model, const std::vector<double>& times, int& ik_evaluations)
      : model_(model), times_(times), ik_evaluations_(ik_evaluations) {
    for (const ActuatorLimits& l : model.actuator_limits)
      rates_limited_ = rates_limited_ || l.max_velocity > 0.0 || l.max_acceleration > 0.0;
    rates_limited_ = (rates_limited_ || model.motion_limits.anyRate()) && times.size() >= 3;
  }

  // What fails at sample k of the motion, or nullopt if it fits.
  std::optional<SampleFailure> failureAt(const PoseAt& pose_at, int k) {
    const IkResult ik = solve(pose_at(k));
    if (!ik.withinLimits()) return SampleFailure{};
    if (!rates_limited_) return std::nullopt;
    const int c = threePointWeights(times_, k).centre;
    std::array<VecN, 3> q;
    std::array<Pose, 3> poses;
    for (int j = c - 1; j <= c + 1; ++j) {
      poses[slot(j)] = pose_at(j);
      q[slot(j)] = j == k ? ik.actuators : solve(poses[slot(j)]).actuators;
    }
    return rateFailure(k, q, poses);
  }

  // The earliest failing sample, or -1 if every sample fits.
  int firstFailure(const PoseAt& pose_at) {
    const int n = static_cast<int>(times_.size());
    std::array<VecN, 3> q;       // IK values of the last three samples, by slot()
    std::array<Pose, 3> poses;   // and their poses
    std::array<bool, 3> fits{};  // their IK limits
    for (int k = 0; k < n; ++k) {
      poses[slot(k)] = pose_at(k);
      const IkResult ik = solve(poses[slot(k)]);
      q[slot(k)] = ik.actuators;
      fits[slot(k)] = ik.withinLimits();
      if (!rates_limited_) {
        if (!fits[slot(k)]) return k;
        continue;
      }
      // Samples whose stencil is complete now: 0 and 1 at k = 2, then k - 1, and the last one at the end.
      for (int j = k == 2 ? 0 : k - 1; j <= (k == n - 1 ? k : k - 1); ++j) {
        if (j < 0 || k < 2) continue;
        if (!fits[slot(j)] || rateFailure(j, q, poses)) return j;
      }
    }
    return -1;
  }

 private:
  static int slot(int k) { return k % 3; }

  IkResult solve(const Pose& pose) {
    ++ik_evaluations_;
    return inverseKinematics(model_, pose);
  }

  // The first actuator whose velocity, then acceleration, at sample k exceeds
  // its limit; q holds the stencil's IK values by slot(). NaN rates (a leg that
  // cannot close nearby, reported by its own sample) never fail here.
  std::optional<SampleFailure> rateFailure(int k, const std::array<VecN, 3>& q,
                                           const std::array<Pose, 3>& poses) const {
    const ThreePointWeights w = threePointWeights(times_, k);
    if (auto failure = platformRateFailure(k, w, poses)) return failure;
    const VecN& a = q[slot(w.centre - 1)];
    const VecN& b = q[slot(w.centre)];
    const VecN& c = q[slot(w.centre + 1)];
    for (const auto kind : {TrajectoryViolation::Kind::Velocity, TrajectoryViolation::Kind::Acceleration}) {
      const double* weights = kind == TrajectoryViolation::Kind::Velocity ? w.first : w.second;
      for (int i = 0; i < model_.legCount(); ++i) {
        const ActuatorLimits& l = model_.actuator_limits[i];
        const double bound = kind == TrajectoryViolation::Kind::Velocity ? l.max_velocity : l.max_acceleration;
        if (!(bound > 0.0)) continue;
        const double rate = weights[0] * a[i] + weights[1] * b[i] + weights[2] * c[i];
        if (std::abs(rate) > bound) return SampleFailure{kind, i, rate, std::copysign(bound, rate)};
      }
    }
    return std::nullopt;
  }

  // The first pose coordinate whose velocity, then acceleration (the
  // platform's twist and its derivative) exceeds the model's motion limit.
  std::optional<SampleFailure> platformRateFailure(int k, const ThreePointWeights& w,
                                                   const std::array<Pose, 3>& poses) const {
    const MotionLimits& ml = model_.motion_limits;
    if (!ml.anyRate()) return std::nullopt;
    Twist twist, twist_dot;
    platformMotionFromStencil(w, poses[slot(w.centre - 1)], poses[slot(w.centre)], poses[slot(w.centre + 1)],
                              poses[slot(k)], twist, twist_dot);
    for (int c = 0; c < 6; ++c)
      if (ml.max_velocity[c] > 0.0 && std::abs(twist[c]) > ml.max_velocity[c])
        return SampleFailure{TrajectoryViolation::Kind::PoseVelocity, c, twist[c],
                             std::copysign(ml.max_velocity[c], twist[c])};
    for (int c = 0; c < 6; ++c)
      if (ml.max_acceleration[c] > 0.0 && std::abs(twist_dot[c]) > ml.max_acceleration[c])
        return SampleFailure{TrajectoryViolation::Kind::PoseAcceleration, c, twist_dot[c],
                             std::copysign(ml.max_acceleration[c], twist_dot[c])};
    return std::nullopt;
  }

  const Model& model_;
  const std::vector<double>& times_;
  int& ik_evaluations_;
  bool rates_limited_ = false;
};

// "%.6f" with the unit, and degrees beside radians.
std::string rateText(double value, const std::string& unit, bool rotary) {
  char buf[96];
  if (rotary)
    std::snprintf(buf, sizeof buf, "%.4f %s (%.3f deg%s)", value, unit.c_str(), value * 180.0 / kPi,
                  unit.substr(3).c_str());
  else
    std::snprintf(buf, sizeof buf, "%.6f %s", value, unit.c_str());
  return buf;
}

}  // namespace

PoseTrajectory resample(const PoseTrajectory& trajectory, double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0)
    fault("resample", "rate_hz", "must be positive and finite, got " + num(rate_hz));
  checkTrajectory("resample", trajectory, 2);
  const std::vector<double>& t = trajectory.times;
  const int n = trajectory.sampleCount();
  const double dt = 1.0 / rate_hz;
  const double steps = trajectory.duration() / dt;
  if (!trajectorySamples().accepts(steps))
    fault("resample", "rate_hz",
          refusalText(trajectorySamples(), steps, num(rate_hz) + " Hz over " + num(trajectory.duration()) + " s",
                      "; a lower rate gives fewer samples"));
  const int count = static_cast<int>(std::floor(steps + 1e-9)) + 1;
  const Coordinates y = unwrappedCoordinates(trajectory);

  std::vector<double> times(count);
  for (int k = 0; k < count; ++k) times[k] = t.front() + k * dt;
  Coordinates out(count, 6);

  if (n < 4) {
    // Lagrange polynomial through all samples (linear for 2, parabola for 3).
    for (int k = 0; k < count; ++k) {
      Eigen::Matrix<double, 1, 6> v = Eigen::Matrix<double, 1, 6>::Zero();
      for (int i = 0; i < n; ++i) {
        double w = 1.0;
        for (int j = 0; j < n; ++j)
          if (j != i) w *= (times[k] - t[j]) / (t[i] - t[j]);
        v += w * y.row(i);
      }
      out.row(k) = v;
    }
  } else {
    const Coordinates m = splineSecondDerivatives(t, y);
    int i = 0;
    for (int k = 0; k < count; ++k) {
      const double tk = std::min(times[k], t.back());
      while (i + 2 < n && tk > t[i + 1]) ++i;
      const double h = t[i + 1] - t[i];
      const double a = (t[i + 1] - tk) / h, b = (tk - t[i]) / h;
      out.row(k) = a * y.row(i) + b * y.row(i + 1) +
                   ((a * a * a - a) * m.row(i) + (b * b * b - b) * m.row(i + 1)) * (h * h / 6.0);
    }
  }
  return fromCoordinates(std::move(times), out, appendNote(trajectory.origin, "resampled " + num(rate_hz) + " Hz"));
}

PoseTrajectory lowPassZeroPhase(const PoseTrajectory& trajectory, double cutoff_hz, int order) {
  if (order < 2 || order > 8 || order % 2 != 0)
    fault("lowPassZeroPhase", "order", "must be 2, 4, 6 or 8, got " + std::to_string(order));
  if (!std::isfinite(cutoff_hz) || cutoff_hz <= 0.0)
    fault("lowPassZeroPhase", "cutoff_hz", "must be positive and finite, got " + num(cutoff_hz));
  checkTrajectory("lowPassZeroPhase", trajectory, 3);
  const int n = trajectory.sampleCount();
  const std::vector<double>& t = trajectory.times;
  const double mean_step = (t.back() - t.front()) / (n - 1);
  for (int k = 1; k < n; ++k) {
    const double step = t[k] - t[k - 1];
    if (std::abs(step - mean_step) > 1e-6 * mean_step)
      fault("lowPassZeroPhase", "",
            named(trajectory) + " is not uniformly sampled (step " + num(step) + " s before sample " +
                std::to_string(k) + ", mean step " + num(mean_step) + " s); resample first");
  }
  const double fs = 1.0 / mean_step;
  if (cutoff_hz >= 0.5 * fs)
    fault("lowPassZeroPhase", "cutoff_hz",
          num(cutoff_hz) + " Hz must be below the Nyquist frequency " + num(0.5 * fs) +
              " Hz of its input (sample step " + num(mean_step) + " s)");
  const std::vector<Biquad> sections = butterworthSections(cutoff_hz, fs, order);
  const int settle = settlingSamples(sections);
  const int pad = static_cast<int>(std::min<long long>(n - 1, 3LL * settle));

  Coordinates c = unwrappedCoordinates(trajectory);
  std::vector<double> column(n);
  for (int a = 0; a < 6; ++a) {
    for (int k = 0; k < n; ++k) column[k] = c(k, a);
    filtfilt(sections, pad, column);
    for (int k = 0; k < n; ++k) c(k, a) = column[k];
  }
  return fromCoordinates(trajectory.times, c,
                         appendNote(trajectory.origin, "low-pass " + num(cutoff_hz) + " Hz order " +
                                                           std::to_string(order) + " zero-phase"));
}

PoseTrajectory removeMean(const PoseTrajectory& trajectory, const Pose& centre) {
  if (!centre.allFinite()) fault("removeMean", "centre", "pose is not finite " + poseText(centre));
  checkTrajectory("removeMean", trajectory, 1);
  Coordinates c = unwrappedCoordinates(trajectory);
  const Eigen::Matrix<double, 1, 6> mean = c.colwise().mean();
  c.rowwise() += centre.transpose() - mean;
  return fromCoordinates(trajectory.times, c, appendNote(trajectory.origin, "mean removed"));
}

PoseTrajectory removeTrend(const PoseTrajectory& trajectory, const std::optional<Pose>& centre) {
  if (centre && !centre->allFinite()) fault("removeTrend", "centre", "pose is not finite " + poseText(*centre));
  checkTrajectory("removeTrend", trajectory, 2);
  const int n = trajectory.sampleCount();
  Coordinates c = unwrappedCoordinates(trajectory);
  const Eigen::Map<const Eigen::VectorXd> t(trajectory.times.data(), n);
  const double t_mean = t.mean();
  const Eigen::VectorXd dt = t.array() - t_mean;
  const double stt = dt.squaredNorm();
  const Eigen::Matrix<double, 1, 6> mean = c.colwise().mean();
  for (int a = 0; a < 6; ++a) {
    const double slope = dt.dot(c.col(a).array().matrix() - Eigen::VectorXd::Constant(n, mean[a])) / stt;
    const double level = centre ? (*centre)[a] : mean[a];
    c.col(a) = (c.col(a).array() - mean[a] - slope * dt.array() + level).matrix();
  }
  return fromCoordinates(trajectory.times, c, appendNote(trajectory.origin, "trend removed"));
}

PoseTrajectory crop(const PoseTrajectory& trajectory, double t_begin, double t_end, bool rebase_time) {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || t_begin > t_end)
    fault(
        "crop", "",
        "window [t_begin, t_end] = [" + num(t_begin) + ", " + num(t_end) + "] s must be finite with t_begin <= t_end");
  checkTrajectory("crop", trajectory, 1);
  const std::vector<double>& t = trajectory.times;
  const double tol = 1e-9 * std::max({1.0, std::abs(t.front()), std::abs(t.back())});
  if (t_end < t.front() - tol || t_begin > t.back() + tol)
    fault("crop", "",
          "window [" + num(t_begin) + ", " + num(t_end) + "] s lies outside the data [" + num(t.front()) + ", " +
              num(t.back()) + "] s of " + named(trajectory));
  PoseTrajectory out;
  for (int k = 0; k < trajectory.sampleCount(); ++k) {
    if (t[k] >= t_begin - tol && t[k] <= t_end + tol) {
      out.times.push_back(t[k]);
      out.poses.push_back(trajectory.poses[k]);
    }
  }
  if (out.times.empty())
    fault("crop", "", "window [" + num(t_begin) + ", " + num(t_end) + "] s holds no sample of " + named(trajectory));
  if (rebase_time) {
    const double t0 = out.times.front();
    for (double& v : out.times) v -= t0;
  }
  out.origin = appendNote(trajectory.origin, "cropped to [" + num(t_begin) + ", " + num(t_end) + "] s");
  return out;
}

std::string ScaleToFitResult::bindingKind() const {
  if (binding) return "position";
  if (rate_binding) return trajectoryViolationKindName(rate_binding->kind);
  return "";
}

std::string ScaleToFitResult::describeBinding() const {
  if (binding) return binding->describe();
  if (!rate_binding) return "";
  const TrajectoryViolation& v = *rate_binding;
  const bool rotary = v.unit.rfind("rad", 0) == 0;
  return v.subject() + " " + trajectoryViolationKindName(v.kind) + " " + rateText(v.value, v.unit, rotary) +
         " beyond +-" + rateText(std::abs(v.limit), v.unit, rotary);
}

namespace {

// Fills the binding of `result` from what fails at sample k of the motion scaled by u.
void describeBindingAt(const Model& model, const ScaledMotion& motion, const std::vector<double>& times, double u,
                       int k, const SampleFailure& failure, ScaleToFitResult& result) {
  result.binding_sample = k;
  result.binding_time = times[k];
  if (failure.kind == TrajectoryViolation::Kind::Position) {
    const IkResult ik = inverseKinematics(model, motion.at(k, u));
    ++result.ik_evaluations;
    if (!ik.violations.empty()) result.binding = ik.violations.front();
    return;
  }
  TrajectoryViolation v;
  v.time = v.end_time = times[k];
  v.actuator = failure.actuator;
  v.kind = failure.kind;
  v.value = failure.value;
  v.limit = failure.limit;
  v.margin = std::abs(failure.limit) - std::abs(failure.value);
  v.samples = 1;
  const bool velocity =
      failure.kind == TrajectoryViolation::Kind::Velocity || failure.kind == TrajectoryViolation::Kind::PoseVelocity;
  const std::string base =
      TrajectoryViolation::isMotionLimit(failure.kind) ? (failure.actuator >= 3 ? "rad" : "m") : model.actuatorUnit();
  v.unit = base + (velocity ? "/s" : "/s^2");
  result.rate_binding = v;
}

}  // namespace

ScaleToFitResult scaleToFit(const Model& model, const PoseTrajectory& trajectory, const Pose& centre, double margin,
                            double tolerance) {
  if (!std::isfinite(margin) || margin < 0.0)
    fault("scaleToFit", "margin", "must be finite and >= 0, got " + num(margin));
  if (!std::isfinite(tolerance) || tolerance <= 0.0 || tolerance > 0.01)
    fault("scaleToFit", "tolerance", "must be in (0, 0.01], got " + num(tolerance));
  if (!centre.allFinite()) fault("scaleToFit", "centre", "pose is not finite " + poseText(centre));
  checkTrajectory("scaleToFit", trajectory, 1);
  {
    const IkResult ik = inverseKinematics(model, centre);
    if (!ik.withinLimits()) {
      std::string what = ik.violations.empty() ? std::string("a leg cannot close") : ik.violations.front().describe();
      fault("scaleToFit", "", "centre pose " + poseText(centre) + " violates a limit of '" + model.name + "': " + what);
    }
  }

  ScaleToFitResult result;
  const ScaledMotion motion(model, trajectory, centre);
  const int n = motion.size();
  FitCheck check(model, trajectory.times, result.ik_evaluations);
  int hint = 0;  // the sample that failed last: checked first, as it most likely fails again
  auto firstFailure = [&](double u, bool in_time_order) -> int {
    const FitCheck::PoseAt scaled = [&](int k) { return motion.at(k, u); };
    if (!in_time_order && check.failureAt(scaled, hint)) return hint;
    const int k = check.firstFailure(scaled);
    if (k >= 0) hint = k;
    return k;
  };
  // The binding limit: what fails first at a scale just above the fit.
  auto bind = [&](double u) {
    const int k = firstFailure(u, true);
    if (k < 0) return;  // u is known to fail, so a sample does; kept safe all the same
    const FitCheck::PoseAt scaled = [&](int j) { return motion.at(j, u); };
    describeBindingAt(model, motion, trajectory.times, u, k, check.failureAt(scaled, k).value_or(SampleFailure{}),
                      result);
  };

  const double u_max = 1.0 + margin;
  // s = 1 when the input itself and the motion enlarged by (1 + margin) fit.
  const bool input_fits = check.firstFailure([&](int k) { return trajectory.poses[k]; }) < 0;
  if (input_fits && firstFailure(u_max, false) < 0) {
    result.trajectory = trajectory;
    result.scale = 1.0;
    result.samples_checked = n;
    return result;
  }

  double hi = input_fits ? u_max : 1.0;  // a scale known to fail
  for (;;) {
    double lo = 0.0;  // the centre fits
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      if (firstFailure(mid, false) < 0)
        lo = mid;
      else
        hi = mid;
    }
    if (lo <= 0.0) {
      bind(hi);
      fault("scaleToFit", "",
            "no positive scale fits " + named(trajectory) + " about centre " + poseText(centre) +
                " (the centre lies on a limit): sample " + std::to_string(result.binding_sample) + ": " +
                (result.bindingKind().empty() ? std::string("a leg cannot close") : result.describeBinding()));
    }
    const double s = lo / u_max;
    // Verification of the monotone assumption: the result itself must fit too
    // (lo was verified over every sample when the bisection accepted it).
    if (margin == 0.0 || firstFailure(s, true) < 0) {
      bind(hi);
      result.scale = s;
      result.samples_checked = n;
      break;
    }
    hi = s;  // not monotone: a smaller scale failed; search below it
  }

  PoseTrajectory& out = result.trajectory;
  out.times = trajectory.times;
  out.poses.resize(n);
  for (int k = 0; k < n; ++k) {
    Pose p = motion.at(k, result.scale);
    const Pose& previous = k == 0 ? centre : out.poses[k - 1];
    for (int a = 3; a < 6; ++a) p[a] = unwrapNear(p[a], previous[a]);
    out.poses[k] = p;
  }
  out.origin = appendNote(trajectory.origin, "scaled by " + num(result.scale) + " to fit limits");
  return result;
}

}  // namespace stewart
