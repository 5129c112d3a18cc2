#include "engine/project/platform_parser.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "engine/kinematics/kinematics.hpp"
#include "engine/project/geometry_generators.hpp"

namespace stewart::project_detail {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kUnitTolerance = 1e-6;  // how far from unit length a given direction may be

const NumberRule kAnyLength = anyNumber("m");
const NumberRule kAnyAngleDeg = anyNumber("deg");

std::string legTag(int i) {
  return "leg " + std::to_string(i + 1);
}

// Reads a direction that must be unit length (within kUnitTolerance) and returns it normalised.
Vec3 readUnitVector(const json& v, const Location& at) {
  const Vec3 d = readVec3(v, at, anyNumber());
  if (std::abs(d.norm() - 1.0) > kUnitTolerance)
    fail(at, "not a unit vector (length " + formatNumber(d.norm()) + ")", v, "a unit vector");
  return d.normalized();
}

// --- Geometry --------------------------------------------------------------

// Geometry as parsed: the legs, the home pose the geometry implies (if any) and,
// for generated 6-RSS, the home crank angle it was built for.
struct ParsedGeometry {
  std::vector<Leg> legs;
  std::optional<Pose> implied_home;
  bool explicit_legs = false;  // "legs" given joint by joint (else generated from a layout)
};

ParsedGeometry parseHexapodGeometry(ObjectReader g) {
  ParsedGeometry out;
  if (const json* legs = g.optional("legs")) {
    const Location at = g.at("legs");
    requireArray(*legs, at, 6, 6, "leg objects {\"base\", \"platform\"}");
    for (std::size_t i = 0; i < 6; ++i) {
      ObjectReader leg(legs->at(i), at.child(i));
      Leg& l = out.legs.emplace_back();
      l.base = leg.vec3("base", kAnyLength);
      l.platform = leg.vec3("platform", kAnyLength);
      leg.finish();
    }
    g.finish();
    out.explicit_legs = true;
    return out;
  }
  HexapodLayout layout;
  layout.base_radius = g.number("base_radius", positive("m"));
  layout.platform_radius = g.number("platform_radius", positive("m"));
  layout.base_pair_angle =
      g.angleDeg("base_pair_angle_deg", {.lower = 0, .upper = 120, .upper_open = true, .unit = "deg"});
  layout.platform_pair_angle =
      g.angleDeg("platform_pair_angle_deg", {.lower = 0, .upper = 120, .upper_open = true, .unit = "deg"});
  layout.base_joint_height = g.number("base_joint_height", 0.0, kAnyLength);
  layout.platform_joint_height = g.number("platform_joint_height", 0.0, kAnyLength);
  layout.base_rotation = g.angleDeg("base_rotation_deg", 0.0, closedRange(-360, 360, "deg"));
  layout.platform_rotation = g.angleDeg("platform_rotation_deg", 0.0, closedRange(-360, 360, "deg"));
  g.finish();
  out.legs = hexapodLegs(layout);
  return out;
}

// Side length of a joint pair: it must fit on its circle (a chord).
double readSideLength(ObjectReader& g, std::string_view key, double radius, std::string_view radius_key) {
  const double side = g.number(key, positive("m"));
  if (side >= 2.0 * radius)
    fail(g.at(key),
         "must be shorter than the diameter of " + std::string(radius_key) + " (" + formatNumber(2 * radius) + " m)",
         side, "a number < " + formatNumber(2 * radius) + " (m)");
  return side;
}

ParsedGeometry parseRss6Explicit(ObjectReader& g) {
  ParsedGeometry out;
  const json& legs = *g.optional("legs");
  const Location at = g.at("legs");
  requireArray(legs, at, 6, 6, "leg objects {\"pivot\", \"crank_u\", \"crank_v\", \"platform\", ...}");
  for (std::size_t i = 0; i < 6; ++i) {
    ObjectReader leg(legs.at(i), at.child(i));
    Leg& l = out.legs.emplace_back();
    l.base = leg.vec3("pivot", kAnyLength);
    l.crank_u = readUnitVector(leg.required("crank_u", "a unit vector"), leg.at("crank_u"));
    l.crank_v = readUnitVector(leg.required("crank_v", "a unit vector"), leg.at("crank_v"));
    const double dot = l.crank_u.dot(l.crank_v);
    if (std::abs(dot) > kUnitTolerance)
      fail(leg.at("crank_v"), "not orthogonal to crank_u (dot product " + formatNumber(dot) + ")",
           legs.at(i)["crank_v"], "a unit vector orthogonal to crank_u");
    l.crank_v = (l.crank_v - l.crank_v.dot(l.crank_u) * l.crank_u).normalized();  // exact orthonormal pair
    l.platform = leg.vec3("platform", kAnyLength);
    l.crank_length = leg.number("crank_length", positive("m"));
    l.rod_length = leg.number("rod_length", positive("m"));
    const json* branch = leg.optional("branch");
    l.crank_branch = branch ? readInteger(*branch, leg.at("branch"), -1, 1) : 1;
    if (l.crank_branch == 0) fail(leg.at("branch"), "must be +1 or -1", *branch, "1 or -1");
    leg.finish();
  }
  g.finish();
  out.explicit_legs = true;
  return out;
}

ParsedGeometry parseRss6Geometry(ObjectReader g) {
  if (g.has("legs")) return parseRss6Explicit(g);
  Rss6Layout layout;
  layout.base_radius = g.number("base_radius", positive("m"));
  layout.platform_radius = g.number("platform_radius", positive("m"));
  layout.base_side_length = readSideLength(g, "base_side_length", layout.base_radius, "base_radius");
  layout.platform_side_length = readSideLength(g, "platform_side_length", layout.platform_radius, "platform_radius");
  layout.platform_rotation = g.angleDeg("platform_rotation_deg", 0.0, closedRange(-360, 360, "deg"));
  layout.crank_length = g.number("crank_length", positive("m"));
  layout.rod_length = g.number("rod_length", positive("m"));
  layout.home_height = g.number("home_height", positive("m"));
  layout.home_crank_angle = g.angleDeg("home_crank_angle_deg", closedRange(-90, 90, "deg"));
  g.finish();
  const Rss6Geometry geometry = rss6Legs(layout);
  if (!geometry.rod_reaches)
    fail(g.at("rod_length"),
         "too short to reach the platform joints at the home height with the cranks at the home angle",
         layout.rod_length, "a number >= " + formatNumber(geometry.horizontal_reach) + " (m)");
  return {geometry.legs, makePose(0, 0, layout.home_height, 0, 0, 0)};
}

ParsedGeometry parseLiftGeometry(ObjectReader g) {
  LiftLayout layout;
  layout.pivot_radius = g.number("pivot_radius", positive("m"));
  layout.pivot_height = g.number("pivot_height", 0.0, kAnyLength);
  layout.arm_length = g.number("arm_length", positive("m"));
  layout.rod_length = g.number("rod_length", positive("m"));
  const bool by_radius = g.has("platform_radius"), by_side = g.has("platform_side_length");
  if (by_radius == by_side)
    failWithout(g.at(by_radius ? "platform_side_length" : "platform_radius"),
                by_radius ? "platform_radius and platform_side_length are alternatives" : "missing required key",
                "exactly one of platform_radius and platform_side_length (m)");
  layout.platform_radius = by_radius ? g.number("platform_radius", positive("m"))
                                     : g.number("platform_side_length", positive("m")) / std::sqrt(3.0);
  layout.platform_joint_height = g.number("platform_joint_height", 0.0, kAnyLength);
  static constexpr std::array<std::string_view, 2> kDirections{"inward", "outward"};
  layout.arms_inward = g.choice("arm_direction", "inward", kDirections) == "inward";
  const double home_height = g.number("home_height", positive("m"));
  g.finish();
  return {liftLegs(layout), makePose(0, 0, home_height, 0, 0, 0)};
}

// --- Plausibility ---------------------------------------------------------------

std::string pointText(const Vec3& v) {
  // Appended, not "literal" + string: g++ 12 warns falsely (-Wrestrict) on that.
  std::string text(1, '[');
  for (int k = 0; k < 3; ++k) {
    if (k > 0) text += ", ";
    text += formatNumber(v[k]);
  }
  return text + "]";
}

// No two base joints (crank pivots) and no two platform joints at one point:
// such legs act as one (six identical legs are a single leg). Generated layouts
// collide through a hexapod's pair angle of 0 or a vanishing radius.
void checkDistinctJoints(const Model& m, const Location& geometry_at, bool explicit_legs) {
  double size = 0.0;
  for (const Leg& leg : m.legs) size = std::max({size, leg.base.norm(), leg.platform.norm()});
  const double same = 1e-3 * size;  // joints closer than 0.1 % of the model size are one point
  const bool rotary = m.family != Family::Hexapod;
  for (const bool base : {true, false}) {
    const char* key = base ? (rotary ? "pivot" : "base") : "platform";
    const char* noun = base ? (rotary ? "crank pivot" : "base joint") : "platform joint";
    for (int j = 1; j < m.legCount(); ++j) {
      for (int i = 0; i < j; ++i) {
        const Vec3& a = base ? m.legs[i].base : m.legs[i].platform;
        const Vec3& b = base ? m.legs[j].base : m.legs[j].platform;
        if ((a - b).norm() > same) continue;
        const Location at = explicit_legs ? geometry_at.child("legs").child(j).child(key) : geometry_at;
        const char* why = explicit_legs                 ? ""
                          : m.family == Family::Hexapod ? " (a pair angle of 0 puts a pair's joints together)"
                                                        : " (the radius is too small to keep the joints apart)";
        failWithout(
            at, legTag(j) + "'s " + noun + " " + pointText(b) + " is at the same point as " + legTag(i) + "'s" + why,
            std::string("a distinct ") + noun + " per leg");
      }
    }
  }
}

// At home every platform joint lies above its leg's base joint (the crank
// pivot of a rotary leg): a platform below its base is a geometry typed upside
// down (or a home pose with the wrong sign), not a machine of these families.
void checkPlatformAboveBase(const Model& m, const Location& home_at) {
  const Mat3 R = rotationOf(m.home);
  for (int i = 0; i < m.legCount(); ++i) {
    const double top = m.home[kZ] + (R * m.legs[i].platform).z();
    const double bottom = m.legs[i].base.z();
    if (top > bottom) continue;
    failWithout(home_at,
                legTag(i) + "'s platform joint is at z = " + formatNumber(top) + " m at the home pose, not above its " +
                    (m.isRotary() ? "crank pivot" : "base joint") + " (z = " + formatNumber(bottom) + " m)",
                "a platform above its base: every platform joint higher than its leg's base joint at home");
  }
}

// --- Home, actuators, joints -------------------------------------------------

Pose parseHome(ObjectReader& platform, Family family, const std::optional<Pose>& implied) {
  const json* home = platform.optional("home");
  if (!home) {
    if (!implied)
      failWithout(platform.at("home"), "missing required key", "an object {\"position\", \"orientation_deg\"}");
    return *implied;
  }
  const Location at = platform.at("home");
  const Pose pose = parsePoseBlock(ObjectReader(*home, at), implied.value_or(Pose::Zero()));
  if (family == Family::Rss3Lift) {
    // Paper 002: the lift's guidance holds x, y and yaw at zero.
    if (pose[kX] != 0.0 || pose[kY] != 0.0)
      fail(at.child("position"), "the lift cannot move in x or y", (*home)["position"], "[0, 0, z]");
    if (pose[kYaw] != 0.0)
      fail(at.child("orientation_deg"), "the lift cannot yaw", (*home)["orientation_deg"], "[roll, pitch, 0]");
  }
  return pose;
}

// Reads actuator keys into `limits`, starting from `base` (optional keys keep its values).
ActuatorLimits readActuatorBlock(ObjectReader& a, bool rotary, const ActuatorLimits* base) {
  ActuatorLimits l = base ? *base : ActuatorLimits{};
  const auto read = [&](std::string_view key, double& field, const NumberRule& rule, double scale) {
    if (base) {
      field = a.number(key, field / scale, rule) * scale;
    } else {
      field = a.number(key, rule) * scale;
    }
  };
  const auto readOptional = [&](std::string_view key, double& field, const NumberRule& rule, double scale) {
    field = a.number(key, field / scale, rule) * scale;
  };
  if (rotary) {
    read("min_deg", l.min, closedRange(-360, 360, "deg"), kDeg);
    read("max_deg", l.max, closedRange(-360, 360, "deg"), kDeg);
    readOptional("max_velocity_deg", l.max_velocity, nonNegative("deg/s"), kDeg);
    readOptional("max_acceleration_deg", l.max_acceleration, nonNegative("deg/s^2"), kDeg);
    readOptional("max_torque", l.max_force, nonNegative("N m"), 1.0);
  } else {
    read("min", l.min, nonNegative("m"), 1.0);
    read("max", l.max, positive("m"), 1.0);
    readOptional("max_velocity", l.max_velocity, nonNegative("m/s"), 1.0);
    readOptional("max_acceleration", l.max_acceleration, nonNegative("m/s^2"), 1.0);
    readOptional("max_force", l.max_force, nonNegative("N"), 1.0);
  }
  const std::string max_key = rotary ? "max_deg" : "max";
  const double scale = rotary ? kDeg : 1.0;
  if (!(l.max > l.min)) {
    const std::string unit = rotary ? " deg" : " m";
    const json got = a.has(max_key) ? *a.optional(max_key) : json(l.max / scale);
    fail(a.at(max_key), "must exceed min (" + formatNumber(l.min / scale) + unit + ")", got,
         "a number > " + formatNumber(l.min / scale));
  }
  return l;
}

std::vector<ActuatorLimits> parseActuators(ObjectReader a, bool rotary, int n) {
  const ActuatorLimits common = readActuatorBlock(a, rotary, nullptr);
  std::vector<ActuatorLimits> limits(n, common);
  if (const json* per_leg = a.optional("per_leg")) {
    const Location at = a.at("per_leg");
    requireArray(*per_leg, at, n, n, "objects (one per leg) overriding some actuator keys");
    for (int i = 0; i < n; ++i) {
      ObjectReader leg(per_leg->at(i), at.child(i));
      limits[i] = readActuatorBlock(leg, rotary, &common);
      leg.finish();
    }
  }
  a.finish();
  return limits;
}

// For the lift the assembly branch is the one whose home arm angle lies in the
// arm's range (nearest the middle if both do).
void chooseLiftBranches(Model& m, const Location& geometry_at, const Location& home_at) {
  for (int i = 0; i < m.legCount(); ++i) {
    Leg& leg = m.legs[i];
    const Vec3 P = m.home.head<3>() + rotationOf(m.home) * leg.platform;
    const ActuatorLimits& lim = m.actuator_limits[i];
    const double middle = 0.5 * (lim.min + lim.max);
    double best = std::numeric_limits<double>::infinity();
    bool closes = false;
    for (int branch : {1, -1}) {
      const auto q = crankAngle(leg, P, branch);
      if (!q) continue;
      closes = true;
      if (*q < lim.min || *q > lim.max) continue;
      if (std::abs(*q - middle) < best) {
        best = std::abs(*q - middle);
        leg.crank_branch = branch;
      }
    }
    if (!closes)
      fail(geometry_at.child("rod_length"),
           legTag(i) + ": arm and rod cannot reach the platform joint at the home pose", leg.rod_length,
           "a rod that closes the loop at home");
    if (!std::isfinite(best))
      failWithout(home_at, legTag(i) + ": no arm angle within the actuator range reaches the home pose",
                  "a home pose inside the arm range");
  }
}

// The home pose must be assembled and inside every actuator range.
std::vector<double> checkHomeInRange(const Model& m, const Location& geometry_at, const Location& home_at) {
  std::vector<double> q_home(m.legCount());
  for (int i = 0; i < m.legCount(); ++i) {
    const auto q = actuatorAt(m.legs[i], m.isRotary(), m.home);
    if (!q)
      fail(geometry_at, legTag(i) + ": the rod cannot close the loop at the home pose", m.legs[i].rod_length,
           "a rod length that reaches the platform joint");
    const ActuatorLimits& lim = m.actuator_limits[i];
    if (*q < lim.min || *q > lim.max) {
      const double s = m.isRotary() ? 1.0 / kDeg : 1.0;
      const char* unit = m.isRotary() ? " deg" : " m";
      failWithout(home_at,
                  legTag(i) + " is at " + formatNumber(*q * s) + unit +
                      " at the home pose, outside its actuator range [" + formatNumber(lim.min * s) + ", " +
                      formatNumber(lim.max * s) + "]" + unit,
                  "a home pose inside every actuator range");
    }
    q_home[i] = *q;
  }
  return q_home;
}

void readExplicitAxes(ObjectReader& joints, std::string_view key, std::vector<Leg>& legs, bool lower) {
  const json* axes = joints.optional(key);
  if (!axes) return;
  const Location at = joints.at(key);
  requireArray(*axes, at, legs.size(), legs.size(), "unit vectors, one per leg");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const Vec3 axis = readUnitVector(axes->at(i), at.child(i));
    (lower ? legs[i].lower_joint_axis : legs[i].upper_joint_axis) = axis;
  }
}

