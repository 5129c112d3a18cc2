#include "engine/scene/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Rgba kBasePlate{0.36f, 0.39f, 0.44f, 1.0f};
const Rgba kTopPlate{0.62f, 0.67f, 0.75f, 1.0f};
const Rgba kJoint{0.22f, 0.22f, 0.25f, 1.0f};
const Rgba kHousing{0.33f, 0.34f, 0.38f, 1.0f};
const Rgba kNeutral{0.70f, 0.71f, 0.73f, 1.0f};
const Rgba kUnreachable{0.85f, 0.05f, 0.05f, 1.0f};
const Rgba kGrid{0.78f, 0.80f, 0.83f, 1.0f};
const Rgba kPath{0.95f, 0.55f, 0.10f, 1.0f};
const Rgba kAxisColours[3] = {{0.85f, 0.15f, 0.15f, 1.0f}, {0.15f, 0.65f, 0.2f, 1.0f}, {0.15f, 0.3f, 0.9f, 1.0f}};

// Sizes of one model's parts, all derived from its dimensions.
struct Dimensions {
  double base_radius = 0.0;      // largest horizontal distance of a base joint/pivot from the axis
  double platform_radius = 0.0;  // largest platform joint radius
  double scale = 0.0;            // the larger of the two
  double plate_thickness = 0.0;
  double leg_radius = 0.0;  // prismatic cylinder / rotary rod
  double joint_radius = 0.0;
  double base_z = 0.0;  // lowest base joint / pivot height
};

Dimensions dimensionsOf(const Model& model) {
  Dimensions d;
  d.base_z = std::numeric_limits<double>::infinity();
  for (const Leg& leg : model.legs) {
    d.base_radius = std::max(d.base_radius, leg.base.head<2>().norm());
    d.platform_radius = std::max(d.platform_radius, leg.platform.head<2>().norm());
    d.base_z = std::min(d.base_z, leg.base.z());
  }
  if (model.legs.empty()) d.base_z = 0.0;
  d.scale = std::max({d.base_radius, d.platform_radius, 1e-3});
  d.plate_thickness = 0.05 * d.scale;
  d.leg_radius = 0.035 * d.scale;
  d.joint_radius = 1.5 * d.leg_radius;
  return d;
}

// A rigid transform whose local z axis is `axis` (unit), placed at `origin`.
Eigen::Isometry3d alongAxis(const Vec3& origin, const Vec3& axis) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() = origin;
  return t;
}

Shape cylinderBetween(const Vec3& a, const Vec3& b, double radius, const Rgba& colour, std::string label) {
  const Vec3 d = b - a;
  const double length = d.norm();
  const Vec3 axis = length > 0.0 ? Vec3(d / length) : Vec3::UnitZ();
  return Shape{ShapeKind::Cylinder, alongAxis((a + b) / 2.0, axis), Vec3(radius, radius, length), colour,
               std::move(label)};
}

Shape sphereAt(const Vec3& centre, double radius, const Rgba& colour, std::string label) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = centre;
  return Shape{ShapeKind::Sphere, t, Vec3::Constant(radius), colour, std::move(label)};
}

Eigen::Isometry3d poseTransform(const Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationOf(pose);
  t.translation() = pose.head<3>();
  return t;
}

std::string legName(int i) {
  return "leg " + std::to_string(i + 1);
}

// --- Colouring -------------------------------------------------------------------

double legMargin(const Model& model, const SceneState& state, const SceneOptions& options, int i, double q) {
  const ActuatorLimits& limits = model.actuator_limits[i];
  const double position = positionMarginFraction(limits, q);
  const bool has_rate = static_cast<int>(state.actuator_velocities.size()) == model.legCount();
  const double velocity = has_rate ? velocityMarginFraction(limits, state.actuator_velocities[i]) : kNaN;
  switch (options.colouring) {
    case LimitColouring::None:
      return kNaN;
    case LimitColouring::Position:
      return position;
    case LimitColouring::Velocity:
      return velocity;
    case LimitColouring::Worst:
      return std::isnan(velocity) ? position : std::min(position, velocity);
  }
  return kNaN;
}

Rgba legColour(const Model& model, const SceneState& state, const SceneOptions& options, int i, double q) {
  if (options.colouring == LimitColouring::None) return kNeutral;
  return marginColour(legMargin(model, state, options, i, q));
}

// --- Parts -------------------------------------------------------------------------

void addBasePlate(const Dimensions& d, double below, Scene& scene) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Vec3(0.0, 0.0, d.base_z - below - d.plate_thickness / 2.0);
  const double r = 1.12 * d.base_radius + d.joint_radius;
  scene.shapes.push_back({ShapeKind::Cylinder, t, Vec3(r, r, d.plate_thickness), kBasePlate, "base plate"});
}

