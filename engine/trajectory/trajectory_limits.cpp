// Interval-wise limit checks of sampled trajectories.

#include "engine/trajectory/trajectory_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <tuple>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart {

using Kind = TrajectoryViolation::Kind;

const char* trajectoryViolationKindName(Kind kind) {
  switch (kind) {
    case Kind::Position:
      return "position";
    case Kind::Velocity:
      return "velocity";
    case Kind::Acceleration:
      return "acceleration";
    case Kind::LowerCone:
      return "lower_cone";
    case Kind::UpperCone:
      return "upper_cone";
    case Kind::Unreachable:
      return "unreachable";
    case Kind::PoseRange:
      return "pose_range";
    case Kind::PoseVelocity:
      return "pose_velocity";
    case Kind::PoseAcceleration:
      return "pose_acceleration";
    case Kind::ConditionNumber:
      return "condition_number";
  }
  return "?";
}

std::string TrajectoryViolation::subject() const {
  if (kind == Kind::ConditionNumber) return "condition number";
  if (isMotionLimit(kind)) return poseCoordinateName(actuator);
  return "leg " + std::to_string(actuator + 1);
}

std::string TrajectoryViolation::describe() const {
  char buf[256];
  if (kind == Kind::Unreachable) {
    std::snprintf(buf, sizeof buf, "leg %d cannot close at t = %.4g s (to %.4g s, %d samples)", actuator + 1, time,
                  end_time, samples);
  } else if (kind == Kind::ConditionNumber) {
    std::snprintf(buf, sizeof buf,
                  "condition number %.6g beyond %.6g (margin %.4g) at t = %.4g s (to %.4g s, %d samples)", value, limit,
                  margin, time, end_time, samples);
  } else {
    std::snprintf(buf, sizeof buf,
                  "%s %s %.6g %s beyond %.6g %s (margin %.4g %s) at t = %.4g s (to %.4g s, %d samples)",
                  subject().c_str(), trajectoryViolationKindName(kind), value, unit.c_str(), limit, unit.c_str(),
                  margin, unit.c_str(), time, end_time, samples);
  }
  return buf;
}

const LimitSummary::Entry& LimitSummary::at(int index, Kind kind) const {
  if (kind == Kind::ConditionNumber) return condition;
  if (TrajectoryViolation::isMotionLimit(kind)) return coordinates.at(index)[static_cast<int>(kind)];
  return actuators.at(index)[static_cast<int>(kind)];
}

LimitSummary::Entry& LimitSummary::at(int index, Kind kind) {
  return const_cast<Entry&>(static_cast<const LimitSummary&>(*this).at(index, kind));
}

double LimitSummary::worstMargin(Kind kind) const {
  if (kind == Kind::ConditionNumber) return condition.margin;
  const std::size_t count = TrajectoryViolation::isMotionLimit(kind) ? coordinates.size() : actuators.size();
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) worst = std::min(worst, at(static_cast<int>(i), kind).margin);
  return worst;
}

int LimitSummary::intervals() const {
  int total = condition.intervals;
  for (const auto& a : actuators)
    for (const Entry& e : a) total += e.intervals;
  for (const auto& a : coordinates)
    for (const Entry& e : a) total += e.intervals;
  return total;
}

