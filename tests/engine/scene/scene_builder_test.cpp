// The scene builder: parts of each family where the kinematics puts them,
// limit colours from the margins, cameras that frame the platform.

#include "engine/scene/scene_builder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;

Project example(const std::string& name) {
  return loadProject(test::sourceDir() / "projects" / name);
}

const Shape& shapeLabelled(const Scene& scene, const std::string& label) {
  for (const Shape& s : scene.shapes)
    if (s.label == label) return s;
  throw std::runtime_error("no shape labelled " + label);
}

int countLabelsContaining(const Scene& scene, const std::string& part) {
  int n = 0;
  for (const Shape& s : scene.shapes) n += s.label.find(part) != std::string::npos ? 1 : 0;
  return n;
}

bool isGreen(const Rgba& c) {
  return c.g > 0.6f && c.r < 0.5f;
}
bool isRed(const Rgba& c) {
  return c.r > 0.8f && c.g < 0.3f;
}

TEST(SceneBuilder, HexapodLegsJoinTheirJointsAndCarryTheSerialAxesAndCabin) {
  const Project p = example("dlr_8dof.json");
  const Model& m = p.model;
  const Pose pose = makePose(0.05, -0.03, 2.05, 0.03, -0.02, 0.1);
  const Scene scene = buildScene(m, SceneState{pose, {0.4, 0.2}, {}, {}, std::nullopt});
  EXPECT_EQ(countLabelsContaining(scene, " cylinder"), 6);
  EXPECT_EQ(countLabelsContaining(scene, " piston"), 6);
  const Mat3 R = rotationOf(pose);
  for (int i = 0; i < 6; ++i) {
    const Vec3 P = pose.head<3>() + R * m.legs[i].platform;
    const Shape& joint = shapeLabelled(scene, "leg " + std::to_string(i + 1) + " platform joint");
    EXPECT_NEAR((joint.transform.translation() - P).norm(), 0.0, 1e-12);
    // The piston ends at the platform joint: its far end along its axis is P.
    const Shape& piston = shapeLabelled(scene, "leg " + std::to_string(i + 1) + " piston");
    const Vec3 end = piston.transform * Vec3(0, 0, piston.size.z() / 2);
    EXPECT_NEAR((end - P).norm(), 0.0, 1e-9) << i;
    const Shape& cylinder = shapeLabelled(scene, "leg " + std::to_string(i + 1) + " cylinder");
    const Vec3 start = cylinder.transform * Vec3(0, 0, -cylinder.size.z() / 2);
    EXPECT_NEAR((start - m.legs[i].base).norm(), 0.0, 1e-9) << i;
  }
  EXPECT_EQ(countLabelsContaining(scene, "turntable"), 1);
  EXPECT_EQ(countLabelsContaining(scene, "shaft"), 1);
  const Shape& cabin = shapeLabelled(scene, "cabin");
  // The cabin sits at its centre of mass in the last axis frame, with the inertia of a box.
  const Eigen::Isometry3d last = serialAxisFrame(m, pose, {0.4, 0.2}, 1);
  EXPECT_NEAR((cabin.transform.translation() - last * m.cabin.com).norm(), 0.0, 1e-12);
  const Vec3 e = cabin.size;
  EXPECT_NEAR(m.cabin.mass * (e.y() * e.y() + e.z() * e.z()) / 12.0, m.cabin.inertia(0, 0),
              1e-9 * m.cabin.inertia(0, 0));
}

TEST(SceneBuilder, RotaryCranksEndAtTheIkTipAndRodsReachThePlatform) {
  for (const char* file : {"organ_breathing.json", "stewart_lift.json"}) {
    SCOPED_TRACE(file);
    const Project p = example(file);
    const Model& m = p.model;
    Pose pose = m.home;
    pose[kZ] += 0.02 * m.characteristic_length;
    pose[kRoll] += 0.03;
    const Scene scene = buildScene(m, SceneState{pose, {}, {}, {}, std::nullopt});
    const IkResult ik = inverseKinematics(m, pose);
    ASSERT_TRUE(ik.reachable);
    for (int i = 0; i < m.legCount(); ++i) {
      const std::string leg = "leg " + std::to_string(i + 1);
      const Vec3 tip = crankTip(m.legs[i], ik.actuators[i]);
      EXPECT_NEAR((shapeLabelled(scene, leg + " crank joint").transform.translation() - tip).norm(), 0.0, 1e-12);
      const Shape& rod = shapeLabelled(scene, leg + " rod");
      EXPECT_NEAR(rod.size.z(), m.legs[i].rod_length, 1e-9);  // IK closes the loop at the rod length
      const Shape& crank = shapeLabelled(scene, leg + " crank");
      EXPECT_NEAR((crank.transform.translation() - (m.legs[i].base + tip) / 2).norm(), 0.0, 1e-12);
    }
    EXPECT_EQ(countLabelsContaining(scene, " motor"), m.legCount());
  }
}

