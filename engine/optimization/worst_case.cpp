#include "engine/optimization/worst_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "engine/control/actuator_model.hpp"
#include "engine/core/error.hpp"
#include "engine/core/process_pool.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/dynamics/serial_chain.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/optimization/ipopt_solve.hpp"
#include "engine/optimization/worst_case_eval.hpp"
#include "engine/optimization/worst_case_problem.hpp"
#include "engine/optimization/worst_case_wire.hpp"

namespace stewart {
namespace {

using optimization_detail::IpoptOutcome;
using optimization_detail::WorstCaseProblem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kActiveFraction = 1e-3;  // a limit is active within 0.1 % of it

std::string formatNumber(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

void checkObjective(const Model& model, const WorstCaseObjective& objective) {
  const int axes = static_cast<int>(model.serial_axes.size());
  auto check = [&](int axis, const char* what) {
    if (axis < 0 || axis >= axes)
      throw InputError(std::string("worst-case optimisation: ") + what + " " + serialAxisId(axis) +
                       " is not a serial axis of model '" + model.name + "'");
  };
  if (objective.kind == WorstCaseObjective::Kind::AxisTorque) {
    check(objective.axis, "objective axis");
    return;
  }
  check(objective.load.cut_axis, "load case cut");
  if (objective.load.frame >= 0) check(objective.load.frame, "load case frame");
  if (objective.load.component < 0 || objective.load.component > 5)
    throw InputError("worst-case optimisation: load case '" + objective.load.name + "' has no component " +
                     std::to_string(objective.load.component));
}

void checkOptions(const WorstCaseOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("worst-case optimisation: " + what); };
  if (!(o.t_end > 0.0) || !std::isfinite(o.t_end)) fail("t_end " + formatNumber(o.t_end) + " s, expected > 0");
  if (o.starts < 1) fail(std::to_string(o.starts) + " starts, expected at least 1");
  if (o.signs.empty()) fail("no sign to maximise, expected +1, -1 or both");
  for (int s : o.signs)
    if (s != 1 && s != -1) fail("sign " + std::to_string(s) + ", expected +1 or -1");
  for (double t : o.peak_times)
    if (!(t > 0.0 && t < o.t_end))
      fail("peak time " + formatNumber(t) + " s, expected inside (0, " + formatNumber(o.t_end) + ") s");
  if (o.constraint_samples_per_span < 1) fail("constraint_samples_per_span must be at least 1");
  if (o.verification_density < 1) fail("verification_density must be at least 1");
  if (o.max_iterations < 1) fail("max_iterations must be at least 1");
  if (o.screening_starts != 0 && o.screening_starts < o.starts)
    fail(std::to_string(o.screening_starts) + " screening starts, expected 0 (off) or at least starts (" +
         std::to_string(o.starts) + ")");
  if (o.screening_iterations < 1) fail("screening_iterations must be at least 1");
  if (o.stall_iterations < 0) fail("stall_iterations must be >= 0 (0 = no stall stop)");
  if (!(o.stall_tolerance > 0.0)) fail("stall_tolerance must be > 0");
  if (!(o.tolerance > 0.0)) fail("tolerance must be > 0");
}

// Neutral configuration at rest: the platform at home, every axis at 0.
SerialChainResult<double> chainAtRest(const Model& model, const std::vector<double>& angle,
                                      const std::vector<double>& acceleration, const Vec3& gravity) {
  const ChainPlatformMotion<double> platform = chainPlatformMotion(model.home, Twist::Zero(), Twist::Zero());
  const std::vector<double> rate(model.serial_axes.size(), 0.0);
  return serialChainDynamics<double>(model.serial_axes, model.cabin, platform, angle, rate, acceleration, gravity);
}

std::vector<double> uniformTimes(double t_end, int intervals) {
  std::vector<double> t(intervals + 1);
  for (int k = 0; k <= intervals; ++k) t[k] = t_end * k / intervals;
  t.back() = t_end;
  return t;
}

// Path-constraint instants: samples_per_span per knot span, without the
// ends (the motion rests at neutral there).
std::vector<double> pathTimes(const MotorInputs& inputs, int per_span) {
  std::vector<double> t = uniformTimes(inputs.spline.endTime(), inputs.spline.spanCount() * per_span);
  return std::vector<double>(t.begin() + 1, t.end() - 1);
}

struct Usage {
  double relative_violation;  // > 0 beyond the limit
  bool active;
};

// Motor position against a range [min, max], relative to the range.
Usage rangeUsage(double v, double min, double max, bool& at_max) {
  const double range = max - min;
  at_max = v - min > 0.5 * range;
  const double excess = at_max ? (v - max) / range : (min - v) / range;
  return {excess, excess > -kActiveFraction};
}

Usage magnitudeUsage(double v, double limit) {
  const double r = std::abs(v) / limit - 1.0;
  return {r, r > -kActiveFraction};
}

// Leg force f at rate v against the actuator model's range (commandRange:
// +-max_force, the side in the direction of motion derated linearly to zero
// at max_velocity), relative to max_force; `derated` where that side binds.
Usage legForceUsage(const Model& model, int leg, double f, double v, bool& derated) {
  const double limit = model.actuator_limits[leg].max_force;
  const CommandRange range = commandRange(model, leg, v);
  const double available = f >= 0.0 ? range.max : -range.min;
  derated = available < limit;
  const double excess = (std::abs(f) - available) / limit;
  return {excess, excess > -kActiveFraction};
}

bool failed(const MotionSamples& samples, int k) {
  return std::find(samples.failed_samples.begin(), samples.failed_samples.end(), k) != samples.failed_samples.end();
}

// The motion limits at verification sample k through `consider` (as a motor
// named "platform"); true if one is exceeded beyond the tolerance.
template <class Consider>
bool checkMotionLimits(const Model& model, const MotionSamples& samples, int k, const Consider& consider,
                       double tolerance) {
  const MotionLimits& ml = model.motion_limits;
  static const MotorInput platform = [] {
    MotorInput m;
    m.id = m.name = "platform";
    return m;
  }();
  bool violated = false;
  const Pose offset = offsetFromHome(model, samples.poses[k]);
  for (int c = 0; c < 6; ++c) {
    const std::string name = poseCoordinateName(c);
    const char* unit = c >= 3 ? "rad" : "m";
    if (ml.rangeLimited(c)) {
      const double width = ml.rangeScale(c);
      const bool at_max = offset[c] > 0.0;
      const double bound = at_max ? ml.max[c] : ml.min[c];
      if (std::isfinite(bound)) {
        const double excess = (at_max ? offset[c] - bound : bound - offset[c]) / width;
        const Usage u{excess, excess > -kActiveFraction};
        consider(u, platform, name + (at_max ? "_max" : "_min"), k, offset[c], bound, unit);
        violated = violated || excess > tolerance;
      }
    }
    const std::string rate_unit = std::string(unit) + "/s";
    for (int acceleration = 0; acceleration < 2; ++acceleration) {
      const double limit = acceleration ? ml.max_acceleration[c] : ml.max_velocity[c];
      if (!(limit > 0.0)) continue;
      const double value = acceleration ? samples.twist_dot(k, c) : samples.twist(k, c);
      const Usage u = magnitudeUsage(value, limit);
      consider(u, platform, name + (acceleration ? "_acceleration" : "_velocity"), k, value, limit,
               (acceleration ? rate_unit + "^2" : rate_unit).c_str());
      violated = violated || u.relative_violation > tolerance;
    }
  }
  if (ml.max_condition_number > 0.0) {
    const Usage u = magnitudeUsage(samples.condition[k], ml.max_condition_number);
    consider(u, platform, "condition_number", k, samples.condition[k], ml.max_condition_number, "");
    violated = violated || u.relative_violation > tolerance;
  }
  return violated;
}

struct LimitTracker {
  ActiveLimit limit;
  int count = 0;
};

void noteActive(std::vector<LimitTracker>& trackers, const std::string& motor, const std::string& limit, double t,
                bool at_peak) {
  auto it = std::find_if(trackers.begin(), trackers.end(),
                         [&](const LimitTracker& tr) { return tr.limit.motor == motor && tr.limit.limit == limit; });
  if (it == trackers.end()) {
    trackers.push_back({{motor, limit, t, t, 0.0, false}, 0});
    it = trackers.end() - 1;
  }
  it->limit.last_s = t;
  it->limit.at_peak = it->limit.at_peak || at_peak;
  ++it->count;
}

}  // namespace

std::string WorstCaseObjective::label() const {
  return kind == Kind::AxisTorque ? serialAxisId(axis) : "load:" + load.name;
}

const char* WorstCaseObjective::unit() const {
  return kind == Kind::AxisTorque ? "N m" : loadComponentUnit(load.component);
}

WorstCaseObjective parseWorstCaseObjective(const Model& model, const std::vector<LoadCase>& load_cases,
                                           const std::string& text, const std::string& field) {
  WorstCaseObjective objective;
  const std::string prefix = "load:";
  if (text.rfind(prefix, 0) == 0) {
    const std::string name = text.substr(prefix.size());
    for (const LoadCase& load : load_cases)
      if (load.name == name) {
        objective.kind = WorstCaseObjective::Kind::Load;
        objective.load = load;
        return objective;
      }
    std::string names;
    for (const LoadCase& load : load_cases) names += (names.empty() ? "" : ", ") + load.name;
    throw InputError(field + ": no load case '" + name +
                     "' in the project (it has: " + (names.empty() ? std::string("none") : names) + ")");
  }
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
    if (text == serialAxisId(static_cast<int>(k))) {
      objective.axis = static_cast<int>(k);
      return objective;
    }
  std::string choices;
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k) choices += serialAxisId(static_cast<int>(k)) + ", ";
  throw InputError(field + ": \"" + text + "\" is not an objective, expected " + choices + "or load:NAME");
}