bool LimitSummary::withinLimits() const {
  auto clean = [](const auto& rows) {
    for (const auto& a : rows)
      for (const Entry& e : a)
        if (e.violating_samples > 0) return false;
    return true;
  };
  return clean(actuators) && clean(coordinates) && condition.violating_samples == 0;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The allowed set of one kind for one actuator: lo <= value <= hi.
struct Bounds {
  double lo = -kInf, hi = kInf;
  bool limited() const { return lo < hi && (std::isfinite(lo) || std::isfinite(hi)); }
};

Bounds rangeBounds(const ActuatorLimits& l) {
  return l.max > l.min ? Bounds{l.min, l.max} : Bounds{};
}
Bounds magnitudeBounds(double max) {
  return max > 0.0 ? Bounds{-max, max} : Bounds{};
}
Bounds coneBounds(double max) {
  return max > 0.0 ? Bounds{-kInf, max} : Bounds{};
}

std::string unitOf(const Model& model, Kind kind, int index) {
  const std::string base = model.actuatorUnit();
  const std::string pose_base = index >= 3 ? "rad" : "m";
  switch (kind) {
    case Kind::PoseRange:
      return pose_base;
    case Kind::PoseVelocity:
      return pose_base + "/s";
    case Kind::PoseAcceleration:
      return pose_base + "/s^2";
    case Kind::ConditionNumber:
      return "1";
    case Kind::Position:
      return base;
    case Kind::Velocity:
      return base + "/s";
    case Kind::Acceleration:
      return base + "/s^2";
    case Kind::LowerCone:
    case Kind::UpperCone:
      return "rad";
    case Kind::Unreachable:
      return "samples";
  }
  return base;
}

// Collects violated intervals and the summary, one (actuator, kind) column at a time.
class Scanner {
 public:
  Scanner(const Model& model, std::span<const double> times, int max_reports)
      : model_(model), times_(times), max_reports_(max_reports), summary_{} {
    summary_.actuators.resize(model.legCount());
  }

  // values[k * stride] is the sample at times[k].
  void scan(Kind kind, int actuator, const double* values, Eigen::Index stride, const Bounds& b) {
    if (!b.limited()) return;
    LimitSummary::Entry& entry = summary_.at(actuator, kind);
    entry.checked = true;
    Interval interval(*this, entry, actuator, kind);
    TrajectoryViolation& open = interval.violation;
    // The common case (inside the limits, no interval open) is one min and two
    // compares per sample; NaN margins compare false and close an interval.
    const size_t count = times_.size();
    double worst = kInf;
    size_t worst_k = count;
    for (size_t k = 0; k < count; ++k) {
      const double v = values[static_cast<Eigen::Index>(k) * stride];
      const double margin = std::min(v - b.lo, b.hi - v);
      if (margin < worst) {
        worst = margin;
        worst_k = k;
      }
      if (!(margin < 0.0)) {
        interval.close();
        continue;
      }
      interval.extend(times_[k]);
      if (margin < open.margin) {
        open.value = v;
        open.limit = v - b.lo < b.hi - v ? b.lo : b.hi;
        open.margin = margin;
      }
    }
    if (worst_k < count) {
      entry.margin = worst;
      entry.time = times_[worst_k];
      entry.value = values[static_cast<Eigen::Index>(worst_k) * stride];
    }
    interval.close();
  }

  // Legs that cannot close: NaN actuator coordinates.
  void scanUnreachable(int actuator, const double* q, Eigen::Index stride) {
    LimitSummary::Entry& entry = summary_.actuators[actuator][static_cast<int>(Kind::Unreachable)];
    entry.checked = true;
    Interval interval(*this, entry, actuator, Kind::Unreachable);
    // No distance is measured for a leg that cannot close: value and margin
    // count the samples of the interval instead.
    interval.before_report = [&entry](TrajectoryViolation& v) {
      v.value = v.samples;
      v.limit = 0.0;
      v.margin = -v.samples;
      if (-v.samples < entry.margin) {
        entry.margin = -v.samples;
        entry.time = v.time;
        entry.value = v.samples;
      }
    };
    for (size_t k = 0; k < times_.size(); ++k) {
      if (std::isnan(q[static_cast<Eigen::Index>(k) * stride]))
        interval.extend(times_[k]);
      else
        interval.close();
    }
    interval.close();
  }

  std::vector<TrajectoryViolation> finish(LimitSummary* summary) {
    std::stable_sort(out_.begin(), out_.end(), [](const TrajectoryViolation& a, const TrajectoryViolation& b) {
      return std::tie(a.time, a.actuator, a.kind) < std::tie(b.time, b.actuator, b.kind);
    });
    if (summary) *summary = std::move(summary_);
    return std::move(out_);
  }

 private:
  // One run of consecutive violating samples of one actuator and kind: opened
  // by the first violating sample, reported (up to max_reports_) when closed.
  struct Interval {
    Interval(Scanner& s, LimitSummary::Entry& e, int a, Kind k) : scanner(s), entry(e), actuator(a), kind(k) {}
    void extend(double time) {
      ++entry.violating_samples;
      if (!is_open) {
        violation = scanner.startInterval(time, actuator, kind);
        is_open = true;
      }
      violation.end_time = time;
      ++violation.samples;
    }
    void close() {
      if (!is_open) return;
      is_open = false;
      ++entry.intervals;
      if (before_report) before_report(violation);
      if (reports++ < scanner.max_reports_) scanner.out_.push_back(violation);
    }
    Scanner& scanner;
    LimitSummary::Entry& entry;
    int actuator;
    Kind kind;
    TrajectoryViolation violation;
    bool is_open = false;
    int reports = 0;
    std::function<void(TrajectoryViolation&)> before_report;
  };

  TrajectoryViolation startInterval(double time, int actuator, Kind kind) const {
    TrajectoryViolation v;
    v.time = v.end_time = time;
    v.actuator = actuator;
    v.kind = kind;
    v.margin = kInf;  // lowered by the first sample
    v.unit = unitOf(model_, kind, actuator);
    return v;
  }

  const Model& model_;
  std::span<const double> times_;
  int max_reports_;
  LimitSummary summary_;
  std::vector<TrajectoryViolation> out_;
};

void checkShape(const Model& model, std::span<const double> times, const Eigen::MatrixXd& m, const char* what,
                bool may_be_empty) {
  if (may_be_empty && m.size() == 0) return;
  if (m.rows() != static_cast<Eigen::Index>(times.size()) || m.cols() != model.legCount()) {
    std::ostringstream msg;
    msg << "trajectory limits: " << what << " is " << m.rows() << " x " << m.cols() << ", expected " << times.size()
        << " samples x " << model.legCount() << " actuators";
    throw InputError(msg.str());
  }
}

void scanActuators(const Model& model, Scanner& scanner, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                   const Eigen::MatrixXd& qdd) {
  for (int i = 0; i < model.legCount(); ++i) {
    const ActuatorLimits& l = model.actuator_limits[i];
    // Column-major matrices: a column is contiguous.
    scanner.scan(Kind::Position, i, q.col(i).data(), 1, rangeBounds(l));
    if (qd.size() > 0) scanner.scan(Kind::Velocity, i, qd.col(i).data(), 1, magnitudeBounds(l.max_velocity));
    if (qdd.size() > 0) {
      scanner.scan(Kind::Acceleration, i, qdd.col(i).data(), 1, magnitudeBounds(l.max_acceleration));
    }
  }
}

// The motion limits (MotionLimits) over a pose trajectory of at least 3 samples.
void scanMotionLimits(const Model& model, Scanner& scanner, std::span<const double> times,
                      std::span<const Pose> poses) {
  const MotionLimits& ml = model.motion_limits;
  if (!ml.any()) return;
  const PlatformMotionSamples motion = platformMotionSamples(model, times, poses);
  for (int c = 0; c < 6; ++c) {
    if (ml.rangeLimited(c)) scanner.scan(Kind::PoseRange, c, motion.offset.col(c).data(), 1, {ml.min[c], ml.max[c]});
    scanner.scan(Kind::PoseVelocity, c, motion.velocity.col(c).data(), 1, magnitudeBounds(ml.max_velocity[c]));
    scanner.scan(Kind::PoseAcceleration, c, motion.acceleration.col(c).data(), 1,
                 magnitudeBounds(ml.max_acceleration[c]));
  }
  if (ml.max_condition_number > 0.0) {
    // A pose where a leg cannot close has no finite condition number: NaN,
    // skipped here (Unreachable reports it).
    Eigen::VectorXd condition(static_cast<Eigen::Index>(poses.size()));
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const double value = jacobianConditionNumber(model, poses[k]);
      condition[static_cast<Eigen::Index>(k)] = std::isfinite(value) ? value : kNaN;
    }
    scanner.scan(Kind::ConditionNumber, 0, condition.data(), 1, {-kInf, ml.max_condition_number});
  }
}

}  // namespace

