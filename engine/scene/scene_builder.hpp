#pragma once
// Model + state -> Scene: the shapes of one platform at one instant, in the
// base frame. Sizes are derived from the model's own dimensions so every
// family reads well at its scale (a 0.1 m servo platform and a 4 m simulator).
//
//   hexapod: base and top plates, each leg as a cylinder (from the base joint)
//            and a thinner piston (to the platform joint), ball joints, and the
//            serial axes: turntable (axis 7), roll structure (axis 8) and cabin;
//   rss6 / rss3_lift: base plate, per leg a motor housing at the pivot, the
//            crank/arm to its tip, the rod to the platform joint, ball joints,
//            and the top plate;
//   all:     base and platform coordinate frames, a ground grid just under the
//            lowest shape (the base plate), the path of the point of interest.
//
// Limit colouring: each leg's cylinder/piston, or crank and rod, is coloured by
// its remaining margin as a fraction of its half-range: green (>= 50 % left)
// through yellow to red (limit reached or exceeded); grey where not coloured.

#include <optional>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/scene/scene.hpp"

namespace stewart {

// What is shown at one instant.
struct SceneState {
  Pose pose = Pose::Zero();
  std::vector<double> axis_angles;  // serial axes [rad]; empty = zeros
  // Actuator velocities [m/s or rad/s] for speed colouring; empty = unknown.
  std::vector<double> actuator_velocities;
  // Past positions of the point of interest (platform origin), oldest first, base frame.
  std::vector<Vec3> path;
  // A second pose drawn as a translucent ghost over the first (its platform
  // plate and lines from the base joints to its platform joints): the
  // commanded pose beside the simulated one, or another trajectory to compare.
  std::optional<Pose> reference_pose;
};

enum class LimitColouring {
  None,      // neutral colours
  Position,  // margin to stroke / crank range (default)
  Velocity,  // margin to the velocity limit (needs actuator_velocities)
  Worst,     // the smaller of the two
};

// "position", "velocity", "worst", "none"; InputError listing them otherwise.
LimitColouring parseLimitColouring(const std::string& name);

struct SceneOptions {
  LimitColouring colouring = LimitColouring::Position;
  bool frames = true;  // base and platform coordinate frames
  bool ground_grid = true;
  bool path = true;                  // point-of-interest path, if the state has one
  std::string camera = "isometric";  // a preset name (cameraPresetNames) unless custom_camera is set
  std::optional<Camera> custom_camera;
};

// Camera preset names: "front" (looking along +y), "side" (along -x), "top"
// (down -z), "isometric" (from -y, -x and above).
const std::vector<std::string>& cameraPresetNames();

// A preset camera framing the model at home: it aims at the centre of the
// bounding box of the home scene (cabin and serial axes included) from a
// distance at which the box's bounding sphere fills the vertical field of view
// with 10 % to spare. Throws InputError for an unknown name, listing the presets.
Camera cameraPreset(const Model& model, const std::string& name);

// The colour of a remaining-margin fraction (1 = centre of the range, 0 = at the
// limit, < 0 beyond): green -> yellow -> red. NaN gives grey.
Rgba marginColour(double fraction);

// Fraction of leg i's half-range left at actuator value q: 1 at mid-range, 0 at a limit.
double positionMarginFraction(const ActuatorLimits& limits, double q);
// 1 - |qd| / max_velocity (NaN if the leg has no velocity limit).
double velocityMarginFraction(const ActuatorLimits& limits, double qd);

// The scene of the model at `state`. Legs that cannot close at the pose are
// drawn as a red line from their lower end towards the platform joint (and
// labelled "... cannot close"), so an unreachable pose is visible, not hidden.
Scene buildScene(const Model& model, const SceneState& state, const SceneOptions& options = {});

}  // namespace stewart