void parseJoints(const json* joints, const Location& at, Model& m, const std::vector<double>& q_home) {
  for (int i = 0; i < m.legCount(); ++i) setNeutralJointAxes(m.legs[i], m.isRotary(), m.home, q_home[i]);
  if (!joints) return;
  ObjectReader j(*joints, at);
  const NumberRule cone{.lower = 0, .upper = 180, .upper_open = true, .unit = "deg"};
  m.joint_limits.lower_cone_max = j.angleDeg("lower_cone_max_deg", 0.0, cone);
  m.joint_limits.upper_cone_max = j.angleDeg("upper_cone_max_deg", 0.0, cone);
  readExplicitAxes(j, "lower_axes", m.legs, true);
  readExplicitAxes(j, "upper_axes", m.legs, false);
  j.finish();
}

// --- Motion limits (the Cartesian envelope) ---------------------------------

constexpr std::array<std::string_view, 6> kCoordinateKeys{"x", "y", "z", "roll", "pitch", "yaw"};

// One coordinate's block: {"min", "max", "max_velocity", "max_acceleration"}
// in m, m/s, m/s^2 (x y z) or the same keys with "_deg" in deg, deg/s,
// deg/s^2 (roll pitch yaw); every key optional.
void parseCoordinateLimits(ObjectReader c, int coordinate, MotionLimits& limits) {
  const bool angle = coordinate >= 3;
  const std::string suffix = angle ? "_deg" : "";
  const double scale = angle ? kDeg : 1.0;
  const std::string unit = angle ? "deg" : "m";
  // Every key is asked for (optional), so an unknown one is named with the known ones.
  const auto read = [&](const std::string& key, double fallback, const NumberRule& rule) {
    const json* value = c.optional(key);
    return value ? readNumber(*value, c.at(key), rule) * scale : fallback;
  };
  const double min = read("min" + suffix, limits.min[coordinate], {.upper = 0, .unit = unit});
  const double max = read("max" + suffix, limits.max[coordinate], {.lower = 0, .unit = unit});
  if (!(max > min))
    fail(c.at("max" + suffix), "the range must not be empty",
         c.has("max" + suffix) ? *c.optional("max" + suffix) : json(0), "a number > min");
  limits.min[coordinate] = min;
  limits.max[coordinate] = max;
  limits.max_velocity[coordinate] = read("max_velocity" + suffix, 0.0, positive(unit + "/s"));
  limits.max_acceleration[coordinate] = read("max_acceleration" + suffix, 0.0, positive(unit + "/s^2"));
  c.finish();
}