TEST(SceneBuilder, ColoursShowTheRemainingStroke) {
  const Project p = example("dlr_8dof.json");
  const Scene home = buildScene(p.model, SceneState{p.model.home, {}, {}, {}, std::nullopt});
  for (int i = 1; i <= 6; ++i)
    EXPECT_TRUE(isGreen(shapeLabelled(home, "leg " + std::to_string(i) + " cylinder").colour)) << i;
  // Raised beyond the top of the stroke (legs at 2.37 m > 2.32 m, see the example's ik job): red.
  Pose high = p.model.home;
  high[kZ] = 2.0;
  const Scene top = buildScene(p.model, SceneState{high, {}, {}, {}, std::nullopt});
  const IkResult ik = inverseKinematics(p.model, high);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(positionMarginFraction(p.model.actuator_limits[i], ik.actuators[i]), 0.0) << i;
    EXPECT_TRUE(isRed(shapeLabelled(top, "leg " + std::to_string(i + 1) + " piston").colour)) << i;
  }
  // Halfway between mid-stroke and the top the legs are yellow: neither green nor red.
  Pose middle = p.model.home;
  middle[kZ] = 1.79;  // legs at 2.20 m, between mid-stroke (1.97 m) and the top (2.32 m)
  const Scene between = buildScene(p.model, SceneState{middle, {}, {}, {}, std::nullopt});
  const Rgba c = shapeLabelled(between, "leg 1 piston").colour;
  const double fraction =
      positionMarginFraction(p.model.actuator_limits[0], inverseKinematics(p.model, middle).actuators[0]);
  ASSERT_GT(fraction, 0.0);
  ASSERT_LT(fraction, 0.5);
  EXPECT_FALSE(isRed(c));
  EXPECT_FALSE(isGreen(c));
  SceneOptions plain;
  plain.colouring = LimitColouring::None;
  const Scene neutral = buildScene(p.model, SceneState{high, {}, {}, {}, std::nullopt}, plain);
  EXPECT_FALSE(isRed(shapeLabelled(neutral, "leg 1 piston").colour));
}