void addTopPlate(const Model& model, const Dimensions& d, const Eigen::Isometry3d& platform, Scene& scene) {
  double top = -std::numeric_limits<double>::infinity();
  for (const Leg& leg : model.legs) top = std::max(top, leg.platform.z());
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.translation() = Vec3(0.0, 0.0, top + d.joint_radius + d.plate_thickness / 2.0);
  const double r = 1.1 * d.platform_radius + d.joint_radius;
  scene.shapes.push_back(
      {ShapeKind::Cylinder, platform * local, Vec3(r, r, d.plate_thickness), kTopPlate, "platform plate"});
}

void addPrismaticLeg(const Model& model, const SceneState& state, const SceneOptions& options, const Dimensions& d,
                     int i, const Vec3& platform_joint, double q, Scene& scene) {
  const Leg& leg = model.legs[i];
  const Vec3 b = leg.base, P = platform_joint;
  const double length = (P - b).norm();
  const Vec3 u = length > 0.0 ? Vec3((P - b) / length) : Vec3::UnitZ();
  // The cylinder is as long as the shortest leg allows, so the piston always overlaps it.
  const double min_length = model.actuator_limits[i].min > 0.0 ? model.actuator_limits[i].min : 0.6 * length;
  const double cylinder = std::min(0.55 * min_length, length);
  const Rgba colour = legColour(model, state, options, i, q);
  scene.shapes.push_back(cylinderBetween(b, b + u * cylinder, d.leg_radius, colour, legName(i) + " cylinder"));
  scene.shapes.push_back(
      cylinderBetween(b + u * (0.8 * cylinder), P, 0.6 * d.leg_radius, colour, legName(i) + " piston"));
  scene.shapes.push_back(sphereAt(b, d.joint_radius, kJoint, legName(i) + " base joint"));
  scene.shapes.push_back(sphereAt(P, d.joint_radius, kJoint, legName(i) + " platform joint"));
}

void addRotaryLeg(const Model& model, const SceneState& state, const SceneOptions& options, const Dimensions& d, int i,
                  const Vec3& platform_joint, double q, Scene& scene) {
  const Leg& leg = model.legs[i];
  const double r = leg.crank_length;
  const Vec3 w = leg.crank_u.cross(leg.crank_v);
  const Vec3 tip = crankTip(leg, q);
  // Motor housing behind the crank plane, axes (u, v, w).
  Eigen::Isometry3d housing = Eigen::Isometry3d::Identity();
  housing.linear().col(0) = leg.crank_u;
  housing.linear().col(1) = leg.crank_v;
  housing.linear().col(2) = w;
  housing.translation() = leg.base - w * (0.3 * r);
  scene.shapes.push_back({ShapeKind::Box, housing, Vec3(0.45 * r, 0.45 * r, 0.4 * r), kHousing, legName(i) + " motor"});
  // Crank/arm: a bar from the pivot to the tip, in the crank plane.
  const Vec3 along = (tip - leg.base) / r;
  Eigen::Isometry3d crank = Eigen::Isometry3d::Identity();
  crank.linear().col(0) = along;
  crank.linear().col(1) = w.cross(along);
  crank.linear().col(2) = w;
  crank.translation() = (leg.base + tip) / 2.0;
  const Rgba colour = legColour(model, state, options, i, q);
  const double bar = std::max(0.16 * r, 0.5 * d.leg_radius);
  scene.shapes.push_back({ShapeKind::Box, crank, Vec3(r + bar, bar, 0.6 * bar), colour, legName(i) + " crank"});
  scene.shapes.push_back(
      cylinderBetween(tip, platform_joint, std::min(0.4 * bar, 0.6 * d.leg_radius), colour, legName(i) + " rod"));
  scene.shapes.push_back(sphereAt(tip, 0.45 * bar, kJoint, legName(i) + " crank joint"));
  scene.shapes.push_back(sphereAt(platform_joint, 0.45 * bar, kJoint, legName(i) + " platform joint"));
}

void addUnreachableLeg(const Model& model, int i, const Vec3& platform_joint, Scene& scene) {
  scene.lines.push_back(
      {{model.legs[i].base, platform_joint}, kUnreachable, 3.0f, false, legName(i) + " cannot close"});
}