void parseMotionLimits(const json* block, const Location& at, Model& m) {
  if (!block) return;
  ObjectReader r(*block, at);
  for (int c = 0; c < 6; ++c) {
    const std::string key(kCoordinateKeys[c]);
    if (!r.has(key)) continue;
    if (!m.free_coordinates[c])
      failWithout(r.at(key), std::string("the ") + familyName(m.family) + " cannot move in " + key,
                  "limits only on the coordinates it moves");
    parseCoordinateLimits(r.object(key), c, m.motion_limits);
  }
  m.motion_limits.max_condition_number = r.number("max_condition_number", 0.0, greaterThan(1.0));
  r.finish();
  const double bound = m.motion_limits.max_condition_number;
  if (bound > 0.0) {
    const double home = analyzeJacobian(m, m.home).condition_number;
    char home_text[32];
    std::snprintf(home_text, sizeof home_text, "%.4g", home);
    if (!(home <= bound))
      fail(at.child("max_condition_number"),
           std::string("the home pose's Jacobian has condition number ") + home_text +
               " (the geometry is that close to a singularity at home)",
           bound, "a bound of at least the home value, or a geometry further from singularity");
  }
}

// --- Masses --------------------------------------------------------------------

Mat3 readInertiaMatrix(const json& v, const Location& at) {
  const std::string expected = "[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or a symmetric 3x3 array (kg m^2)";
  if (!v.is_array() || (v.size() != 3 && v.size() != 6)) fail(at, "wrong type or size", v, expected);
  Mat3 I = Mat3::Zero();
  const NumberRule moment = closedRange(0.0, kMaxInertiaKgM2, "kg m^2");
  const NumberRule product = closedRange(-kMaxInertiaKgM2, kMaxInertiaKgM2, "kg m^2");
  if (v.size() == 3 && v[0].is_array()) {
    for (int r = 0; r < 3; ++r) {
      const Vec3 row = readVec3(v[r], at.child(r), product);
      I.row(r) = row.transpose();
    }
    const double scale = std::max(I.cwiseAbs().maxCoeff(), 1e-300);
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) fail(at, "not symmetric", v, expected);
    for (int k = 0; k < 3; ++k)
      if (I(k, k) < 0) fail(at.child(k).child(k), "out of range", v[k][k], moment.describe());
  } else {
    for (int k = 0; k < 3; ++k) I(k, k) = readNumber(v[k], at.child(k), moment);
    if (v.size() == 6) {
      I(0, 1) = I(1, 0) = readNumber(v[3], at.child(3), product);
      I(0, 2) = I(2, 0) = readNumber(v[4], at.child(4), product);
      I(1, 2) = I(2, 1) = readNumber(v[5], at.child(5), product);
    }
  }
  // A real body's principal moments are non-negative and obey the triangle inequality.
  Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const Vec3 p = eig.eigenvalues();  // ascending
  const double tol = 1e-9 * std::max(p[2], 1e-300);
  if (p[0] < -tol || p[2] > p[0] + p[1] + tol)
    fail(at,
         "not a physical inertia (principal moments " + formatNumber(p[0]) + ", " + formatNumber(p[1]) + ", " +
             formatNumber(p[2]) + " violate the triangle inequality or are negative)",
         v, "the inertia tensor of a real body");
  return I;
}

