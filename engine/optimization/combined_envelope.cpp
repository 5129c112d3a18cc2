#include "engine/optimization/combined_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/optimization/ipopt_solve.hpp"
#include "engine/optimization/pose_derivatives.hpp"

namespace stewart {
namespace {

using optimization_detail::IpoptOutcome;
using optimization_detail::IpoptSettings;
using optimization_detail::kNoBound;
using optimization_detail::SmoothProgram;

// max sign * (p_c - home_c) over the six pose coordinates p within the leg
// strokes, the joint cones and the condition bound (rows), and the motion
// limits' pose ranges (variable bounds).
class ExcursionProgram : public SmoothProgram {
 public:
  ExcursionProgram(const Model& model, int coordinate, int sign) : model_(model), coordinate_(coordinate), sign_(sign) {
    for (int i = 0; i < 6; ++i) {
      const ActuatorLimits& a = model.actuator_limits[i];
      rows_.push_back({Row::Kind::Length, i, a.min, a.max, a.max - a.min});
    }
    const JointLimits& j = model.joint_limits;
    for (int upper = 0; upper < 2; ++upper) {
      const double limit = upper ? j.upper_cone_max : j.lower_cone_max;
      if (!(limit > 0.0)) continue;
      for (int i = 0; i < 6; ++i)
        rows_.push_back({upper ? Row::Kind::UpperCone : Row::Kind::LowerCone, i, std::cos(limit), kNoBound, limit});
    }
    const double bound = model.motion_limits.max_condition_number;
    if (bound > 0.0) rows_.push_back({Row::Kind::Condition, 0, 1.0 / bound, kNoBound, bound});
  }

  int variableCount() const override { return 6; }
  int constraintCount() const override { return static_cast<int>(rows_.size()); }
  int jacobianNonZeros() const override { return 6 * constraintCount(); }

  // Home plus the motion limits' range where one is set, else half a turn
  // (angles) or ten platform sizes (positions): far beyond any stroke.
  void variableBounds(double* lower, double* upper) const override {
    const MotionLimits& ml = model_.motion_limits;
    for (int c = 0; c < 6; ++c) {
      const double reach = c >= 3 ? std::numbers::pi : 10.0 * model_.characteristic_length;
      lower[c] = model_.home[c] + (std::isfinite(ml.min[c]) ? std::max(ml.min[c], -reach) : -reach);
      upper[c] = model_.home[c] + (std::isfinite(ml.max[c]) ? std::min(ml.max[c], reach) : reach);
    }
  }
  void constraintBounds(double* lower, double* upper) const override {
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      lower[r] = rows_[r].lower;
      upper[r] = rows_[r].upper;
    }
  }
  void jacobianStructure(int* rows, int* cols) const override {
    for (int r = 0, k = 0; r < constraintCount(); ++r)
      for (int c = 0; c < 6; ++c, ++k) {
        rows[k] = r;
        cols[k] = c;
      }
  }

  bool objective(const double* x, double& f) override {
    f = -sign_ * value(x) / scale();
    return true;
  }
  bool objectiveGradient(const double*, double* gradient) override {
    std::fill(gradient, gradient + 6, 0.0);
    gradient[coordinate_] = -sign_ / scale();
    return true;
  }
  bool constraints(const double* x, double* g) override {
    update(x);
    for (std::size_t r = 0; r < rows_.size(); ++r) g[r] = rowValue(rows_[r]);
    return true;
  }
  bool constraintJacobian(const double* x, double* values) override {
    update(x);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Eigen::Matrix<double, 1, 6> d = rowGradient(rows_[r]);
      for (int c = 0; c < 6; ++c) values[6 * r + c] = d[c];
    }
    return true;
  }
  double value(const double* x) override { return x[coordinate_] - model_.home[coordinate_]; }

  double relativeViolation(const double* g) const override {
    double worst = 0.0;
    for (std::size_t r = 0; r < rows_.size(); ++r) worst = std::max(worst, rowViolation(rows_[r], g[r]));
    return worst;
  }

  int sign() const override { return sign_; }
  double scale() const override { return coordinate_ >= 3 ? 1.0 : model_.characteristic_length; }