// A box with the inertia of the body (for a cabin known only by its mass properties):
// extents a, b, c with I_xx = m (b^2 + c^2) / 12, ... solved for a^2, b^2, c^2.
std::optional<Vec3> equivalentBox(const RigidBodyInertia& body) {
  if (!(body.mass > 0.0)) return std::nullopt;
  const Vec3 I = body.inertia.diagonal();
  const Vec3 squared(6.0 * (I.y() + I.z() - I.x()) / body.mass, 6.0 * (I.x() + I.z() - I.y()) / body.mass,
                     6.0 * (I.x() + I.y() - I.z()) / body.mass);
  if (squared.minCoeff() <= 0.0) return std::nullopt;
  return Vec3(std::sqrt(squared.x()), std::sqrt(squared.y()), std::sqrt(squared.z()));
}

void addSerialAxes(const Model& model, const SceneState& state, const Dimensions& d, Scene& scene) {
  if (model.serial_axes.empty()) return;
  std::vector<double> angles = state.axis_angles;
  angles.resize(model.serial_axes.size(), 0.0);
  for (int k = 0; k < static_cast<int>(model.serial_axes.size()); ++k) {
    const Eigen::Isometry3d frame = serialAxisFrame(model, state.pose, angles, k);
    const std::string name = "axis " + std::to_string(model.legCount() + k + 1) + " " + model.serial_axes[k].name;
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    if (k == 0) {  // turntable: a disc turning about its own z
      local.translation() = Vec3(0.0, 0.0, d.plate_thickness / 2.0);
      const double r = 0.8 * d.platform_radius;
      scene.shapes.push_back({ShapeKind::Cylinder,
                              frame * local,
                              Vec3(r, r, 0.6 * d.plate_thickness),
                              {0.3f, 0.33f, 0.38f, 1.0f},
                              name + " turntable"});
    } else {  // roll structure: a shaft along the axis
      const double length = 1.2 * d.platform_radius;
      scene.shapes.push_back({ShapeKind::Cylinder,
                              frame * local,
                              Vec3(d.leg_radius, d.leg_radius, length),
                              {0.3f, 0.33f, 0.38f, 1.0f},
                              name + " shaft"});
    }
  }
  if (const auto box = equivalentBox(model.cabin)) {
    const Eigen::Isometry3d last = serialAxisFrame(model, state.pose, angles, model.serial_axes.size() - 1);
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = model.cabin.com;
    scene.shapes.push_back({ShapeKind::Box, last * local, *box, {0.55f, 0.7f, 0.85f, 0.55f}, "cabin"});
  }
}

// The reference pose as a ghost: a translucent plate and thin lines to its joints.
void addReference(const Model& model, const Dimensions& d, const Pose& pose, Scene& scene) {
  const Eigen::Isometry3d platform = poseTransform(pose);
  const Rgba ghost{0.2f, 0.45f, 0.95f, 0.35f};
  Scene plate;
  addTopPlate(model, d, platform, plate);
  plate.shapes.back().colour = ghost;
  plate.shapes.back().label = "reference platform plate";
  scene.shapes.push_back(plate.shapes.back());
  for (int i = 0; i < model.legCount(); ++i)
    scene.lines.push_back({{model.legs[i].base, platform * model.legs[i].platform},
                           {0.2f, 0.45f, 0.95f, 0.9f},
                           2.0f,
                           false,
                           "reference " + legName(i)});
}

void addFrame(const Eigen::Isometry3d& frame, double length, const std::string& name, Scene& scene) {
  static const char* const kAxisNames[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const Vec3 end = frame * (Vec3::Unit(a) * length);
    scene.lines.push_back({{frame.translation(), end}, kAxisColours[a], 2.5f, false, name + " " + kAxisNames[a]});
  }
}

// 1, 2 or 5 times a power of ten, near `target`.
double niceStep(double target) {
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= target) return m * power;
  return 10.0 * power;
}

void addGroundGrid(const Dimensions& d, double z, Scene& scene) {
  const double step = niceStep(0.4 * d.scale);
  const int half = static_cast<int>(std::ceil(2.0 * d.scale / step));
  const double extent = half * step;
  for (int k = -half; k <= half; ++k) {
    const double c = k * step;
    scene.lines.push_back({{Vec3(-extent, c, z), Vec3(extent, c, z)}, kGrid, 1.0f, false, "ground grid"});
    scene.lines.push_back({{Vec3(c, -extent, z), Vec3(c, extent, z)}, kGrid, 1.0f, false, "ground grid"});
  }
}

}  // namespace

LimitColouring parseLimitColouring(const std::string& name) {
  if (name == "position") return LimitColouring::Position;
  if (name == "velocity") return LimitColouring::Velocity;
  if (name == "worst") return LimitColouring::Worst;
  if (name == "none") return LimitColouring::None;
  throw InputError("colouring \"" + name + "\": expected one of position, velocity, worst, none");
}

const std::vector<std::string>& cameraPresetNames() {
  static const std::vector<std::string> names{"front", "side", "top", "isometric"};
  return names;
}

