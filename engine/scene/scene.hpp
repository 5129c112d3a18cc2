#pragma once
// The backend-neutral scene: what a renderer draws, filled by the engine from a
// model and a state (scene_builder.hpp) and drawn by app/render for both the
// GUI viewport and offscreen frames (MuJoCo's mjv scene / mjr renderer split).
// No GL here: plain shapes with world transforms, colours, lines and a camera.
//
// World frame = the model's base frame: z up, metres.

#include <string>
#include <vector>

#include "engine/core/pose.hpp"

namespace stewart {

// Linear RGB components in [0, 1]; alpha 1 = opaque.
struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
};

// Unit primitives, placed by Shape::transform and scaled by Shape::size:
//   Box:      centred on the origin, full extents size (x, y, z);
//   Cylinder: axis along local z, centred on the origin, radius size.x (size.y
//             for an elliptic section), length size.z; both ends capped;
//   Sphere:   centred on the origin, radii size (x, y, z).
enum class ShapeKind { Box, Cylinder, Sphere };

struct Shape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // local -> world (rigid)
  Vec3 size = Vec3::Ones();                                     // m, see ShapeKind
  Rgba colour;
  std::string label;  // what it is, for picking and tests: "base plate", "leg 3 cylinder", ...
};

// A polyline in world coordinates, drawn unlit with a width in pixels
// (renderers may draw widths > 1 as screen-aligned quads).
struct Polyline {
  std::vector<Vec3> points;
  Rgba colour;
  float width_px = 1.0f;
  bool closed = false;
  std::string label;  // "ground grid", "platform frame x", "point-of-interest path"
};

// A perspective camera looking from `eye` at `target`.
struct Camera {
  Vec3 eye = Vec3(3.0, -3.0, 2.0);
  Vec3 target = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  double fov_y = 0.7;       // rad, vertical field of view
  double near_clip = 0.01;  // m
  double far_clip = 100.0;  // m
  std::string name = "custom";
};

// One directional light plus ambient, enough to read shapes in depth.
struct Lighting {
  Vec3 direction = Vec3(-0.4, -0.3, -1.0);  // the way light travels (normalised by the renderer)
  float ambient = 0.25f;                    // fraction of the colour lit without the light
};

struct Scene {
  std::vector<Shape> shapes;
  std::vector<Polyline> lines;
  Camera camera;
  Lighting lighting;
  Rgba background{0.93f, 0.94f, 0.96f, 1.0f};
  // Axis-aligned box around every shape and line (world, m), for framing cameras.
  Vec3 bounds_min = Vec3::Zero();
  Vec3 bounds_max = Vec3::Zero();

  // Recomputes bounds_min/bounds_max from the shapes (their transformed
  // bounding boxes) and the line points.
  void updateBounds();
};

}  // namespace stewart