// How long a leg part is: `reach` bounds its centre of mass (its longest
// extent from its own joint), `nominal` sets its default inertia.
struct PartLength {
  double reach = 0.0;
  double nominal = 0.0;
};

// A crank or arm and a rod have their lengths; a hexapod's cylinder and piston
// each reach at most the longest leg and are taken as half the longest home leg.
std::pair<PartLength, PartLength> legPartLengths(const Model& m, const std::vector<double>& q_home) {
  PartLength lower, upper;
  for (int i = 0; i < m.legCount(); ++i) {
    const Leg& leg = m.legs[i];
    if (m.isRotary()) {
      lower.reach = lower.nominal = std::max(lower.reach, leg.crank_length);
      upper.reach = upper.nominal = std::max(upper.reach, leg.rod_length);
    } else {
      lower.reach = upper.reach = std::max(lower.reach, m.actuator_limits[i].max);
      lower.nominal = upper.nominal = std::max(lower.nominal, 0.5 * q_home[i]);
    }
  }
  return {lower, upper};
}

// Leg part {mass, com_distance, inertia (transverse, about the com)}. The com
// lies on the part. A part with mass needs a transverse inertia for the
// simulation (Bullet diverges within milliseconds without one): left out, it
// is that of a uniform slender rod of the part's nominal length, m L^2 / 12.
void parseLegPart(ObjectReader part, const PartLength& length, double& mass, double& com_distance, double& inertia) {
  mass = part.number("mass", closedRange(0.0, kMaxMassKg, "kg"));
  com_distance = part.number("com_distance", 0.0, nonNegative("m"));
  if (com_distance > length.reach)
    fail(part.at("com_distance"),
         "beyond the part, which reaches at most " + formatNumber(length.reach) + " m from its joint", com_distance,
         "a number in [0, " + formatNumber(length.reach) + "] (m)");
  const double slender_rod = mass * length.nominal * length.nominal / 12.0;
  inertia = part.number("inertia", slender_rod, closedRange(0.0, kMaxInertiaKgM2, "kg m^2"));
  if (mass > 0.0 && !(inertia > 0.0))
    fail(part.at("inertia"), "a part with mass needs a transverse inertia for simulation", inertia,
         "a number in (0, " + formatNumber(kMaxInertiaKgM2) + "] (kg m^2), or no inertia for that of a slender rod (" +
             formatNumber(slender_rod) + ")");
  part.finish();
}

