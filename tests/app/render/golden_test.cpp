// Golden images: one per platform family at a fixed pose and camera, and one
// chart, rendered offscreen and compared with tests/golden/*.png
// (tests/app/golden_support.hpp: at most a few pixels may differ, since an
// unchanged picture matches exactly). The actual image and a diff image are
// written under the build's test-output/render/golden/ and named in the
// message. STEWART_UPDATE_GOLDEN=1 rewrites the goldens (then look at them).
// The GoldenSensitivity tests apply the changes the comparison must catch (a
// missing leg, a degree of yaw, 1 % of height, the frame axes, a chart series
// scaled by 1 %) and require each to fail it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "app/render/image.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/project/project.hpp"
#include "engine/scene/scene_builder.hpp"
#include "tests/app/golden_support.hpp"

namespace stewart::render {
namespace {

namespace fs = std::filesystem;

// "Something was drawn differently" for the pose-change check below.
constexpr int kChannelTolerance = stewart::test::kGoldenChannelTolerance;

fs::path goldenDir() {
  return fs::path(STEWART_SOURCE_DIR) / "tests" / "golden";
}
fs::path outputDir() {
  return fs::path(STEWART_TEST_OUTPUT_DIR) / "render" / "golden";
}

Model exampleModel(const std::string& file) {
  return loadProject(fs::path(STEWART_SOURCE_DIR) / "projects" / file).model;
}

// A pose off home in every free coordinate, so a wrong sign or axis shows.
Pose testPose(const Model& m) {
  Pose p = m.home;
  const double s = m.characteristic_length;
  const Pose offset = makePose(0.06 * s, -0.04 * s, 0.05 * s, 0.05, -0.04, 0.08);
  for (int c = 0; c < 6; ++c)
    if (m.free_coordinates[c]) p[c] += offset[c];
  return p;
}

Scene familyScene(const Model& m, const Pose& pose) {
  SceneState state{pose, std::vector<double>(m.serial_axes.size(), 0.3), {}, {}, std::nullopt};
  return buildScene(m, state);
}

Image renderFamily(const Model& m, const Pose& pose, OffscreenRenderer& renderer) {
  return renderer.render(familyScene(m, pose));
}

void expectMatchesGolden(const Image& actual, const std::string& name) {
  stewart::test::expectMatchesGolden(actual, goldenDir() / (name + ".png"), outputDir(), name);
}

class GoldenFamily : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenFamily, MatchesTheGoldenImage) {
  const std::string file = GetParam();
  const Model m = exampleModel(file);
  OffscreenRenderer renderer(640, 360);
  expectMatchesGolden(renderFamily(m, testPose(m), renderer), fs::path(file).stem().string());
}

INSTANTIATE_TEST_SUITE_P(Families, GoldenFamily,
                         ::testing::Values("dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

// The actuator-position chart of paper 002's test 1 at V2: axes, ticks, labels,
// legend, three series and two limit lines, text included.
Chart liftActuatorPositionChart() {
  const Project p = loadProject(fs::path(STEWART_SOURCE_DIR) / "projects" / "stewart_lift.json");
  const TrajectorySpec& spec = findTrajectory(p, "test1_unloaded_up_V2");
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  return trajectoryFigures(p.model, built, analyzeTrajectory(p.model, built), spec.name, "chart")[0].chart;
}

TEST(GoldenChart, LiftActuatorPositionsMatchTheGoldenImage) {
  OffscreenRenderer renderer(800, 400);
  expectMatchesGolden(renderer.renderChart(liftActuatorPositionChart()), "chart_lift_actuator_positions");
}

TEST(RenderedFrame, ChangesWhenThePoseChanges) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"}) {
    SCOPED_TRACE(file);
    const Model m = exampleModel(file);
    OffscreenRenderer renderer(320, 180);
    const Image at_home = renderFamily(m, m.home, renderer);
    const Image again = renderFamily(m, m.home, renderer);
    const Image moved = renderFamily(m, testPose(m), renderer);
    EXPECT_EQ(compareImages(again, at_home, 0).fraction_differing, 0.0);  // deterministic
    EXPECT_GT(compareImages(moved, at_home, kChannelTolerance).fraction_differing, 0.01);
  }
}

// --- What the goldens must catch (issue 14, case 11) -------------------------
// Each changed picture below passed the old allowance (0.5 % of the pixels);
// each must fail the comparison now, against the same golden as the test above.

const char* const kFamilyFiles[] = {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"};

std::string stemOf(const char* file) {
  return fs::path(file).stem().string();
}

void expectFamilySceneDiffers(const char* file, const Scene& changed, const std::string& change) {
  OffscreenRenderer renderer(640, 360);
  stewart::test::expectDiffersFromGolden(renderer.render(changed), goldenDir() / (stemOf(file) + ".png"),
                                         outputDir() / "changed", stemOf(file) + "_" + change);
}

template <class Keep>
void eraseShapes(Scene& scene, Keep keep) {
  scene.shapes.erase(std::remove_if(scene.shapes.begin(), scene.shapes.end(), [&](const Shape& s) { return !keep(s); }),
                     scene.shapes.end());
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(GoldenSensitivity, Issue14Case11_AMissingLegFailsTheGolden) {
  for (const char* file : kFamilyFiles) {
    SCOPED_TRACE(file);
    const Model m = exampleModel(file);
    Scene scene = familyScene(m, testPose(m));
    const std::size_t before = scene.shapes.size();
    eraseShapes(scene, [](const Shape& s) { return !startsWith(s.label, "leg 1 "); });
    ASSERT_LT(scene.shapes.size(), before) << "no shape is labelled \"leg 1 ...\"";
    expectFamilySceneDiffers(file, scene, "without_leg1");
  }
}

TEST(GoldenSensitivity, Issue14Case11_OneDegreeOfYawOrTiltFailsTheGolden) {
  for (const char* file : kFamilyFiles) {
    SCOPED_TRACE(file);
    const Model m = exampleModel(file);
    Pose pose = testPose(m);
    // The lift cannot yaw: it tilts by a degree instead.
    const int axis = m.free_coordinates[kYaw] ? kYaw : kPitch;
    pose[axis] += std::numbers::pi / 180.0;
    expectFamilySceneDiffers(file, familyScene(m, pose), axis == kYaw ? "yaw_plus_1deg" : "pitch_plus_1deg");
  }
}

TEST(GoldenSensitivity, Issue14Case11_OnePercentOfHeightFailsTheGolden) {
  for (const char* file : kFamilyFiles) {
    SCOPED_TRACE(file);
    const Model m = exampleModel(file);
    Pose pose = testPose(m);
    pose[kZ] *= 1.01;
    expectFamilySceneDiffers(file, familyScene(m, pose), "z_times_1.01");
  }
}

TEST(GoldenSensitivity, Issue14Case11_MissingFrameAxesFailTheGolden) {
  for (const char* file : kFamilyFiles) {
    SCOPED_TRACE(file);
    const Model m = exampleModel(file);
    Scene scene = familyScene(m, testPose(m));
    const std::size_t before = scene.lines.size();
    std::erase_if(scene.lines, [](const Polyline& l) {
      return startsWith(l.label, "base frame") || startsWith(l.label, "platform frame");
    });
    ASSERT_EQ(scene.lines.size(), before - 6) << "expected three axes of two frames";
    expectFamilySceneDiffers(file, scene, "without_frames");
  }
}

TEST(GoldenSensitivity, Issue14Case11_AChartSeriesScaledByOnePercentFailsTheGolden) {
  const Chart chart = liftActuatorPositionChart();
  ASSERT_FALSE(chart.series.empty());
  OffscreenRenderer renderer(800, 400);
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    SCOPED_TRACE(chart.series[i].name);
    Chart changed = chart;
    for (double& y : changed.series[i].y) y *= 1.01;
    stewart::test::expectDiffersFromGolden(
        renderer.renderChart(changed), goldenDir() / "chart_lift_actuator_positions.png", outputDir() / "changed",
        "chart_lift_actuator_positions_series" + std::to_string(i + 1) + "_times_1.01");
  }
}

}  // namespace
}  // namespace stewart::render