StaticEstimate staticEstimate(const Model& model, const WorstCaseObjective& objective, const Vec3& gravity) {
  checkObjective(model, objective);
  const std::size_t axes = model.serial_axes.size();
  std::vector<double> angle(axes, 0.0), acceleration(axes, 0.0);
  StaticEstimate e;
  if (objective.kind == WorstCaseObjective::Kind::Load) {
    const ChainPlatformMotion<double> platform = chainPlatformMotion(model.home, Twist::Zero(), Twist::Zero());
    e.value =
        optimization_detail::objectiveValueT(objective, platform, chainAtRest(model, angle, acceleration, gravity));
    return e;
  }
  const int k = objective.axis;
  const SerialAxis& axis = model.serial_axes[k];
  e.applies = true;
  e.alpha = axis.max_acceleration;
  // I: torque per unit acceleration at rest (gravity cancels in the difference).
  const double at_rest = chainAtRest(model, angle, acceleration, gravity).axes[k].joint_torque;
  acceleration[k] = 1.0;
  e.inertia = chainAtRest(model, angle, acceleration, gravity).axes[k].joint_torque - at_rest;
  acceleration[k] = 0.0;
  // M_L: the largest gravity torque over the axis's angle.
  const double lo = axis.endless ? 0.0 : axis.min;
  const double hi = axis.endless ? 2.0 * std::numbers::pi : axis.max;
  constexpr int kAngles = 720;
  for (int j = 0; j <= kAngles; ++j) {
    angle[k] = lo + (hi - lo) * j / kAngles;
    e.load = std::max(e.load, std::abs(chainAtRest(model, angle, acceleration, gravity).axes[k].joint_torque));
  }
  e.value = e.alpha * e.inertia + e.load;
  return e;
}