void parseMasses(const json* masses, const Location& at, Model& m, const std::vector<double>& q_home) {
  m.leg_inertia.assign(m.legCount(), LegInertia{});
  if (!masses) return;
  ObjectReader r(*masses, at);
  if (auto b = r.optionalObject("platform")) m.platform = parseRigidBody(*b, m.characteristic_length);
  if (auto b = r.optionalObject("payload")) m.payload = parseRigidBody(*b, m.characteristic_length);
  // Names of the two moving parts of each leg, per family.
  const char* lower = "cylinder";
  const char* upper = "piston";
  if (m.family == Family::Rss6) lower = "crank", upper = "rod";
  if (m.family == Family::Rss3Lift) lower = "arm", upper = "rod";
  const auto [lower_length, upper_length] = legPartLengths(m, q_home);
  LegInertia leg;
  if (auto p = r.optionalObject(lower))
    parseLegPart(*p, lower_length, leg.lower_mass, leg.lower_com_distance, leg.lower_inertia);
  if (auto p = r.optionalObject(upper))
    parseLegPart(*p, upper_length, leg.upper_mass, leg.upper_com_distance, leg.upper_inertia);
  m.leg_inertia.assign(m.legCount(), leg);
  r.finish();
}

// --- Serial axes and the lift drive -------------------------------------------------

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;  // rad/s per rpm

