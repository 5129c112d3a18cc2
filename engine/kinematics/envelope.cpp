#include "engine/kinematics/envelope.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A short name of the limit a violation crossed: "leg 3 stroke max".
std::string limitName(const Model& model, const LimitViolation& v) {
  const std::string actuator = (model.isRotary() ? "crank " : "leg ") + std::to_string(v.index + 1);
  const char* side = v.value > v.limit ? "max" : "min";
  switch (v.kind) {
    case LimitViolation::Kind::Unreachable:
      return actuator + " cannot close";
    case LimitViolation::Kind::Stroke:
      return actuator + " stroke " + side;
    case LimitViolation::Kind::ActuatorAngle:
      return actuator + " angle " + side;
    case LimitViolation::Kind::LowerCone:
      return actuator + " lower joint cone";
    case LimitViolation::Kind::UpperCone:
      return actuator + " upper joint cone";
    case LimitViolation::Kind::FixedCoordinate:
      return "fixed coordinate";
    case LimitViolation::Kind::SerialAxisRange:
      return "serial axis " + std::to_string(v.index + 7) + " range";
    case LimitViolation::Kind::PoseRange:
      return std::string(poseCoordinateName(v.index)) + " motion limit " + side;
    case LimitViolation::Kind::ConditionNumber:
      return "condition number bound";
  }
  return "a limit";
}

bool within(const Model& model, int coordinate, double s) {
  Pose pose = model.home;
  pose[coordinate] += s;
  return inverseKinematics(model, pose).withinLimits();
}

std::string limitAt(const Model& model, int coordinate, double s) {
  Pose pose = model.home;
  pose[coordinate] += s;
  const IkResult ik = inverseKinematics(model, pose);
  if (!ik.reachable) {
    for (int i = 0; i < ik.actuators.size(); ++i)
      if (std::isnan(ik.actuators[i]))
        return (model.isRotary() ? "crank " : "leg ") + std::to_string(i + 1) + " cannot close";
    return "unreachable";
  }
  return ik.violations.empty() ? "a limit" : limitName(model, ik.violations.front());
}

// The excursion one way (direction +1 or -1): march out in steps of `step`
// up to `bound`, then bisect the first failing step down to `tolerance`.
double excursion(const Model& model, int coordinate, int direction, double step, double bound, double tolerance,
                 std::string& limit) {
  double inside = 0.0;
  for (double s = step; s <= bound + 0.5 * step; s += step) {
    if (!within(model, coordinate, direction * s)) {
      double outside = s;
      while (outside - inside > tolerance) {
        const double mid = 0.5 * (inside + outside);
        (within(model, coordinate, direction * mid) ? inside : outside) = mid;
      }
      limit = limitAt(model, coordinate, direction * outside);
      return direction * inside;
    }
    inside = s;
  }
  limit = "search bound";
  return direction * inside;
}

// min over actuators of limit_i / |J_ic|, and which actuator binds.
double rateLimit(const Eigen::VectorXd& column, const std::vector<double>& limits, int& actuator) {
  double best = kInf;
  actuator = -1;
  for (int i = 0; i < column.size(); ++i) {
    if (!(limits[i] > 0.0) || std::abs(column[i]) < 1e-12) continue;
    const double rate = limits[i] / std::abs(column[i]);
    if (rate < best) {
      best = rate;
      actuator = i;
    }
  }
  return best;
}

// "leg 3" (or "crank 3"), "none" without a binding actuator.
std::string rateLimitName(const Model& model, int actuator) {
  if (actuator < 0) return "none";
  return (model.isRotary() ? "crank " : "leg ") + std::to_string(actuator + 1);
}

}  // namespace

MotionEnvelope motionEnvelope(const Model& limited_model, double tolerance, bool mechanical) {
  Model mechanism;
  if (mechanical) {
    mechanism = limited_model;
    mechanism.motion_limits = MotionLimits{};
  }
  const Model& model = mechanical ? mechanism : limited_model;
  const IkResult home = inverseKinematics(model, model.home);
  if (!home.withinLimits())
    throw InputError("motion envelope: the home pose is not within the limits (" +
                     (home.violations.empty() ? std::string("unreachable") : home.violations.front().describe()) +
                     "), expected a home pose inside every limit");
  const JacobianReport jacobian = analyzeJacobian(model, model.home);
  std::vector<double> velocity_limits, acceleration_limits;
  for (const ActuatorLimits& l : model.actuator_limits) {
    velocity_limits.push_back(l.max_velocity);
    acceleration_limits.push_back(l.max_acceleration);
  }
  MotionEnvelope envelope;
  envelope.condition_number = jacobian.condition_number;
  int column = 0;
  for (int c = 0; c < 6; ++c) {
    if (!model.free_coordinates[c]) continue;
    DofEnvelope dof;
    dof.coordinate = c;
    const bool angle = c >= 3;
    // Steps of 1/500 of the platform's size (or 0.1 deg), out to ten times its
    // size (or half a turn): finer than any limit's basin on real platforms.
    const double step = angle ? 0.1 * std::numbers::pi / 180.0 : 0.002 * model.characteristic_length;
    const double bound = angle ? std::numbers::pi : 10.0 * model.characteristic_length;
    dof.max = excursion(model, c, +1, step, bound, tolerance, dof.max_limit);
    dof.min = excursion(model, c, -1, step, bound, tolerance, dof.min_limit);
    const Eigen::VectorXd rates = jacobian.dof_jacobian.col(column++);
    dof.max_velocity = rateLimit(rates, velocity_limits, dof.velocity_actuator);
    dof.max_acceleration = rateLimit(rates, acceleration_limits, dof.acceleration_actuator);
    dof.velocity_limit = rateLimitName(model, dof.velocity_actuator);
    dof.acceleration_limit = rateLimitName(model, dof.acceleration_actuator);
    // The motion limits bound the same rates directly (at home the pose
    // coordinates' rates are the twist's components).
    const MotionLimits& ml = model.motion_limits;
    if (ml.max_velocity[c] > 0.0 && ml.max_velocity[c] < dof.max_velocity) {
      dof.max_velocity = ml.max_velocity[c];
      dof.velocity_actuator = -1;
      dof.velocity_limit = std::string(poseCoordinateName(c)) + " motion limit";
    }
    if (ml.max_acceleration[c] > 0.0 && ml.max_acceleration[c] < dof.max_acceleration) {
      dof.max_acceleration = ml.max_acceleration[c];
      dof.acceleration_actuator = -1;
      dof.acceleration_limit = std::string(poseCoordinateName(c)) + " motion limit";
    }
    envelope.dofs.push_back(dof);
  }
  return envelope;
}

}  // namespace stewart