MotionSamples sampleMotion(const Model& model, const MotorInputs& inputs, const Eigen::MatrixXd& control,
                           const WorstCaseObjective& objective, const std::vector<double>& times, const Vec3& gravity) {
  const int n = static_cast<int>(times.size()), motors = inputs.motorCount(), axes = inputs.axisCount();
  const bool load = objective.kind == WorstCaseObjective::Kind::Load;
  MotionSamples s;
  s.time = times;
  s.position.resize(n, motors);
  s.velocity.resize(n, motors);
  s.acceleration.resize(n, motors);
  s.axis_torques.resize(n, axes);
  s.lower_cone.resize(n, 6);
  s.upper_cone.resize(n, 6);
  s.leg_forces = Eigen::MatrixXd::Constant(n, 6, kNaN);
  s.twist = Eigen::MatrixXd::Constant(n, 6, kNaN);
  s.twist_dot = Eigen::MatrixXd::Constant(n, 6, kNaN);
  s.condition.assign(n, kNaN);
  s.value.assign(n, kNaN);
  if (load) {
    for (Eigen::MatrixXd* m : {&s.point_acceleration, &s.angular_acceleration, &s.gravity}) m->resize(n, 3);
    s.load_wrench.resize(n, 6);
  }
  InverseDynamicsOptions id_options;
  id_options.gravity = gravity;
  Pose pose = model.home;
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < n; ++k) {
    inputs.sample(control, times[k], q, qd, qdd);
    s.position.row(k) = q.transpose();
    s.velocity.row(k) = qd.transpose();
    s.acceleration.row(k) = qdd.transpose();
    VecN legs(6), legs_qd(6), legs_qdd(6);
    for (int i = 0; i < 6; ++i) {
      legs[i] = q[i];
      legs_qd[i] = qd[i];
      legs_qdd[i] = qdd[i];
    }
    const FkResult fk = forwardKinematics(model, legs, pose);
    PlatformMotion motion;
    bool ok = fk.status == FkStatus::Converged;
    if (ok) {
      pose = fk.pose;
      motion.pose = pose;
      // qd = J twist; qdd = J twist_dot + (qdd at twist_dot = 0).
      const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(
          Eigen::Matrix<double, 6, 6>(actuatorJacobian(model, pose, legs)));
      motion.twist = lu.solve(Vec6(legs_qd));
      VecN q0, qd0, bias;
      ok = actuatorMotion(model, pose, motion.twist, Twist::Zero(), q0, qd0, bias);
      if (ok) motion.twist_dot = lu.solve(Vec6(legs_qdd - bias));
    }
    s.poses.push_back(pose);
    if (!ok) {
      s.failed_samples.push_back(k);
      s.axis_torques.row(k).setConstant(kNaN);
      s.lower_cone.row(k).setConstant(kNaN);
      s.upper_cone.row(k).setConstant(kNaN);
      continue;
    }
    s.twist.row(k) = motion.twist.transpose();
    s.twist_dot.row(k) = motion.twist_dot.transpose();
    if (model.motion_limits.max_condition_number > 0.0) s.condition[k] = jacobianConditionNumber(model, pose);
    SerialAxesMotion axes_motion;
    for (int a = 0; a < axes; ++a) {
      axes_motion.angle.push_back(q[6 + a]);
      axes_motion.velocity.push_back(qd[6 + a]);
      axes_motion.acceleration.push_back(qdd[6 + a]);
    }
    const InverseDynamicsResult id = inverseDynamics(model, motion, axes_motion, id_options);
    for (int a = 0; a < axes; ++a) s.axis_torques(k, a) = id.axes[a].joint_torque;
    s.leg_forces.row(k) = id.actuator_efforts.transpose();
    VecN lower, upper;
    jointConeAngles(model, pose, legs, lower, upper);
    s.lower_cone.row(k) = lower.transpose();
    s.upper_cone.row(k) = upper.transpose();
    if (!load) {
      s.value[k] = id.axes[objective.axis].joint_torque;
      continue;
    }
    // The wrench from the inverse dynamics, the frame from the model's chain of transforms.
    const LoadCase& lc = objective.load;
    const Eigen::Isometry3d frame =
        lc.frame < 0 ? transformOf(pose) : serialAxisFrame(model, pose, axes_motion.angle, lc.frame);
    const Mat3 R = frame.linear();
    const Vec3 point = frame * lc.point;
    const Wrench& cut = id.axes[lc.cut_axis].interface;
    const Vec3 moment = cut.moment + (id.axes[lc.cut_axis].joint_origin - point).cross(cut.force);
    s.load_wrench.block<1, 3>(k, 0) = (R.transpose() * cut.force).transpose();
    s.load_wrench.block<1, 3>(k, 3) = (R.transpose() * moment).transpose();
    s.value[k] = s.load_wrench(k, lc.component);
    // Accelerations of the load point and its body.
    const ChainPlatformMotion<double> platform = chainPlatformMotion(pose, motion.twist, motion.twist_dot);
    const SerialChainResult<double> chain =
        serialChainDynamics<double>(model.serial_axes, model.cabin, platform, axes_motion.angle, axes_motion.velocity,
                                    axes_motion.acceleration, gravity);
    const auto f = optimization_detail::loadFrameMotionT(lc.frame, platform, chain);
    const Vec3 r = f.rotation * lc.point;
    const Vec3 a =
        f.origin_acceleration + f.angular_acceleration.cross(r) + f.angular_velocity.cross(f.angular_velocity.cross(r));
    s.point_acceleration.row(k) = (R.transpose() * a).transpose();
    s.angular_acceleration.row(k) = (R.transpose() * f.angular_acceleration).transpose();
    s.gravity.row(k) = (R.transpose() * gravity).transpose();
  }
  return s;
}