// [[speed_rpm, torque_N_m], ...], speeds from 0 strictly increasing, torques >= 0.
std::vector<MotorCurvePoint> readMotorCurve(const json& v, const Location& at) {
  requireArray(v, at, 2, 1000, "[speed_rpm, torque_N_m] pairs, speeds increasing from 0");
  std::vector<MotorCurvePoint> curve;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Location point = at.child(k);
    requireArray(v[k], point, 2, 2, "a pair [speed_rpm, torque_N_m]");
    const double speed = readNumber(v[k][0], point.child(std::size_t{0}), nonNegative("rpm"));
    const double torque = readNumber(v[k][1], point.child(std::size_t{1}), nonNegative("N m"));
    if (k == 0 && speed != 0.0) fail(point.child(std::size_t{0}), "the curve must start at standstill", speed, "0");
    if (k > 0 && !(speed * kRpm > curve.back().speed))
      fail(point.child(std::size_t{0}), "speeds must increase", speed,
           "a number > " + formatNumber(curve.back().speed / kRpm) + " (rpm)");
    curve.push_back({speed * kRpm, torque});
  }
  return curve;
}

// A rectangle: `torque` from standstill to `max_speed`.
std::vector<MotorCurvePoint> flatCurve(double torque, double max_speed) {
  return {{0.0, torque}, {max_speed, torque}};
}