std::vector<TrajectoryViolation> checkActuatorLimits(const Model& model, std::span<const double> times,
                                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                                                     const Eigen::MatrixXd& qdd, int max_reports_per_kind_and_actuator,
                                                     LimitSummary* summary) {
  checkShape(model, times, q, "position matrix", false);
  checkShape(model, times, qd, "velocity matrix", true);
  checkShape(model, times, qdd, "acceleration matrix", true);
  Scanner scanner(model, times, max_reports_per_kind_and_actuator);
  scanActuators(model, scanner, q, qd, qdd);
  return scanner.finish(summary);
}

namespace {

void checkPoseSamples(std::span<const double> times, std::span<const Pose> poses) {
  if (times.size() != poses.size() || times.size() < 3) {
    throw InputError("trajectory limits: " + std::to_string(times.size()) + " times and " +
                     std::to_string(poses.size()) + " poses, expected equal counts of at least 3");
  }
  for (size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) {
      std::ostringstream msg;
      msg << "trajectory limits: time [" << k << "] = " << times[k] << " s is not greater than time [" << k - 1
          << "] = " << times[k - 1] << " s";
      throw InputError(msg.str());
    }
  }
}

}  // namespace

std::vector<TrajectoryViolation> checkMotionLimits(const Model& model, std::span<const double> times,
                                                   std::span<const Pose> poses, int max_reports_per_kind_and_actuator,
                                                   LimitSummary* summary) {
  checkPoseSamples(times, poses);
  Scanner scanner(model, times, max_reports_per_kind_and_actuator);
  scanMotionLimits(model, scanner, times, poses);
  return scanner.finish(summary);
}

