// Trajectories to frames and videos: frame times, interpolated states, and the
// files renderTrajectory writes (read back with the video prober and PNG reader).

#include "app/media/trajectory_video.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "app/render/image.hpp"
#include "engine/project/project.hpp"

namespace stewart::media {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path outputDir() {
  const fs::path dir = fs::path(STEWART_TEST_OUTPUT_DIR) / "media";
  fs::create_directories(dir);
  return dir;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

PoseTrajectory ramp(double duration, double rate) {
  PoseTrajectory t;
  t.origin = "ramp";
  for (int k = 0; k <= static_cast<int>(duration * rate + 1e-9); ++k) {
    t.times.push_back(k / rate);
    t.poses.push_back(makePose(0.0, 0.0, 0.1 * k / rate, 0.0, 0.0, 0.0));
  }
  return t;
}

TEST(FrameTimes, CoverTheWindowAtTheFrameRate) {
  RenderSettings s;
  s.fps = 10;
  const auto all = frameTimes(ramp(2.0, 100.0), s);
  ASSERT_EQ(all.size(), 21u);
  EXPECT_DOUBLE_EQ(all.back(), 2.0);
  s.from = 0.5;
  s.to = 1.0;
  const auto window = frameTimes(ramp(2.0, 100.0), s);
  ASSERT_EQ(window.size(), 6u);
  EXPECT_DOUBLE_EQ(window.front(), 0.5);
  s.from = 1.5;
  s.to = 5.0;  // clipped to the trajectory's end
  EXPECT_DOUBLE_EQ(frameTimes(ramp(2.0, 100.0), s).back(), 2.0);
  s.from = 3.0;
  EXPECT_THAT(errorOf([&] { frameTimes(ramp(2.0, 100.0), s); }), HasSubstr("lies outside the trajectory"));
  s.from = 1.0;
  s.to = 0.5;
  EXPECT_THAT(errorOf([&] { frameTimes(ramp(2.0, 100.0), s); }), HasSubstr("is before --from"));
}

// Ten thousand seconds at 30 fps are 3e5 frames (about 1.7 h of rendering at
// 1280 x 720): refused with the cost before the first frame; a single PNG
// needs only the first.
TEST(FrameTimes, Issue14Case08_WindowsOfTooManyFramesAreRefused) {
  PoseTrajectory long_hold;
  long_hold.times = {0.0, 1e4};
  long_hold.poses = {makePose(0, 0, 1, 0, 0, 0), makePose(0, 0, 1, 0, 0, 0)};
  RenderSettings s;
  EXPECT_THAT(errorOf([&] { frameTimes(long_hold, s); }),
              HasSubstr("render window: 10000 s at 30 fps is 300001 frames (about 1.7 h of rendering); expected at "
                        "most 100000 frames"));
  EXPECT_EQ(frameTimes(long_hold, s, true), std::vector<double>{0.0});
}

TEST(StateAt, InterpolatesPosesAndRatesAndCollectsTheTrail) {
  PoseTrajectory t = ramp(1.0, 10.0);
  // Yaw crossing +-pi between samples 4 and 5: interpolation goes the short way.
  t.poses[4][kYaw] = std::numbers::pi - 0.1;
  t.poses[5][kYaw] = -std::numbers::pi + 0.1;
  ActuatorTrajectory rates;
  rates.velocity = Eigen::MatrixXd::Zero(11, 2);
  rates.velocity.col(1).setLinSpaced(11, 0.0, 1.0);
  const SceneState s = stateAt(t, &rates, 0.45, 0.2);
  EXPECT_NEAR(s.pose[kZ], 0.045, 1e-12);
  EXPECT_NEAR(std::abs(s.pose[kYaw]), std::numbers::pi, 1e-12);  // halfway across the seam, not through 0
  ASSERT_EQ(s.actuator_velocities.size(), 2u);
  EXPECT_NEAR(s.actuator_velocities[1], 0.45, 1e-12);
  // Samples at 0.3, 0.4 (within 0.2 s before 0.45) plus the current position.
  ASSERT_EQ(s.path.size(), 3u);
  EXPECT_NEAR(s.path.back().z(), 0.045, 1e-12);
  EXPECT_TRUE(stateAt(t, nullptr, 0.45, 0.0).path.empty());
}

class RenderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = loadProject(fs::path(STEWART_SOURCE_DIR) / "projects" / "stewart_lift.json");
    built_ = buildTrajectory(project_.model, findTrajectory(project_, "test1_unloaded_up_V3"));
    analysis_ = analyzeTrajectory(project_.model, built_);
    settings_.width = 160;
    settings_.height = 96;
    settings_.fps = 10;
    settings_.camera = findCamera(project_, "isometric");
  }
  Project project_;
  BuiltTrajectory built_;
  TrajectoryAnalysis analysis_;
  RenderSettings settings_;
};

TEST_F(RenderFiles, Mp4HoldsOneFramePerTimeStep) {
  const fs::path out = outputDir() / "lift_test1.mp4";
  fs::remove(out);
  int calls = 0;
  const RenderReport r = renderTrajectory(project_.model, built_, analysis_, settings_, out, [&](double) { ++calls; });
  const int expected = static_cast<int>(frameTimes(built_.trajectory, settings_).size());
  EXPECT_EQ(r.frames, expected);
  EXPECT_EQ(calls, expected);
  EXPECT_EQ(r.encoder, "libx264");
  const VideoInfo info = probeVideo(out);
  EXPECT_EQ(info.codec_name, "h264");
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 96);
  EXPECT_EQ(info.frame_count, expected);
  EXPECT_NEAR(info.fps, 10.0, 1e-9);
}

TEST_F(RenderFiles, FramesFolderAndSinglePng) {
  const fs::path folder = outputDir() / "lift_frames";
  fs::remove_all(folder);
  settings_.from = 1.0;
  settings_.to = 1.5;
  const RenderReport r = renderTrajectory(project_.model, built_, analysis_, settings_, folder);
  ASSERT_EQ(r.frames, 6);
  EXPECT_TRUE(fs::exists(folder / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(folder / "frame_00005.png"));
  EXPECT_FALSE(fs::exists(folder / "frame_00006.png"));
  // The lift moves between 1.0 and 1.5 s, so the first and last frames differ.
  const auto diff = render::compareImages(render::readPng(folder / "frame_00005.png"),
                                          render::readPng(folder / "frame_00000.png"), 24);
  EXPECT_GT(diff.fraction_differing, 0.005);
  const fs::path single = outputDir() / "lift_single.png";
  const RenderReport one = renderTrajectory(project_.model, built_, analysis_, settings_, single);
  EXPECT_EQ(one.frames, 1);
  EXPECT_EQ(render::readPng(single).width, 160);
}

TEST_F(RenderFiles, OddSizeForVideoIsAnInputErrorBeforeRendering) {
  settings_.width = 161;
  const fs::path out = outputDir() / "odd.mp4";
  EXPECT_THAT(errorOf([&] { renderTrajectory(project_.model, built_, analysis_, settings_, out); }),
              HasSubstr("161x96"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace stewart::media