MotorData parseMotor(ObjectReader m) {
  MotorData motor;
  motor.name = m.string("name");
  if (motor.name.empty()) fail(m.at("name"), "empty", "", "the motor's catalogue name");
  motor.rated_torque = m.number("rated_torque", positive("N m"));
  motor.peak_torque = m.number("peak_torque", positive("N m"));
  if (motor.peak_torque < motor.rated_torque)
    fail(m.at("peak_torque"), "below the rated torque (" + formatNumber(motor.rated_torque) + " N m)",
         motor.peak_torque, "a number >= rated_torque");
  motor.max_speed = m.number("max_speed_rpm", positive("rpm")) * kRpm;
  motor.brake_torque = m.number("brake_torque", 0.0, nonNegative("N m"));
  const json* s1 = m.optional("continuous_curve");
  const json* s3 = m.optional("intermittent_curve");
  motor.continuous =
      s1 ? readMotorCurve(*s1, m.at("continuous_curve")) : flatCurve(motor.rated_torque, motor.max_speed);
  motor.intermittent =
      s3 ? readMotorCurve(*s3, m.at("intermittent_curve")) : flatCurve(motor.peak_torque, motor.max_speed);
  m.finish();
  return motor;
}

SerialAxis parseSerialAxis(ObjectReader a, double platform_size) {
  SerialAxis axis;
  axis.name = a.string("name");
  if (axis.name.empty()) fail(a.at("name"), "empty", "", "a non-empty name");
  ObjectReader frame = a.object("frame_on_parent");
  axis.frame_on_parent = transformOf(parsePoseBlock(frame, Pose::Zero()));
  if (auto moving = a.optionalObject("moving")) axis.moving = parseRigidBody(*moving, platform_size);
  axis.motor_inertia = a.number("motor_inertia", 0.0, closedRange(0.0, kMaxInertiaKgM2, "kg m^2"));
  axis.gear_inertia = a.number("gear_inertia", 0.0, closedRange(0.0, kMaxInertiaKgM2, "kg m^2"));
  axis.gear_ratio = a.number("gear_ratio", 1.0, positive());
  axis.endless = a.boolean("endless", true);
  if (axis.endless) {
    for (const char* key : {"min_deg", "max_deg"})
      if (a.has(key))
        fail(a.at(key), "an endless axis has no range", *a.optional(key), "no min_deg/max_deg (or \"endless\": false)");
  } else {
    axis.min = a.angleDeg("min_deg", kAnyAngleDeg);
    axis.max = a.angleDeg("max_deg", kAnyAngleDeg);
    if (!(axis.max > axis.min))
      fail(a.at("max_deg"), "must exceed min_deg (" + formatNumber(axis.min / kDeg) + " deg)", *a.optional("max_deg"),
           "a number > " + formatNumber(axis.min / kDeg));
  }
  axis.max_velocity = a.angleDeg("max_velocity_deg", positive("deg/s"));
  axis.max_acceleration = a.angleDeg("max_acceleration_deg", positive("deg/s^2"));
  axis.max_torque = a.number("max_torque", 0.0, nonNegative("N m"));
  axis.gear_efficiency = a.number("gear_efficiency", 1.0, halfOpenRange(0.0, 1.0));
  axis.gear_efficiency_back_driven =
      a.number("gear_efficiency_back_driven", axis.gear_efficiency, halfOpenRange(0.0, 1.0));
  if (auto motor = a.optionalObject("motor")) axis.motor = parseMotor(*motor);
  a.finish();
  return axis;
}

void parseSerialAxes(ObjectReader& platform, Model& m) {
  const json* axes = platform.optional("serial_axes");
  if (axes) {
    const Location at = platform.at("serial_axes");
    requireArray(*axes, at, 0, 2, "serial axis objects");
    for (std::size_t i = 0; i < axes->size(); ++i)
      m.serial_axes.push_back(parseSerialAxis(ObjectReader(axes->at(i), at.child(i)), m.characteristic_length));
  }
  if (const json* cabin = platform.optional("cabin")) {
    if (m.serial_axes.empty())
      fail(platform.at("cabin"), "a cabin sits on the last serial axis, and there is none", *cabin,
           "\"serial_axes\" with at least one axis");
    m.cabin = parseRigidBody(ObjectReader(*cabin, platform.at("cabin")), m.characteristic_length);
  }
}