  // The limits within `tolerance` (relative) of their bound at pose x, as
  // "leg 2 stroke max", "leg 5 upper joint cone", "condition number bound",
  // "y motion limit max".
  std::vector<std::string> activeLimits(const Pose& pose, double tolerance) {
    update(pose.data());
    std::vector<std::string> names;
    for (const Row& row : rows_) {
      const double v = rowValue(row);
      const std::string leg = "leg " + std::to_string(row.leg + 1);
      switch (row.kind) {
        case Row::Kind::Length:
          if ((row.upper - v) / row.scale < tolerance) names.push_back(leg + " stroke max");
          if ((v - row.lower) / row.scale < tolerance) names.push_back(leg + " stroke min");
          break;
        case Row::Kind::LowerCone:
        case Row::Kind::UpperCone:
          if (-rowViolation(row, v) < tolerance)
            names.push_back(leg + (row.kind == Row::Kind::LowerCone ? " lower" : " upper") + " joint cone");
          break;
        case Row::Kind::Condition:
          if (-rowViolation(row, v) < tolerance) names.push_back("condition number bound");
          break;
      }
    }
    double lower[6], upper[6];
    variableBounds(lower, upper);
    for (int c = 0; c < 6; ++c) {
      const MotionLimits& ml = model_.motion_limits;
      const double size = c >= 3 ? 1.0 : model_.characteristic_length;  // rad, or the platform's size in m
      const std::string name = poseCoordinateName(c);
      if (std::isfinite(ml.max[c]) && (upper[c] - pose[c]) / size < tolerance)
        names.push_back(name + " motion limit max");
      if (std::isfinite(ml.min[c]) && (pose[c] - lower[c]) / size < tolerance)
        names.push_back(name + " motion limit min");
    }
    return names;
  }

 private:
  struct Row {
    enum class Kind { Length, LowerCone, UpperCone, Condition };
    Kind kind;
    int leg;
    double lower, upper;
    double scale;  // stroke range, cone limit [rad] or condition bound
  };

  void update(const double* x) {
    const Pose p = Eigen::Map<const Pose>(x);
    if (cached_ && p == pose_) return;
    pose_ = p;
    Eigen::Matrix<double, 6, 12> dcos;
    Eigen::Matrix<double, 6, 1> lower_cos, upper_cos;
    optimization_detail::lengthsAndCosines(model_, p, dq_, dcos, lower_cos, upper_cos);
    VecN q;
    actuatorCoordinates(model_, p, q);
    for (int i = 0; i < 6; ++i) {
      lengths_[i] = q[i];
      cosines_[i] = lower_cos[i];
      cosines_[6 + i] = upper_cos[i];
    }
    dcos_ = dcos;
    if (model_.motion_limits.max_condition_number > 0.0)
      condition_gradient_ = optimization_detail::inverseConditionGradient(model_, p, inverse_condition_);
    cached_ = true;
  }

  double rowValue(const Row& row) const {
    switch (row.kind) {
      case Row::Kind::Length:
        return lengths_[row.leg];
      case Row::Kind::LowerCone:
        return cosines_[row.leg];
      case Row::Kind::UpperCone:
        return cosines_[6 + row.leg];
      case Row::Kind::Condition:
        return inverse_condition_;
    }
    return 0.0;
  }

  Eigen::Matrix<double, 1, 6> rowGradient(const Row& row) const {
    switch (row.kind) {
      case Row::Kind::Length:
        return dq_.row(row.leg);
      case Row::Kind::LowerCone:
        return dcos_.col(row.leg).transpose();
      case Row::Kind::UpperCone:
        return dcos_.col(6 + row.leg).transpose();
      case Row::Kind::Condition:
        return condition_gradient_;
    }
    return Eigen::Matrix<double, 1, 6>::Zero();
  }

  // > 0 beyond the limit: strokes of the range, cones of the angle limit,
  // the condition number of its bound.
  static double rowViolation(const Row& row, double g) {
    switch (row.kind) {
      case Row::Kind::Length:
        return std::max(g - row.upper, row.lower - g) / row.scale;
      case Row::Kind::LowerCone:
      case Row::Kind::UpperCone:
        return std::acos(std::clamp(g, -1.0, 1.0)) / row.scale - 1.0;
      case Row::Kind::Condition:
        return g > 0.0 ? row.lower / g - 1.0 : 1e300;
    }
    return 0.0;
  }

  const Model& model_;
  int coordinate_, sign_;
  std::vector<Row> rows_;
  bool cached_ = false;
  Pose pose_ = Pose::Zero();
  Eigen::Matrix<double, 6, 1> lengths_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 12, 1> cosines_ = Eigen::Matrix<double, 12, 1>::Zero();
  optimization_detail::Mat6 dq_ = optimization_detail::Mat6::Zero();
  Eigen::Matrix<double, 6, 12> dcos_ = Eigen::Matrix<double, 6, 12>::Zero();
  double inverse_condition_ = 1.0;
  Eigen::Matrix<double, 1, 6> condition_gradient_ = Eigen::Matrix<double, 1, 6>::Zero();
};

bool withinLimits(const Model& model, const Pose& pose) {
  return inverseKinematics(model, pose).withinLimits();
}