std::vector<TrajectoryViolation> checkPoseTrajectoryLimits(const Model& model, std::span<const double> times,
                                                           std::span<const Pose> poses,
                                                           int max_reports_per_kind_and_actuator,
                                                           LimitSummary* summary) {
  checkPoseSamples(times, poses);
  const ActuatorTrajectory traj = actuatorTrajectory(model, times, poses);
  const int n = model.legCount();
  const auto samples = static_cast<Eigen::Index>(times.size());
  Eigen::MatrixXd lower(samples, n), upper(samples, n);
  VecN q, lo, up;
  for (Eigen::Index k = 0; k < samples; ++k) {
    q = traj.position.row(k).transpose();
    jointConeAngles(model, poses[k], q, lo, up);
    lower.row(k) = lo.transpose();
    upper.row(k) = up.transpose();
  }
  Scanner scanner(model, times, max_reports_per_kind_and_actuator);
  scanActuators(model, scanner, traj.position, traj.velocity, traj.acceleration);
  for (int i = 0; i < n; ++i) {
    scanner.scanUnreachable(i, traj.position.col(i).data(), 1);
    scanner.scan(Kind::LowerCone, i, lower.col(i).data(), 1, coneBounds(model.joint_limits.lower_cone_max));
    scanner.scan(Kind::UpperCone, i, upper.col(i).data(), 1, coneBounds(model.joint_limits.upper_cone_max));
  }
  scanMotionLimits(model, scanner, times, poses);
  return scanner.finish(summary);
}

void platformMotionFromStencil(const ThreePointWeights& w, const Pose& a, const Pose& b, const Pose& c, const Pose& at,
                               Twist& twist, Twist& twist_dot) {
  // Angles unwrapped about the centre sample, so a yaw through +-pi differentiates smoothly.
  auto unwrapped = [&](const Pose& p) {
    Pose u = p;
    for (int i = 3; i < 6; ++i) u[i] = b[i] + wrapAngle(p[i] - b[i]);
    return u;
  };
  const Pose ua = unwrapped(a), uc = unwrapped(c);
  const Vec6 rates = w.first[0] * ua + w.first[1] * b + w.first[2] * uc;
  const Vec6 accelerations = w.second[0] * ua + w.second[1] * b + w.second[2] * uc;
  twist = twistFromPoseRates(at, rates);
  twist_dot = twistDotFromPoseRates(at, rates, accelerations);
}

PlatformMotionSamples platformMotionSamples(const Model& model, std::span<const double> times,
                                            std::span<const Pose> poses) {
  const auto n = static_cast<Eigen::Index>(poses.size());
  PlatformMotionSamples s;
  s.offset.resize(n, 6);
  s.velocity.resize(n, 6);
  s.acceleration.resize(n, 6);
  Twist twist, twist_dot;
  for (Eigen::Index k = 0; k < n; ++k) {
    s.offset.row(k) = offsetFromHome(model, poses[k]).transpose();
    platformMotionAt(
        times, static_cast<int>(k), [&](int j) -> const Pose& { return poses[j]; }, twist, twist_dot);
    s.velocity.row(k) = twist.transpose();
    s.acceleration.row(k) = twist_dot.transpose();
  }
  return s;
}

}  // namespace stewart