LimitCheck checkLimits(const Model& model, const MotorInputs& inputs, const MotionSamples& samples, double tolerance,
                       double peak_time, bool leg_forces) {
  LimitCheck check;
  std::vector<LimitTracker> trackers;
  const int n = static_cast<int>(samples.time.size());
  int peak_sample = 0;
  for (int k = 0; k < n; ++k)
    if (std::abs(samples.time[k] - peak_time) < std::abs(samples.time[peak_sample] - peak_time)) peak_sample = k;
  auto consider = [&](const Usage& u, const MotorInput& motor, const std::string& limit, int k, double value,
                      double bound, const char* unit) {
    if (u.active) noteActive(trackers, motor.id, limit, samples.time[k], k == peak_sample);
    if (u.relative_violation > check.max_relative_violation) {
      check.max_relative_violation = u.relative_violation;
      check.worst = motor.name + " " + limit + " " + formatNumber(value, 10) + " " + unit + " beyond " +
                    formatNumber(bound, 10) + " " + unit + " at t = " + formatNumber(samples.time[k], 6) + " s";
    }
  };
  const JointLimits& joints = model.joint_limits;
  for (int k = 0; k < n; ++k) {
    bool path_violated = false;
    for (int m = 0; m < inputs.motorCount(); ++m) {
      const MotorInput& motor = inputs.motors[m];
      const std::string unit = motor.unit();
      if (motor.bounded) {
        bool at_max = false;
        const double q = samples.position(k, m);
        const Usage u = rangeUsage(q, motor.min, motor.max, at_max);
        const std::string kind = motor.rotary ? "range" : "stroke";
        consider(u, motor, kind + (at_max ? "_max" : "_min"), k, q, at_max ? motor.max : motor.min, unit.c_str());
      }
      if (motor.max_velocity > 0.0)
        consider(magnitudeUsage(samples.velocity(k, m), motor.max_velocity), motor, "velocity", k,
                 samples.velocity(k, m), motor.max_velocity, (unit + "/s").c_str());
      if (motor.max_acceleration > 0.0)
        consider(magnitudeUsage(samples.acceleration(k, m), motor.max_acceleration), motor, "acceleration", k,
                 samples.acceleration(k, m), motor.max_acceleration, (unit + "/s^2").c_str());
      if (m >= 6) continue;
      for (int upper = 0; upper < 2; ++upper) {
        const double limit = upper ? joints.upper_cone_max : joints.lower_cone_max;
        if (limit <= 0.0) continue;
        const double angle = upper ? samples.upper_cone(k, m) : samples.lower_cone(k, m);
        if (!std::isfinite(angle)) continue;
        const Usage u = magnitudeUsage(angle, limit);
        consider(u, motor, upper ? "upper_cone" : "lower_cone", k, angle, limit, "rad");
        path_violated = path_violated || u.relative_violation > tolerance;
      }
      const double force = samples.leg_forces(k, m);
      if (leg_forces && motor.moving && model.actuator_limits[m].max_force > 0.0 && std::isfinite(force)) {
        bool derated = false;
        const Usage u = legForceUsage(model, m, force, samples.velocity(k, m), derated);
        consider(u, motor, derated ? "force_speed" : "force", k, force, model.actuator_limits[m].max_force, "N");
        path_violated = path_violated || u.relative_violation > tolerance;
      }
    }
    if (inputs.leg_count > 0 && inputs.motors[0].moving && !failed(samples, k))
      path_violated = checkMotionLimits(model, samples, k, consider, tolerance) || path_violated;
    if (path_violated) check.path_violation_times.push_back(samples.time[k]);
  }
  if (check.max_relative_violation <= tolerance) check.worst.clear();
  for (LimitTracker& tr : trackers) {
    tr.limit.fraction = n > 0 ? static_cast<double>(tr.count) / n : 0.0;
    check.active.push_back(tr.limit);
  }
  return check;
}

