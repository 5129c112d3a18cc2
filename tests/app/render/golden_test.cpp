// Golden images: one per platform family at a fixed pose and camera, and one
// chart, rendered
// offscreen and compared with tests/golden/*.png with a tolerance that survives
// small rasteriser differences. On failure the actual image and a diff image
// are written under the build's test-output/render/golden/ and named in the
// message. STEWART_UPDATE_GOLDEN=1 rewrites the goldens (then look at them).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/render/image.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/project/project.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart::render {
namespace {

namespace fs = std::filesystem;

// A pixel differs when a channel is off by more than this; an image fails when
// more than kMaxDifferingFraction of its pixels differ.
constexpr int kChannelTolerance = 24;
constexpr double kMaxDifferingFraction = 0.005;

fs::path goldenDir() {
  return fs::path(STEWART_SOURCE_DIR) / "tests" / "golden";
}
fs::path outputDir() {
  const fs::path dir = fs::path(STEWART_TEST_OUTPUT_DIR) / "render" / "golden";
  fs::create_directories(dir);
  return dir;
}
bool updating() {
  const char* v = std::getenv("STEWART_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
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

Image renderFamily(const Model& m, const Pose& pose, OffscreenRenderer& renderer) {
  SceneState state{pose, std::vector<double>(m.serial_axes.size(), 0.3), {}, {}, std::nullopt};
  return renderer.render(buildScene(m, state));
}

void expectMatchesGolden(const Image& actual, const std::string& name) {
  const fs::path golden = goldenDir() / (name + ".png");
  const fs::path actual_file = outputDir() / (name + "_actual.png");
  writePng(actual, actual_file);
  if (updating()) {
    writePng(actual, golden);
    GTEST_SKIP() << "golden written: " << golden << " (look at it before committing)";
  }
  ASSERT_TRUE(fs::exists(golden)) << "no golden " << golden << "; the actual image is " << actual_file
                                  << " (run with STEWART_UPDATE_GOLDEN=1 to create it)";
  const ImageDiff diff = compareImages(actual, readPng(golden), kChannelTolerance);
  const fs::path diff_file = outputDir() / (name + "_diff.png");
  writePng(diff.diff_image, diff_file);
  EXPECT_LE(diff.fraction_differing, kMaxDifferingFraction)
      << name << ": " << diff.fraction_differing * 100 << " % of pixels differ by more than " << kChannelTolerance
      << " (largest difference " << diff.max_channel_difference << "); actual " << actual_file << ", golden " << golden
      << ", diff " << diff_file;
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
TEST(GoldenChart, LiftActuatorPositionsMatchTheGoldenImage) {
  const Project p = loadProject(fs::path(STEWART_SOURCE_DIR) / "projects" / "stewart_lift.json");
  const TrajectorySpec& spec = findTrajectory(p, "test1_unloaded_up_V2");
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  const auto figures = trajectoryFigures(p.model, built, analyzeTrajectory(p.model, built), spec.name, "chart");
  OffscreenRenderer renderer(800, 400);
  expectMatchesGolden(renderer.renderChart(figures[0].chart), "chart_lift_actuator_positions");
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

}  // namespace
}  // namespace stewart::render