Rgba marginColour(double fraction) {
  if (std::isnan(fraction)) return kNeutral;
  const float f = static_cast<float>(std::clamp(fraction, 0.0, 0.5) / 0.5);  // 0 at the limit, 1 with half left
  // Red (0) -> yellow (0.5) -> green (1).
  if (f < 0.5f) return {0.9f, 0.15f + 1.4f * f, 0.1f, 1.0f};
  return {0.9f - 1.5f * (f - 0.5f), 0.85f - 0.2f * (f - 0.5f), 0.1f + 0.2f * (f - 0.5f), 1.0f};
}

double positionMarginFraction(const ActuatorLimits& limits, double q) {
  const double half = (limits.max - limits.min) / 2.0;
  if (!(half > 0.0) || std::isnan(q)) return kNaN;
  return std::min(q - limits.min, limits.max - q) / half;
}

double velocityMarginFraction(const ActuatorLimits& limits, double qd) {
  if (!(limits.max_velocity > 0.0) || std::isnan(qd)) return kNaN;
  return 1.0 - std::abs(qd) / limits.max_velocity;
}

Scene buildScene(const Model& model, const SceneState& state, const SceneOptions& options) {
  Scene scene;
  const Dimensions d = dimensionsOf(model);
  const Eigen::Isometry3d platform = poseTransform(state.pose);
  const IkResult ik = inverseKinematics(model, state.pose, state.axis_angles);
  // Rotary pivots sit on motor housings, so the base plate goes below those.
  double housing_depth = d.joint_radius;
  for (const Leg& leg : model.legs)
    if (model.isRotary()) housing_depth = std::max(housing_depth, 0.55 * leg.crank_length);
  addBasePlate(d, housing_depth, scene);
  for (int i = 0; i < model.legCount(); ++i) {
    const Vec3 P = platform * model.legs[i].platform;
    const double q = ik.actuators[i];
    if (std::isnan(q))
      addUnreachableLeg(model, i, P, scene);
    else if (model.isRotary())
      addRotaryLeg(model, state, options, d, i, P, q, scene);
    else
      addPrismaticLeg(model, state, options, d, i, P, q, scene);
  }
  addTopPlate(model, d, platform, scene);
  addSerialAxes(model, state, d, scene);
  if (state.reference_pose) addReference(model, d, *state.reference_pose, scene);
  if (options.frames) {
    addFrame(Eigen::Isometry3d::Identity(), 0.35 * d.scale, "base frame", scene);
    addFrame(platform, 0.35 * d.scale, "platform frame", scene);
  }
  if (options.path && state.path.size() >= 2)
    scene.lines.push_back({state.path, kPath, 2.0f, false, "point-of-interest path"});
  // Shapes first: the grid sits under the lowest shape, the camera frames the shapes.
  scene.updateBounds();
  if (options.ground_grid) addGroundGrid(d, scene.bounds_min.z() - 1e-3 * d.scale, scene);
  scene.camera = options.custom_camera ? *options.custom_camera : cameraPreset(model, options.camera);
  scene.updateBounds();
  return scene;
}

Camera cameraPreset(const Model& model, const std::string& name) {
  Vec3 direction;  // from the target towards the eye
  Vec3 up = Vec3::UnitZ();
  if (name == "front") {
    direction = Vec3(0.0, -1.0, 0.15);
  } else if (name == "side") {
    direction = Vec3(1.0, 0.0, 0.15);
  } else if (name == "top") {
    direction = Vec3(0.0, 0.0, 1.0);
    up = Vec3::UnitY();
  } else if (name == "isometric") {
    direction = Vec3(-0.9, -1.3, 0.85);
  } else {
    std::string names;
    for (const std::string& n : cameraPresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("camera \"" + name + "\": unknown preset; expected one of " + names);
  }
  // Frame the model at home (without grid and frames), so every family fills the view.
  SceneOptions plain;
  plain.frames = plain.ground_grid = plain.path = false;
  plain.custom_camera = Camera{};
  const Scene home = buildScene(model, SceneState{model.home, {}, {}, {}, std::nullopt}, plain);
  Camera camera;
  camera.name = name;
  camera.target = (home.bounds_min + home.bounds_max) / 2.0;
  const double radius = std::max((home.bounds_max - home.bounds_min).norm() / 2.0, 1e-3);
  const double distance = 1.1 * radius / std::sin(camera.fov_y / 2.0);
  camera.eye = camera.target + direction.normalized() * distance;
  camera.up = up;
  camera.near_clip = 0.05 * distance;
  camera.far_clip = 4.0 * distance;
  return camera;
}

}  // namespace stewart