namespace {

struct StartSetup {
  double peak_time;
  Eigen::MatrixXd control;
};

// The largest factor s <= 1 for which neutral + s * delta keeps motor m's
// control points within its range and its velocity hull and knot
// accelerations within 90 % of the limits (the linear constraints).
double feasibleScale(const MotorInputs& inputs, int m, const Eigen::VectorXd& delta) {
  const MotorInput& motor = inputs.motors[m];
  const CubicBSpline& spline = inputs.spline;
  const int n = spline.controlPointCount();
  double s = 1.0;
  auto limit = [&](double usage, double bound) {
    if (bound > 0.0 && std::abs(usage) * s > 0.9 * bound) s = 0.9 * bound / std::abs(usage);
  };
  for (int c = 0; c < n; ++c)
    if (motor.bounded) limit(delta[c], delta[c] > 0 ? motor.max - motor.neutral : motor.neutral - motor.min);
  for (int i = 0; i + 1 < n; ++i)
    limit(3.0 * (delta[i + 1] - delta[i]) / (spline.knot(i + 4) - spline.knot(i + 1)), motor.max_velocity);
  for (int j = 1; j < spline.spanCount(); ++j) {
    int first = 0;
    double N[4], dN[4], ddN[4];
    spline.basis(spline.knot(j + CubicBSpline::kDegree), first, N, dN, ddN);
    double a = 0.0;
    for (int k = 0; k < 4; ++k) a += ddN[k] * delta[first + k];
    limit(a, motor.max_acceleration);
  }
  return s;
}

// A smooth random perturbation of the free control points: values in [-1, 1]
// at six anchors, zero at the fixed ends, interpolated linearly.
Eigen::VectorXd smoothRandomPerturbation(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  constexpr int kAnchors = 6;
  const int lo = CubicBSpline::kRestControlPoints - 1, hi = n - CubicBSpline::kRestControlPoints;
  std::vector<double> anchor(kAnchors + 2, 0.0);
  for (int a = 1; a <= kAnchors; ++a) anchor[a] = unit(rng);
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(n);
  for (int c = lo + 1; c < hi; ++c) {
    const double u = static_cast<double>(c - lo) / (hi - lo) * (kAnchors + 1);
    const int a = std::min(static_cast<int>(u), kAnchors);
    delta[c] = anchor[a] + (u - a) * (anchor[a + 1] - anchor[a]);
  }
  return delta;
}

// Accelerations are piecewise linear between knots, so their extremes, and
// with them the peaks of inertial torques, fall on knots: default instants
// t* are snapped to the nearest knot inside (0, t_end).
double nearestInteriorKnot(const CubicBSpline& spline, double t) {
  const int j = std::clamp(static_cast<int>(std::lround(t / spline.knotSpacing())), 1, spline.spanCount() - 1);
  return spline.knot(j + CubicBSpline::kDegree);
}

// The van der Corput sequence in base 2 (the first coordinate of Halton's and
// Sobol's): 1/2, 1/4, 3/4, 1/8, 5/8, ...; any first k points split [0, 1)
// into gaps within a factor of 2 of each other (van der Corput 1935; the
// random turn is Cranley and Patterson's, 1976).
double vanDerCorput(unsigned k) {
  double value = 0.0, digit = 0.5;
  for (; k > 0; k >>= 1, digit *= 0.5)
    if (k & 1u) value += digit;
  return value;
}

// Start k's instant t* is the knot nearest (0.25 + 0.5 u_k) t_end, u_k =
// frac(vdc(k) + r): the van der Corput sequence turned by a shift r drawn from
// the seed (a Cranley-Patterson rotation), so that the instants of any
// number of starts cover the window evenly and every seed gives another set.
// Start 0 moves close to the neutral motion, the others are smooth random
// motions as large as the linear limits allow.
std::vector<StartSetup> startSetups(const MotorInputs& inputs, const WorstCaseOptions& o, int count) {
  std::mt19937_64 rng(o.seed);
  std::mt19937_64 rotation_rng(o.seed ^ 0x9e3779b97f4a7c15ull);  // apart from the motions' draws
  const double rotation = std::uniform_real_distribution<double>(0.0, 1.0)(rotation_rng);
  auto instant = [&](int k) {
    const double u = vanDerCorput(static_cast<unsigned>(k)) + rotation;
    return 0.25 + 0.5 * (u - std::floor(u));
  };
  std::vector<StartSetup> starts;
  const int n = inputs.spline.controlPointCount();
  for (int k = 0; k < count; ++k) {
    StartSetup s{nearestInteriorKnot(inputs.spline, instant(k) * o.t_end), inputs.neutralControlPoints()};
    if (k < static_cast<int>(o.peak_times.size())) s.peak_time = o.peak_times[k];
    // Start 0 moves a tenth of the way: the neutral motion itself is a
    // stationary point of objectives that vanish at rest by symmetry.
    const double size = k == 0 ? 0.1 : 1.0;
    for (int m = 0; m < inputs.motorCount(); ++m) {
      if (!inputs.motors[m].moving) continue;
      Eigen::VectorXd delta = smoothRandomPerturbation(n, rng);
      if (!inputs.motors[m].bounded && inputs.motors[m].max_velocity <= 0.0) delta *= std::numbers::pi;
      s.control.col(m) += size * feasibleScale(inputs, m, delta) * delta;
    }
    starts.push_back(std::move(s));
  }
  return starts;
}

void addStatistics(SolveStatistics& total, const SolveStatistics& round) {
  total.status = round.status;
  total.converged = round.converged;
  total.iterations += round.iterations;
  total.objective_evaluations += round.objective_evaluations;
  total.gradient_evaluations += round.gradient_evaluations;
  total.constraint_evaluations += round.constraint_evaluations;
  total.jacobian_evaluations += round.jacobian_evaluations;
  total.wall_time_s += round.wall_time_s;
}

void findPeak(const MotionSamples& samples, int sign, WorstCaseRun& run) {
  run.peak_value = kNaN;
  for (std::size_t k = 0; k < samples.value.size(); ++k) {
    const double v = samples.value[k];
    if (std::isfinite(v) && (!std::isfinite(run.peak_value) || sign * v > sign * run.peak_value)) {
      run.peak_value = v;
      run.peak_time_s = samples.time[k];
    }
  }
}

struct RunContext {
  const Model& model;
  const MotorInputs& inputs;
  const WorstCaseObjective& objective;
  const WorstCaseOptions& options;
  double scale;
  std::vector<double> verification_times;
  double verification_spacing;  // s
  const std::atomic<bool>* cancel;
  std::function<void(double)> progress;  // fraction of this run
};

WorstCaseRun solveRun(const RunContext& c, int start, int sign, const StartSetup& setup) {
  MotionSamples motion;
  WorstCaseRun run;
  run.start = start;
  run.sign = sign;
  double peak_time = setup.peak_time;
  std::vector<double> path_times = pathTimes(c.inputs, c.options.constraint_samples_per_span);
  Eigen::MatrixXd control = setup.control;
  for (;;) {
    run.peak_instant_s = peak_time;
    WorstCaseProblem problem(c.model, c.inputs, c.objective, sign, peak_time, c.scale, path_times, c.options.gravity,
                             c.options.limit_leg_forces);
    std::vector<double> x0(problem.variableCount());
    problem.variables(control, x0.data());
    optimization_detail::IpoptSettings settings;
    settings.max_iterations = c.options.max_iterations;
    settings.tolerance = c.options.tolerance;
    settings.max_wall_time_s = c.options.max_wall_time_s;
    settings.stall_iterations = c.options.stall_iterations;
    settings.stall_tolerance = c.options.stall_tolerance;
    settings.feasibility_tolerance = c.options.constraint_tolerance;
    settings.derivative_test = c.options.derivative_test;
    settings.log = c.options.ipopt_log;
    settings.print_level = c.options.ipopt_print_level;
    settings.cancel = c.cancel;
    const int iterations_before = run.solve.iterations;  // of earlier rounds: the fraction never falls back
    settings.on_iteration = [&](int iteration) {
      if (c.progress)
        c.progress(std::min(1.0, static_cast<double>(iterations_before + iteration) / c.options.max_iterations));
    };
    const IpoptOutcome out = optimization_detail::solveWithIpopt(problem, x0, settings);
    const int offset = run.history.empty() ? 0 : run.history.back().iteration + 1;
    for (IpoptIterate it : out.history) {
      it.iteration += offset;
      run.history.push_back(it);
    }
    addStatistics(run.solve, out.statistics);
    run.constraint_samples = static_cast<int>(problem.pathTimes().size());
    const bool final_ok = out.statistics.converged && out.x_violation <= c.options.constraint_tolerance;
    const std::vector<double>* chosen = &out.x;
    run.best_iterate = false;
    if (!final_ok && !out.best_feasible_x.empty()) {
      chosen = &out.best_feasible_x;
      run.best_iterate = true;
    }
    const bool point_feasible = final_ok || run.best_iterate || out.x_violation <= c.options.constraint_tolerance;
    if (chosen->size() != x0.size()) chosen = &x0;  // Ipopt failed before its first iterate
    control = problem.controlPoints(chosen->data());
    run.optimiser_value = problem.value(chosen->data());
    motion = sampleMotion(c.model, c.inputs, control, c.objective, c.verification_times, c.options.gravity);
    findPeak(motion, sign, run);
    run.limits = checkLimits(c.model, c.inputs, motion, c.options.constraint_tolerance, run.peak_time_s,
                             c.options.limit_leg_forces);
    run.feasible = point_feasible && motion.failed_samples.empty() &&
                   run.limits.max_relative_violation <= c.options.constraint_tolerance;
    if (out.cancelled || !motion.failed_samples.empty()) break;
    if (!run.limits.path_violation_times.empty()) {
      if (run.refinements >= c.options.refinement_rounds) break;
      // Refinement: the instants where a cone or motion limit is exceeded become
      // constraints, and the spans they lie in get twice as many samples
      // per round (a binding cone otherwise just moves between samples).
      const CubicBSpline& spline = c.inputs.spline;
      const int per_span = c.options.constraint_samples_per_span << (run.refinements + 1);
      std::vector<int> spans;
      for (double t : run.limits.path_violation_times) {
        path_times.push_back(t);
        spans.push_back(std::min(static_cast<int>(t / spline.knotSpacing()), spline.spanCount() - 1));
      }
      spans.erase(std::unique(spans.begin(), spans.end()), spans.end());
      for (int j : spans)
        for (int i = 0; i < per_span; ++i) {
          const double t = (j + static_cast<double>(i) / per_span) * spline.knotSpacing();
          if (t > 0.0) path_times.push_back(t);
        }
      std::sort(path_times.begin(), path_times.end());
      path_times.erase(std::unique(path_times.begin(), path_times.end()), path_times.end());
      ++run.refinements;
      continue;
    }
    // Peak search: the motion peaks beyond t*; maximise there instead.
    const bool peak_elsewhere = std::abs(run.peak_time_s - peak_time) > 1.5 * c.verification_spacing &&
                                sign * (run.peak_value - run.optimiser_value) > 1e-4 * std::abs(run.optimiser_value);
    if (!peak_elsewhere || run.peak_moves >= c.options.peak_search_rounds) break;
    peak_time = run.peak_time_s;
    ++run.peak_moves;
  }
  run.control = control;
  return run;
}

void summariseSign(WorstCaseResult& result, WorstCaseSign& sign, const RunContext& context) {
  std::vector<double> peaks;
  int best_feasible = -1;
  for (std::size_t r = 0; r < result.runs.size(); ++r) {
    const WorstCaseRun& run = result.runs[r];
    if (run.sign != sign.sign || !run.feasible) continue;
    // Any feasible run's motion is verified on the grid, so the largest
    // wins whatever Ipopt's status (a converged start must not hide a
    // larger load that an unconverged one found: the unsafe direction).
    const bool better_than =
        best_feasible < 0 || sign.sign * run.peak_value > sign.sign * result.runs[best_feasible].peak_value;
    if (better_than) best_feasible = static_cast<int>(r);
    if (run.ok()) peaks.push_back(run.peak_value);
  }
  sign.best_run = best_feasible;
  // Sampled again from the control points: the same function of the same
  // numbers as the run's own verification, wherever the run was solved.
  if (best_feasible >= 0)
    sign.motion = sampleMotion(context.model, context.inputs, result.runs[best_feasible].control, context.objective,
                               context.verification_times, context.options.gravity);
  sign.converged_runs = static_cast<int>(peaks.size());
  if (peaks.empty()) return;
  std::sort(peaks.begin(), peaks.end(), [&](double a, double b) { return sign.sign * a > sign.sign * b; });
  sign.best = peaks.front();
  sign.worst = peaks.back();
  const std::size_t mid = peaks.size() / 2;
  sign.median = peaks.size() % 2 ? peaks[mid] : 0.5 * (peaks[mid - 1] + peaks[mid]);
}

// One solve to do: a start of a sign from its starting motion.
struct RunRequest {
  int start;
  int sign;
  StartSetup setup;
};

// One process does the solves one after another (a cancel stops the current
// solve and skips the rest).
std::vector<WorstCaseRun> solveRunsHere(RunContext& context, const std::vector<RunRequest>& requests,
                                        const WorstCaseProgress& progress) {
  std::vector<WorstCaseRun> runs;
  for (const RunRequest& request : requests) {
    if (context.cancel && context.cancel->load()) return runs;
    const double done = static_cast<double>(runs.size()) / requests.size();
    context.progress = [&](double f) {
      if (progress) progress(done + f / requests.size());
    };
    runs.push_back(solveRun(context, request.start, request.sign, request.setup));
  }
  return runs;
}

// A solve's run as its worker process sent it; its failure as the exception
// the solve would have thrown in this process.
WorstCaseRun runFromWorker(const ProcessTaskResult& r) {
  if (r.status == ProcessTaskResult::Status::InputError) throw InputError(r.message);
  if (r.status != ProcessTaskResult::Status::Done)
    throw std::runtime_error("worst-case optimisation: a solve failed in its worker process: " + r.message);
  return optimization_detail::decodeRun(r.bytes);
}

// Each solve in its own worker process, `workers` at a time; the runs come
// back in request order, as from solveRunsHere. A cancel kills the running
// solves: they are left out.
std::vector<WorstCaseRun> solveRunsInProcesses(RunContext& context, const std::vector<RunRequest>& requests,
                                               int workers, const WorstCaseProgress& progress) {
  const int total = static_cast<int>(requests.size());
  const ProcessTask task = [&](int index, const TaskProgress& report) {
    context.progress = report;
    const RunRequest& request = requests[index];
    return optimization_detail::encodeRun(solveRun(context, request.start, request.sign, request.setup));
  };
  std::vector<double> fractions(total, 0.0);
  const auto report = [&](int index, double f) {
    fractions[index] = f;
    if (progress) progress(std::accumulate(fractions.begin(), fractions.end(), 0.0) / total);
  };
  std::vector<WorstCaseRun> runs;
  for (const ProcessTaskResult& r : runInProcesses(total, workers, task, report, context.cancel))
    if (r.status != ProcessTaskResult::Status::NotRun) runs.push_back(runFromWorker(r));  // NotRun: cancelled
  return runs;
}

std::vector<WorstCaseRun> solveRuns(RunContext& context, const std::vector<RunRequest>& requests, int workers,
                                    const WorstCaseProgress& progress) {
  if (requests.empty()) return {};
  return std::min<std::size_t>(workers, requests.size()) <= 1
             ? solveRunsHere(context, requests, progress)
             : solveRunsInProcesses(context, requests, workers, progress);
}

// Every start of every sign, sign-major.
std::vector<RunRequest> allRequests(const std::vector<int>& signs, const std::vector<StartSetup>& starts) {
  std::vector<RunRequest> requests;
  for (int sign : signs)
    for (std::size_t k = 0; k < starts.size(); ++k) requests.push_back({static_cast<int>(k), sign, starts[k]});
  return requests;
}

// Per sign, the `keep` screening runs that reached the largest value at their
// t* (feasible or not: after a few iterations the point is rarely exactly
// feasible yet), continued from the motion each reached.
std::vector<RunRequest> bestScreened(const std::vector<WorstCaseRun>& screening, const std::vector<int>& signs,
                                     int keep) {
  std::vector<RunRequest> requests;
  for (int sign : signs) {
    std::vector<const WorstCaseRun*> of_sign;
    for (const WorstCaseRun& run : screening)
      if (run.sign == sign && std::isfinite(run.optimiser_value)) of_sign.push_back(&run);
    std::stable_sort(of_sign.begin(), of_sign.end(), [&](const WorstCaseRun* a, const WorstCaseRun* b) {
      return sign * a->optimiser_value > sign * b->optimiser_value;
    });
    for (int k = 0; k < keep && k < static_cast<int>(of_sign.size()); ++k)
      requests.push_back({of_sign[k]->start, sign, StartSetup{of_sign[k]->peak_instant_s, of_sign[k]->control}});
  }
  return requests;
}

struct ScreenedRuns {
  std::vector<WorstCaseRun> screening;  // sign-major, in start order
  std::vector<WorstCaseRun> runs;       // sign-major, the best screens first
};

// Progress by iterations: a screen is screening_iterations, a full solve
// counted as a few times that.
constexpr double kFullSolveWeight = 4.0;

// In this process: every screen, then the continued solves.
ScreenedRuns solveScreenedHere(RunContext& screen_context, RunContext& context, const std::vector<StartSetup>& starts,
                               const WorstCaseProgress& progress) {
  const WorstCaseOptions& o = context.options;
  const double share = starts.size() / (starts.size() + kFullSolveWeight * o.starts);
  ScreenedRuns out;
  out.screening = solveRunsHere(screen_context, allRequests(o.signs, starts), [&](double f) {
    if (progress) progress(share * f);
  });
  out.runs = solveRunsHere(context, bestScreened(out.screening, o.signs, o.starts), [&](double f) {
    if (progress) progress(share + (1.0 - share) * f);
  });
  return out;
}

// In worker processes, one queue: a sign's continued solves start as soon as
// its own screening is complete, ahead of the other sign's screens, so that
// no core waits for the slowest screen of all. The choice of the continued
// starts depends only on that sign's screens: the same runs as
// solveScreenedHere, in the same order.
ScreenedRuns solveScreenedInProcesses(RunContext& screen_context, RunContext& context,
                                      const std::vector<StartSetup>& starts, int workers,
                                      const WorstCaseProgress& progress) {
  const std::vector<int>& signs = context.options.signs;
  const int per_sign = static_cast<int>(starts.size()), keep = context.options.starts;
  const int screens = static_cast<int>(signs.size()) * per_sign;
  struct Pending {
    int id;
    bool screen;
    RunRequest request;
  };
  // The signs' screens alternate, so that both signs' screenings end at
  // about the same time and their continued solves run side by side.
  std::deque<Pending> queue;
  const std::vector<RunRequest> screen_requests = allRequests(signs, starts);
  for (int k = 0; k < per_sign; ++k)
    for (std::size_t g = 0; g < signs.size(); ++g) {
      const int id = static_cast<int>(g) * per_sign + k;
      queue.push_back({id, true, screen_requests[id]});
    }
  std::vector<std::optional<WorstCaseRun>> screened(screens);
  std::vector<std::vector<std::optional<WorstCaseRun>>> continued(signs.size());
  std::vector<int> screens_done(signs.size(), 0);
  std::vector<double> fractions(screens + signs.size() * keep, 0.0);
  const double total_weight = screens + kFullSolveWeight * signs.size() * keep;
  auto weight = [&](int id) { return id < screens ? 1.0 : kFullSolveWeight; };

  const NextTask next = [&]() -> std::optional<QueuedTask> {
    if (queue.empty()) return std::nullopt;
    const Pending p = queue.front();
    queue.pop_front();
    RunContext& c = p.screen ? screen_context : context;
    return QueuedTask{
        p.id, [&c, p](const TaskProgress& report) {
          c.progress = report;
          return optimization_detail::encodeRun(solveRun(c, p.request.start, p.request.sign, p.request.setup));
        }};
  };
  const TaskDone done = [&](int id, ProcessTaskResult r) {
    fractions[id] = 1.0;
    WorstCaseRun run = runFromWorker(r);
    if (id >= screens) {
      const int g = (id - screens) / keep, j = (id - screens) % keep;
      continued[g][j] = std::move(run);
      return;
    }
    const int g = id / per_sign;
    screened[id] = std::move(run);
    if (++screens_done[g] < per_sign) return;
    std::vector<WorstCaseRun> of_sign;
    for (int k = 0; k < per_sign; ++k) of_sign.push_back(*screened[g * per_sign + k]);
    const std::vector<RunRequest> best = bestScreened(of_sign, {signs[g]}, keep);
    continued[g].resize(best.size());
    for (int j = static_cast<int>(best.size()); j-- > 0;) queue.push_front({screens + g * keep + j, false, best[j]});
  };
  const auto report = [&](int id, double f) {
    fractions[id] = f;
    double sum = 0.0;
    for (std::size_t i = 0; i < fractions.size(); ++i) sum += weight(static_cast<int>(i)) * fractions[i];
    if (progress) progress(sum / total_weight);
  };
  runProcessQueue(workers, next, done, report, context.cancel);

  ScreenedRuns out;
  for (std::optional<WorstCaseRun>& run : screened)
    if (run) out.screening.push_back(std::move(*run));
  for (auto& of_sign : continued)
    for (std::optional<WorstCaseRun>& run : of_sign)
      if (run) out.runs.push_back(std::move(*run));
  return out;
}

int workerCount(const WorstCaseOptions& o, int solves) {
  if (o.derivative_test || !o.ipopt_log.empty()) return 1;  // one log file, one checker output
  return std::clamp(o.workers > 0 ? o.workers : availableCores(), 1, solves);
}

std::string resultMessage(const WorstCaseResult& result) {
  std::ostringstream s;
  s.precision(4);
  s << result.objective << ":";
  for (std::size_t i = 0; i < result.signs.size(); ++i) {
    const WorstCaseSign& sign = result.signs[i];
    s << (i ? "," : "") << (sign.sign > 0 ? " max" : " min");
    if (sign.best_run < 0) {
      s << " no feasible motion (Ipopt: ";
      for (const WorstCaseRun& run : result.runs)
        if (run.sign == sign.sign) s << run.solve.status << ' ';
      s << ")";
      continue;
    }
    const WorstCaseRun& best = result.runs[sign.best_run];
    s << ' ' << best.peak_value << ' ' << result.unit << " at " << best.peak_time_s << " s";
    if (!best.ok() || best.best_iterate) s << " (best feasible iterate; Ipopt " << best.solve.status << ")";
    s << " [" << sign.converged_runs << "/" << result.options.starts << " starts converged]";
  }
  s << "; static " << (result.static_estimate.applies ? "estimate alpha I + M_L " : "value at rest ")
    << result.static_estimate.value << ' ' << result.unit;
  return s.str();
}

}  // namespace