LiftDrive parseLiftDrive(ObjectReader d) {
  LiftDrive drive;
  drive.gear_ratio = d.number("gear_ratio", positive());
  drive.efficiency = d.number("efficiency", halfOpenRange(0.0, 1.0));
  drive.motor_viscous = d.number("motor_viscous", 0.0, nonNegative("N m s/rad"));
  drive.arm_viscous = d.number("arm_viscous", 0.0, nonNegative("N m s/rad"));
  drive.breakaway_torque = d.number("breakaway_torque", 0.0, nonNegative("N m"));
  drive.breakaway_decay_time = d.number("breakaway_decay_time", 0.0, nonNegative("s"));
  drive.motor_max_speed = d.number("motor_max_speed_rpm", 0.0, nonNegative("rpm")) * 2.0 * std::numbers::pi / 60.0;
  drive.motor_max_torque = d.number("motor_max_torque", 0.0, nonNegative("N m"));
  d.finish();
  return drive;
}

}  // namespace

Pose parsePoseBlock(ObjectReader reader, const Pose& fallback) {
  Pose pose = fallback;
  pose.head<3>() = reader.vec3("position", Vec3(fallback.head<3>()), kAnyLength);
  const Vec3 rpy_deg = reader.vec3("orientation_deg", Vec3(fallback.tail<3>() / kDeg), closedRange(-360, 360, "deg"));
  pose.tail<3>() = rpy_deg * kDeg;
  reader.finish();
  return pose;
}

RigidBodyInertia parseRigidBody(ObjectReader reader, double platform_size) {
  RigidBodyInertia body;
  body.mass = reader.number("mass", closedRange(0.0, kMaxMassKg, "kg"));
  body.com = reader.vec3("com", Vec3::Zero(), kAnyLength);
  const double reach = kComReachFactor * platform_size;
  if (body.com.norm() > reach)
    fail(reader.at("com"),
         formatNumber(body.com.norm()) + " m from the body's origin, far outside a platform of " +
             formatNumber(platform_size) + " m",
         *reader.optional("com"),
         "a centre of mass within " + formatNumber(reach) + " m (" + formatNumber(kComReachFactor) +
             " times the largest platform joint radius)");
  if (const json* inertia = reader.optional("inertia"))
    body.inertia = readInertiaMatrix(*inertia, reader.at("inertia"));
  reader.finish();
  return body;
}

Model parsePlatform(const json& platform_json, const Location& at, const std::string& name) {
  ObjectReader p(platform_json, at);
  Model m;
  m.name = name;
  static constexpr std::array<std::string_view, 3> kFamilies{"hexapod", "rss6", "rss3_lift"};
  const std::string family = p.choice("family", kFamilies);
  m.family = family == "hexapod" ? Family::Hexapod : family == "rss6" ? Family::Rss6 : Family::Rss3Lift;
  m.actuator_kind = m.family == Family::Hexapod ? ActuatorKind::Prismatic : ActuatorKind::Rotary;
  if (m.family == Family::Rss3Lift) m.free_coordinates = {false, false, true, true, true, false};

  const Location geometry_at = p.at("geometry");
  ObjectReader geometry = p.object("geometry");
  ParsedGeometry parsed = m.family == Family::Hexapod ? parseHexapodGeometry(geometry)
                          : m.family == Family::Rss6  ? parseRss6Geometry(geometry)
                                                      : parseLiftGeometry(geometry);
  m.legs = std::move(parsed.legs);
  m.characteristic_length = 0.0;
  for (const Leg& leg : m.legs) m.characteristic_length = std::max(m.characteristic_length, leg.platform.norm());
  if (!(m.characteristic_length > 0))
    failWithout(geometry_at, "every platform joint sits at the platform origin",
                "platform joints away from the origin");
  checkDistinctJoints(m, geometry_at, parsed.explicit_legs);
  m.home = parseHome(p, m.family, parsed.implied_home);
  m.actuator_limits = parseActuators(p.object("actuators"), m.isRotary(), m.legCount());
  if (m.family == Family::Rss3Lift) chooseLiftBranches(m, geometry_at, p.at("home"));
  const std::vector<double> q_home = checkHomeInRange(m, geometry_at, p.at("home"));
  checkPlatformAboveBase(m, p.has("home") ? p.at("home") : geometry_at);
  parseJoints(p.optional("joints"), p.at("joints"), m, q_home);
  parseMotionLimits(p.optional("motion_limits"), p.at("motion_limits"), m);
  parseMasses(p.optional("masses"), p.at("masses"), m, q_home);
  if (m.family == Family::Hexapod) parseSerialAxes(p, m);
  if (m.family == Family::Rss3Lift) m.lift_drive = parseLiftDrive(p.object("drive"));
  p.finish();

  try {
    checkModelConsistency(m);
  } catch (const std::logic_error& e) {
    // Every input check above should make this unreachable; say where to look if not.
    failWithout(at, e.what(), "a consistent platform");
  }
  return m;
}

}  // namespace stewart::project_detail
