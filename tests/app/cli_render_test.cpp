// `stewart render` and render jobs through the built binary.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using namespace stewart::test::cli;

TEST(CliRender, WritesAVideoOfTheChosenTrajectory) {
  const fs::path out = scratchDir() / "lift.mp4";
  const CliResult r = runCli({"render", project("stewart_lift.json").string(), "--source", "test2_unloaded_down_V3",
                              "--out", out.string(), "--size", "320x180", "--fps", "10", "--camera", "front"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("rendered trajectory 'test2_unloaded_down_V3' of 'Stewart lift (3-RSS)': "));
  EXPECT_THAT(r.out, HasSubstr("320x180 at 10 fps"));
  EXPECT_THAT(r.out, HasSubstr("camera front"));
  EXPECT_THAT(r.out, HasSubstr("(H.264 MP4, libx264"));
  EXPECT_TRUE(fs::exists(out));
  EXPECT_GT(fs::file_size(out), 1000u);
  EXPECT_TRUE(r.err.empty()) << r.err;  // FFmpeg's info lines are silenced
}

TEST(CliRender, FirstTrajectoryByDefaultAndOnePngAtFrom) {
  const fs::path out = scratchDir() / "frame.png";
  const CliResult r = runCli({"render", project("organ_breathing.json").string(), "--out", out.string(), "--from",
                              "1.5", "--size", "256x144"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("trajectory 'breathing_model'"));
  EXPECT_THAT(r.out, HasSubstr("1 frame 256x144"));
  EXPECT_THAT(r.out, HasSubstr("t = 1.5 .. 1.5 s"));
  EXPECT_TRUE(fs::exists(out));
}

TEST(CliRender, OverlayDrawsASecondTrajectoryAsAGhost) {
  const fs::path dir = scratchDir();
  const std::vector<std::string> base = {
      "render", project("stewart_lift.json").string(), "--source", "test1_unloaded_up_V1", "--from", "2", "--size",
      "320x180"};
  std::vector<std::string> alone = base, ghost = base;
  alone.insert(alone.end(), {"--out", (dir / "alone.png").string()});
  ghost.insert(ghost.end(), {"--out", (dir / "ghost.png").string(), "--overlay", "test1_unloaded_up_V3"});
  ASSERT_EQ(runCli(alone).exit_code, 0);
  const CliResult r = runCli(ghost);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("overlay  trajectory 'test1_unloaded_up_V3' as a translucent ghost"));
  EXPECT_NE(readFile(dir / "alone.png"), readFile(dir / "ghost.png"));
  const CliResult unknown =
      runCli({"render", project("stewart_lift.json").string(), "--out", (dir / "x.png").string(), "--overlay", "nope"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no trajectory 'nope'"));
}

TEST(CliRender, BadInputExits2WithAPreciseMessage) {
  const std::string lift = project("stewart_lift.json").string();
  const fs::path dir = scratchDir();
  struct Case {
    std::vector<std::string> extra;
    const char* expected;
  };
  const Case cases[] = {
      {{"--size", "1280x"}, "--size: got \"1280x\", expected WIDTHxHEIGHT"},
      {{"--size", "8x8"}, "--size: got \"8x8\""},
      {{"--camera", "below"}, "camera 'below': not a preset or a camera of the project; expected one of front"},
      {{"--source", "nope"}, "no trajectory 'nope'"},
      {{"--from", "100"}, "lies outside the trajectory"},
      {{"--size", "321x180"}, "321x180"},  // odd width for H.264
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"render", lift, "--out", (dir / "x.mp4").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << c.expected;
    EXPECT_THAT(r.err, HasSubstr(c.expected));
  }
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
  const CliResult unwritable =
      runCli({"render", lift, "--out", (dir / "no" / "such" / "dir" / "x.mp4").string(), "--size", "160x96"});
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_THAT(unwritable.err, HasSubstr("x.mp4"));
}

TEST(CliRender, RenderJobWritesItsVideoAndMetrics) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r = runCli({"run", project("stewart_lift.json").string(), "--out", dir.string(), "--jobs",
                              "tilted_up_video", "--set", "jobs.21.size=[320,180]", "--set", "jobs.21.fps=10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  ASSERT_EQ(results["jobs"].size(), 1u);
  const json& job = results["jobs"][0];
  EXPECT_EQ(job["kind"], "render");
  EXPECT_EQ(job["status"], "ok") << job["message"];
  EXPECT_EQ(job["files"][0], "test5_tilted_up_V3.mp4");
  EXPECT_EQ(job["metrics"]["width_px"], 320);
  EXPECT_GT(job["metrics"]["frames"].get<int>(), 20);
  EXPECT_EQ(job["units"]["render_ms_per_frame"], "ms");
  EXPECT_TRUE(fs::exists(dir / "test5_tilted_up_V3.mp4"));
}

}  // namespace