// Feasible poses of a uniform scan of the box home + 2 x the single
// excursions (the combined ones reach further, but not twice as far on
// anything but a degenerate design).
std::vector<Pose> feasibleScan(const Model& model, const MotionEnvelope& single, const CombinedEnvelopeOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::vector<std::uniform_real_distribution<double>> axes;
  for (const DofEnvelope& d : single.dofs) axes.emplace_back(2.0 * d.min, 2.0 * d.max);
  std::vector<Pose> feasible;
  for (int k = 0; k < o.scan_samples; ++k) {
    Pose p = model.home;
    for (std::size_t c = 0; c < axes.size(); ++c) p[single.dofs[c].coordinate] += axes[c](rng);
    if (withinLimits(model, p)) feasible.push_back(p);
  }
  return feasible;
}

// Home, the scanned poses that reach furthest along sign * coordinate, and
// random others (a local solver from one basin only would miss the rest).
std::vector<Pose> startsFor(const Model& model, std::vector<Pose> scan, int coordinate, int sign, int count,
                            std::mt19937_64& rng) {
  std::vector<Pose> starts{model.home};
  std::sort(scan.begin(), scan.end(),
            [&](const Pose& a, const Pose& b) { return sign * a[coordinate] > sign * b[coordinate]; });
  const int furthest = std::min<int>((count - 1) / 2, static_cast<int>(scan.size()));
  for (int k = 0; k < furthest; ++k) starts.push_back(scan[k]);
  scan.erase(scan.begin(), scan.begin() + furthest);
  std::shuffle(scan.begin(), scan.end(), rng);
  for (std::size_t k = 0; static_cast<int>(starts.size()) < count && k < scan.size(); ++k) starts.push_back(scan[k]);
  return starts;
}

// The point on the segment from `found` to the feasible `start` closest to
// `found` where inverseKinematics holds every limit (bisection): Ipopt's
// answer lies on the limits, within its tolerance on either side.
Pose pullBack(const Model& model, const Pose& found, const Pose& start) {
  if (withinLimits(model, found)) return found;
  double inside = 1.0, outside = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (inside + outside);
    (withinLimits(model, found + mid * (start - found)) ? inside : outside) = mid;
  }
  return found + inside * (start - found);
}

struct Extreme {
  double offset = 0.0;  // signed excursion
  Pose pose;
  std::string limits;
};

Extreme solveExtreme(const Model& model, int coordinate, int sign, const std::vector<Pose>& starts) {
  IpoptSettings settings;
  settings.max_iterations = 300;
  settings.tolerance = 1e-10;
  settings.feasibility_tolerance = 1e-10;
  Extreme best;
  best.pose = model.home;
  ExcursionProgram program(model, coordinate, sign);
  const auto consider = [&](const Pose& pose) {
    const double offset = pose[coordinate] - model.home[coordinate];
    if (sign * offset <= sign * best.offset) return;
    best.offset = offset;
    best.pose = pose;
  };
  for (const Pose& start : starts) {
    consider(start);  // feasible: a start is itself a lower bound
    const std::vector<double> x0(start.data(), start.data() + 6);
    const IpoptOutcome out = optimization_detail::solveWithIpopt(program, x0, settings);
    if (out.best_feasible_x.empty()) continue;
    consider(pullBack(model, Eigen::Map<const Pose>(out.best_feasible_x.data()), start));
  }
  for (const std::string& name : program.activeLimits(best.pose, 1e-5))
    best.limits += (best.limits.empty() ? "" : ", ") + name;
  if (best.limits.empty()) best.limits = "none found";
  return best;
}

}  // namespace

void addCombinedExcursions(const Model& limited, bool mechanical, MotionEnvelope& envelope,
                           const CombinedEnvelopeOptions& options) {
  const bool all_free =
      std::all_of(limited.free_coordinates.begin(), limited.free_coordinates.end(), [](bool free) { return free; });
  if (limited.family != Family::Hexapod || limited.legCount() != 6 || !all_free) {
    envelope.combined_available = false;
    envelope.combined_reason = "combined excursions are computed for 6-UPS hexapods with six free coordinates";
    return;
  }
  Model model = limited;
  if (mechanical) model.motion_limits = MotionLimits{};
  const std::vector<Pose> scan = feasibleScan(model, envelope, options);
  std::mt19937_64 rng(options.seed + 1);
  for (DofEnvelope& d : envelope.dofs)
    for (int sign : {-1, 1}) {
      std::vector<Pose> starts = startsFor(model, scan, d.coordinate, sign, options.starts - 1, rng);
      Pose single = model.home;  // the single excursion's end, a feasible pose (bisection's inside)
      single[d.coordinate] += sign > 0 ? d.max : d.min;
      if (withinLimits(model, single)) starts.push_back(single);
      const Extreme e = solveExtreme(model, d.coordinate, sign, starts);
      (sign > 0 ? d.combined_max : d.combined_min) = e.offset;
      (sign > 0 ? d.combined_max_pose : d.combined_min_pose) = e.pose;
      (sign > 0 ? d.combined_max_limit : d.combined_min_limit) = e.limits;
    }
  envelope.combined_available = true;
}

}  // namespace stewart