TEST(SceneBuilder, MarginFractionsAndColours) {
  ActuatorLimits limits;
  limits.min = 1.0;
  limits.max = 3.0;
  limits.max_velocity = 0.5;
  EXPECT_DOUBLE_EQ(positionMarginFraction(limits, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(positionMarginFraction(limits, 2.5), 0.5);
  EXPECT_NEAR(positionMarginFraction(limits, 3.2), -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(velocityMarginFraction(limits, -0.25), 0.5);
  EXPECT_TRUE(std::isnan(velocityMarginFraction(ActuatorLimits{}, 0.1)));
  EXPECT_TRUE(isGreen(marginColour(0.5)));
  EXPECT_TRUE(isGreen(marginColour(1.0)));
  EXPECT_TRUE(isRed(marginColour(0.0)));
  EXPECT_TRUE(isRed(marginColour(-1.0)));
  const Rgba middle = marginColour(0.25);  // yellow-ish: red and green both high
  EXPECT_GT(middle.r, 0.6f);
  EXPECT_GT(middle.g, 0.6f);
}

TEST(SceneBuilder, VelocityColouringUsesTheGivenRates) {
  const Project p = example("organ_breathing.json");
  const double vmax = p.model.actuator_limits[0].max_velocity;
  SceneState state{p.model.home, {}, std::vector<double>(6, 0.0), {}, std::nullopt};
  state.actuator_velocities[2] = vmax;  // at its limit
  SceneOptions options;
  options.colouring = LimitColouring::Velocity;
  const Scene scene = buildScene(p.model, state, options);
  EXPECT_TRUE(isRed(shapeLabelled(scene, "leg 3 crank").colour));
  EXPECT_TRUE(isGreen(shapeLabelled(scene, "leg 1 crank").colour));
}

TEST(SceneBuilder, UnreachablePoseShowsTheOpenLegsAsRedLines) {
  const Project p = example("organ_breathing.json");
  Pose far = p.model.home;
  far[kZ] += 0.2;  // far above what 30 mm cranks and 110 mm rods reach
  const Scene scene = buildScene(p.model, SceneState{far, {}, {}, {}, std::nullopt});
  int open = 0;
  for (const Polyline& line : scene.lines) open += line.label.find("cannot close") != std::string::npos ? 1 : 0;
  EXPECT_EQ(open, 6);
  EXPECT_EQ(countLabelsContaining(scene, " rod"), 0);
}

TEST(SceneBuilder, FramesGridAndPathAreLines) {
  const Project p = example("stewart_lift.json");
  SceneState state{p.model.home, {}, {}, {Vec3(0, 0, 0.3), Vec3(0, 0, 0.35), Vec3(0, 0, 0.4)}, std::nullopt};
  const Scene scene = buildScene(p.model, state);
  int frame_axes = 0, grid = 0, path = 0;
  for (const Polyline& line : scene.lines) {
    frame_axes += line.label.find("frame") != std::string::npos ? 1 : 0;
    grid += line.label == "ground grid" ? 1 : 0;
    path += line.label == "point-of-interest path" ? 1 : 0;
  }
  EXPECT_EQ(frame_axes, 6);
  EXPECT_GT(grid, 4);
  EXPECT_EQ(path, 1);
  SceneOptions none;
  none.frames = none.ground_grid = none.path = false;
  EXPECT_TRUE(buildScene(p.model, state, none).lines.empty());
}

TEST(SceneBuilder, ReferencePoseIsAGhostAtThatPose) {
  const Project p = example("stewart_lift.json");
  Pose reference = p.model.home;
  reference[kZ] += 0.2;
  const Scene plain = buildScene(p.model, SceneState{p.model.home, {}, {}, {}, std::nullopt});
  const Scene both = buildScene(p.model, SceneState{p.model.home, {}, {}, {}, reference});
  EXPECT_EQ(both.shapes.size(), plain.shapes.size() + 1);
  const Shape& ghost = shapeLabelled(both, "reference platform plate");
  const Shape& real = shapeLabelled(both, "platform plate");
  EXPECT_NEAR(ghost.transform.translation().z() - real.transform.translation().z(), 0.2, 1e-12);
  EXPECT_LT(ghost.colour.a, 0.5f);  // translucent
  int lines = 0;
  for (const Polyline& line : both.lines) {
    if (line.label.rfind("reference leg", 0) != 0) continue;
    ++lines;
    EXPECT_NEAR(line.points.back().z(), reference[kZ] + p.model.legs[0].platform.z(), 1e-12);
  }
  EXPECT_EQ(lines, 3);
}

TEST(SceneBuilder, CameraPresetsFrameTheWholePlatform) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"}) {
    const Project p = example(file);
    const Scene scene = buildScene(p.model, SceneState{p.model.home, {}, {}, {}, std::nullopt});
    for (const std::string& name : cameraPresetNames()) {
      SCOPED_TRACE(std::string(file) + " " + name);
      const Camera c = cameraPreset(p.model, name);
      const Vec3 forward = (c.target - c.eye).normalized();
      EXPECT_LT(std::abs(forward.dot(c.up.normalized())), 0.99);  // up is not along the view
      // Every shape's centre is in front of the camera and within the vertical field of view
      // (the half-angle to it is below fov_y / 2), inside the clip range.
      for (const Shape& s : scene.shapes) {
        const Vec3 to = s.transform.translation() - c.eye;
        const double depth = to.dot(forward);
        EXPECT_GT(depth, c.near_clip) << s.label;
        EXPECT_LT(depth, c.far_clip) << s.label;
        EXPECT_LT(std::acos(std::clamp(to.normalized().dot(forward), -1.0, 1.0)), c.fov_y / 2) << s.label;
      }
    }
  }
  EXPECT_THAT(test::errorOf([] { cameraPreset(example("stewart_lift.json").model, "below"); }),
              HasSubstr("camera \"below\": unknown preset; expected one of front, side, top, isometric"));
}

TEST(SceneBuilder, BoundsEncloseEveryShape) {
  const Project p = example("dlr_8dof.json");
  const Scene scene = buildScene(p.model, SceneState{p.model.home, {}, {}, {}, std::nullopt});
  for (const Shape& s : scene.shapes) {
    const Vec3 c = s.transform.translation();
    EXPECT_TRUE((c.array() >= scene.bounds_min.array() - 1e-12).all()) << s.label;
    EXPECT_TRUE((c.array() <= scene.bounds_max.array() + 1e-12).all()) << s.label;
  }
  EXPECT_LT(scene.bounds_min.z(), 0.0);  // the base plate hangs below the base joints
}

}  // namespace
}  // namespace stewart