WorstCaseResult solveWorstCase(const Model& model, const WorstCaseObjective& objective, const WorstCaseOptions& options,
                               const WorstCaseProgress& progress, const std::atomic<bool>* cancel) {
  const auto started = std::chrono::steady_clock::now();
  checkOptions(options);
  checkObjective(model, objective);
  const MotorInputs inputs =
      motorInputs(model, options.control_points, options.t_end, options.move_hexapod, options.move_axes);
  if (std::none_of(inputs.motors.begin(), inputs.motors.end(), [](const MotorInput& m) { return m.moving; }))
    throw InputError("worst-case optimisation: no motor moves, expected the hexapod or a serial axis to move");
  for (const MotorInput& m : inputs.motors)
    if (m.bounded && !(m.neutral > m.min && m.neutral < m.max))
      throw InputError("worst-case optimisation: " + m.name + " neutral " + formatNumber(m.neutral) +
                       " outside its range [" + formatNumber(m.min) + ", " + formatNumber(m.max) + "]");

  WorstCaseResult result;
  result.objective = objective.label();
  result.unit = objective.unit();
  result.options = options;
  result.static_estimate = staticEstimate(model, objective, options.gravity);
  const double scale = std::max(std::abs(result.static_estimate.value), 1.0);
  const int verification_intervals =
      inputs.spline.spanCount() * options.constraint_samples_per_span * options.verification_density;
  RunContext context{model,
                     inputs,
                     objective,
                     options,
                     scale,
                     uniformTimes(options.t_end, verification_intervals),
                     options.t_end / verification_intervals,
                     cancel,
                     {}};
  const int screening = options.screening_starts;
  const std::vector<StartSetup> starts = startSetups(inputs, options, screening > 0 ? screening : options.starts);
  const int solves =
      static_cast<int>(options.signs.size()) * (screening > 0 ? screening + options.starts : options.starts);
  const int workers = workerCount(options, solves);
  if (screening > 0) {
    // Screening: every start for a few iterations, as it is (no refinement,
    // no move of t*), then the best `starts` of each sign solved to the end.
    WorstCaseOptions screen = options;
    screen.max_iterations = options.screening_iterations;
    screen.refinement_rounds = 0;
    screen.peak_search_rounds = 0;
    screen.stall_iterations = 0;
    RunContext screen_context{
        model, inputs, objective, screen, scale, context.verification_times, context.verification_spacing, cancel, {}};
    ScreenedRuns screened = workers > 1 ? solveScreenedInProcesses(screen_context, context, starts, workers, progress)
                                        : solveScreenedHere(screen_context, context, starts, progress);
    result.screening = std::move(screened.screening);
    result.runs = std::move(screened.runs);
  } else {
    result.runs = solveRuns(context, allRequests(options.signs, starts), workers, progress);
  }
  result.ok = true;
  for (int sign : options.signs) {
    WorstCaseSign s;
    s.sign = sign;
    summariseSign(result, s, context);
    result.ok = result.ok && s.best_run >= 0 && s.converged_runs > 0;
    result.signs.push_back(std::move(s));
  }
  result.message = resultMessage(result);
  if (cancel && cancel->load()) {
    result.ok = false;
    result.message = "cancelled; " + result.message;
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (progress) progress(1.0);
  return result;
}

}  // namespace stewart
