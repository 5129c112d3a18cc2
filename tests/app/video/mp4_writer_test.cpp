// Mp4Writer, probeVideo and decodeFrameRgba: writes real H.264 MP4 files under
// STEWART_TEST_OUTPUT_DIR/video/<suite>.<test>/ (kept for a person to look at)
// and reads them back with FFmpeg.

#include "app/video/mp4_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using stewart::InputError;
using stewart::Mp4Writer;
using stewart::VideoOptions;
using ::testing::HasSubstr;

// The temporary files beside `path` (engine/core/output_file.hpp names them
// ".<name>.stewart-tmp-<pid>-<n>"); every test has a folder of its own.
std::vector<std::string> temporaryFilesOf(const fs::path& path) {
  return stewart::test::temporaryFilesIn(path.parent_path());
}

// The running test's own folder, video/<suite>.<test>: ctest runs every test
// in a process of its own, in parallel, and two tests writing
// never_written.mp4 (and its temporary file) into one folder raced.
fs::path outputDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(STEWART_TEST_OUTPUT_DIR) / "video" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::create_directories(dir);
  return dir;
}

struct Rgb {
  int r, g, b;
};

// A solid frame.
std::vector<std::uint8_t> solidFrame(int width, int height, Rgb colour) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i + 0] = static_cast<std::uint8_t>(colour.r);
    rgba[i + 1] = static_cast<std::uint8_t>(colour.g);
    rgba[i + 2] = static_cast<std::uint8_t>(colour.b);
    rgba[i + 3] = 255;
  }
  return rgba;
}

// Frame k of the ramp video: red rises by 5 a frame, blue falls, green fixed.
Rgb rampColour(int k) {
  return {5 * k, 60, 230 - 5 * k};
}

// Mean of each channel over the rectangle [x0, x1) x [y0, y1).
Rgb meanColour(const std::vector<std::uint8_t>& rgba, int width, int x0, int y0, int x1, int y1) {
  double sum[3] = {0, 0, 0};
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
      for (int c = 0; c < 3; ++c) sum[c] += rgba[i + c];
    }
  }
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  return {static_cast<int>(std::lround(sum[0] / n)), static_cast<int>(std::lround(sum[1] / n)),
          static_cast<int>(std::lround(sum[2] / n))};
}

// Mean absolute difference per channel between a decoded frame and a solid colour.
void expectSolid(const std::vector<std::uint8_t>& rgba, int width, int height, Rgb expected, double tolerance,
                 const std::string& what) {
  double diff[3] = {0, 0, 0};
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  for (std::size_t p = 0; p < pixels; ++p) {
    diff[0] += std::abs(rgba[p * 4 + 0] - expected.r);
    diff[1] += std::abs(rgba[p * 4 + 1] - expected.g);
    diff[2] += std::abs(rgba[p * 4 + 2] - expected.b);
  }
  EXPECT_LT(diff[0] / pixels, tolerance) << what << ": red";
  EXPECT_LT(diff[1] / pixels, tolerance) << what << ": green";
  EXPECT_LT(diff[2] / pixels, tolerance) << what << ": blue";
}

TEST(Mp4Writer, RampVideoProbesAndDecodesToTheSourceColours) {
  const fs::path path = outputDir() / "ramp_320x240_30fps.mp4";
  fs::remove(path);
  constexpr int kWidth = 320, kHeight = 240, kFrames = 45;
  {
    Mp4Writer writer(path, kWidth, kHeight, VideoOptions{.fps = 30, .crf = 20, .preset = "medium"});
    EXPECT_EQ(writer.encoderName(), "libx264");
    for (int k = 0; k < kFrames; ++k) {
      writer.addFrame(solidFrame(kWidth, kHeight, rampColour(k)).data());
      EXPECT_EQ(writer.framesWritten(), k + 1);
      EXPECT_FALSE(fs::exists(path)) << "the final file appears only after finish()";
    }
    EXPECT_EQ(writer.finish(), kFrames);
    EXPECT_EQ(writer.finish(), kFrames) << "a second finish() is a no-op";
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_TRUE(temporaryFilesOf(path).empty());

  const stewart::VideoInfo info = stewart::probeVideo(path);
  EXPECT_EQ(info.codec_name, "h264");
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
  EXPECT_EQ(info.frame_count, kFrames);
  EXPECT_NEAR(info.duration_s, 1.5, 1.0 / 30.0);

  for (int k : {0, 22, 44}) {
    int width = 0, height = 0;
    const std::vector<std::uint8_t> rgba = stewart::decodeFrameRgba(path, k, width, height);
    ASSERT_EQ(width, kWidth);
    ASSERT_EQ(height, kHeight);
    ASSERT_EQ(rgba.size(), static_cast<std::size_t>(kWidth) * kHeight * 4);
    expectSolid(rgba, width, height, rampColour(k), 6.0, "frame " + std::to_string(k));
  }
}

TEST(Mp4Writer, PureRedStaysRedAndPureBlueStaysBlue) {
  const fs::path path = outputDir() / "red_then_blue.mp4";
  constexpr int kWidth = 64, kHeight = 48;
  {
    Mp4Writer writer(path, kWidth, kHeight);
    for (int k = 0; k < 10; ++k) writer.addFrame(solidFrame(kWidth, kHeight, {255, 0, 0}).data());
    for (int k = 0; k < 10; ++k) writer.addFrame(solidFrame(kWidth, kHeight, {0, 0, 255}).data());
    ASSERT_EQ(writer.finish(), 20);
  }
  int width = 0, height = 0;
  const auto red = stewart::decodeFrameRgba(path, 5, width, height);
  const Rgb r = meanColour(red, width, 0, 0, width, height);
  EXPECT_GT(r.r, 240);
  EXPECT_LT(r.g, 12);
  EXPECT_LT(r.b, 12);
  expectSolid(red, width, height, {255, 0, 0}, 6.0, "pure red");

  const auto blue = stewart::decodeFrameRgba(path, 15, width, height);
  const Rgb b = meanColour(blue, width, 0, 0, width, height);
  EXPECT_LT(b.r, 12);
  EXPECT_LT(b.g, 12);
  EXPECT_GT(b.b, 240);
  expectSolid(blue, width, height, {0, 0, 255}, 6.0, "pure blue");

  // Alpha of the decoded frames is opaque.
  EXPECT_EQ(red[3], 255);
}

TEST(Mp4Writer, MovingSquareKeepsItsPositionAndRowOrder) {
  // A white 32x32 square on black moves 4 px right a frame; rows are top-down,
  // so the square's top edge in the decoded frame is at y = 16, not flipped.
  const fs::path path = outputDir() / "moving_square_320x240.mp4";
  constexpr int kWidth = 320, kHeight = 240, kFrames = 45, kSide = 32, kTop = 16;
  auto squareX = [](int k) { return 8 + 4 * k; };
  {
    Mp4Writer writer(path, kWidth, kHeight);
    for (int k = 0; k < kFrames; ++k) {
      std::vector<std::uint8_t> rgba = solidFrame(kWidth, kHeight, {0, 0, 0});
      for (int y = kTop; y < kTop + kSide; ++y) {
        for (int x = squareX(k); x < squareX(k) + kSide; ++x) {
          for (int c = 0; c < 3; ++c) rgba[(static_cast<std::size_t>(y) * kWidth + x) * 4 + c] = 255;
        }
      }
      writer.addFrame(rgba.data());
    }
    ASSERT_EQ(writer.finish(), kFrames);
  }
  EXPECT_EQ(stewart::probeVideo(path).frame_count, kFrames);
  for (int k : {0, 44}) {
    int width = 0, height = 0;
    const auto rgba = stewart::decodeFrameRgba(path, k, width, height);
    const int x = squareX(k);
    // Inside the square (2 px margin against ringing) white, well outside black.
    const Rgb inside = meanColour(rgba, width, x + 2, kTop + 2, x + kSide - 2, kTop + kSide - 2);
    EXPECT_GT(inside.r, 245) << "frame " << k;
    EXPECT_GT(inside.g, 245) << "frame " << k;
    EXPECT_GT(inside.b, 245) << "frame " << k;
    const Rgb below = meanColour(rgba, width, 0, kHeight - 100, width, kHeight);
    EXPECT_LT(below.r, 6) << "frame " << k;
    EXPECT_LT(below.g, 6) << "frame " << k;
    EXPECT_LT(below.b, 6) << "frame " << k;
  }
}

TEST(Mp4Writer, RejectsOddAndTooSmallSizesNamingThem) {
  const fs::path path = outputDir() / "never_written.mp4";
  auto messageOf = [&](int w, int h) -> std::string {
    try {
      Mp4Writer writer(path, w, h);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(messageOf(321, 240), HasSubstr("321x240"));
  EXPECT_THAT(messageOf(320, 241), HasSubstr("320x241"));
  EXPECT_THAT(messageOf(14, 240), HasSubstr("14x240"));
  EXPECT_THAT(messageOf(320, 8), HasSubstr("320x8"));
  EXPECT_THAT(messageOf(0, 0), HasSubstr("0x0"));
  EXPECT_THAT(messageOf(-16, 16), HasSubstr("-16x16"));
  EXPECT_THAT(messageOf(321, 240), HasSubstr("even and >= 16"));
  EXPECT_NO_THROW(Mp4Writer(path, 16, 16));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(temporaryFilesOf(path).empty());
}

// Issue 14, case 13: RejectsOddAndTooSmallSizesNamingThem and
// RejectsBadOptions both use never_written.mp4; in folders of their own they
// cannot see each other's files.
TEST(Mp4Writer, Issue14Case13_EachTestWritesIntoAFolderOfItsOwn) {
  const fs::path dir = outputDir();
  EXPECT_EQ(dir.filename(), "Mp4Writer.Issue14Case13_EachTestWritesIntoAFolderOfItsOwn");
  EXPECT_EQ(dir.parent_path(), fs::path(STEWART_TEST_OUTPUT_DIR) / "video");
  EXPECT_TRUE(fs::is_directory(dir));
}

TEST(Mp4Writer, RejectsBadOptions) {
  const fs::path path = outputDir() / "never_written.mp4";
  EXPECT_THROW(Mp4Writer(path, 64, 64, VideoOptions{.fps = 0}), InputError);
  EXPECT_THROW(Mp4Writer(path, 64, 64, VideoOptions{.crf = 52}), InputError);
  EXPECT_THROW(Mp4Writer(path, 64, 64, VideoOptions{.crf = -1}), InputError);
  try {
    Mp4Writer writer(path, 64, 64, VideoOptions{.preset = "warp-speed"});
    ADD_FAILURE() << "an unknown preset was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("warp-speed"));
  }
  EXPECT_TRUE(temporaryFilesOf(path).empty());
}

TEST(Mp4Writer, UnwritablePathThrowsNamingIt) {
  const fs::path path = outputDir() / "no_such_directory" / "out.mp4";
  try {
    Mp4Writer writer(path, 64, 64);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
  }
  EXPECT_FALSE(fs::exists(path.parent_path()));
}

TEST(Mp4Writer, DestroyedWithoutFinishLeavesNoFile) {
  const fs::path path = outputDir() / "abandoned.mp4";
  fs::remove(path);
  {
    Mp4Writer writer(path, 64, 64);
    for (int k = 0; k < 40; ++k) writer.addFrame(solidFrame(64, 64, {k, k, k}).data());
    const std::vector<std::string> parts = temporaryFilesOf(path);
    ASSERT_EQ(parts.size(), 1u) << "frames go to one temporary file";
    EXPECT_GT(fs::file_size(path.parent_path() / parts[0]), 0u);
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(temporaryFilesOf(path).empty());
}

TEST(Mp4Writer, FinishReplacesAnExistingFileAndAddFrameAfterFinishIsAnError) {
  const fs::path path = outputDir() / "replaced.mp4";
  {
    Mp4Writer writer(path, 32, 32);
    writer.addFrame(solidFrame(32, 32, {10, 20, 30}).data());
    writer.finish();
  }
  Mp4Writer writer(path, 48, 32);
  for (int k = 0; k < 3; ++k) writer.addFrame(solidFrame(48, 32, {200, 100, 50}).data());
  EXPECT_EQ(stewart::probeVideo(path).width, 32) << "the old file stays until finish()";
  EXPECT_EQ(writer.finish(), 3);
  const stewart::VideoInfo info = stewart::probeVideo(path);
  EXPECT_EQ(info.width, 48);
  EXPECT_EQ(info.frame_count, 3);
  EXPECT_THROW(writer.addFrame(solidFrame(48, 32, {0, 0, 0}).data()), std::logic_error);
}

TEST(ProbeVideo, MissingOrBrokenFileThrowsNamingIt) {
  const fs::path missing = outputDir() / "does_not_exist.mp4";
  try {
    stewart::probeVideo(missing);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing.string()));
  }
  const fs::path garbage = outputDir() / "garbage.mp4";
  {
    std::FILE* f = std::fopen(garbage.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not a video file", f);
    std::fclose(f);
  }
  try {
    stewart::probeVideo(garbage);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(garbage.string()));
  }
  int w = 0, h = 0;
  EXPECT_THROW(stewart::decodeFrameRgba(garbage, 0, w, h), InputError);
}

TEST(DecodeFrameRgba, IndexPastTheEndThrowsNamingIt) {
  const fs::path path = outputDir() / "five_frames.mp4";
  {
    Mp4Writer writer(path, 32, 32);
    for (int k = 0; k < 5; ++k) writer.addFrame(solidFrame(32, 32, {k * 40, 0, 0}).data());
    writer.finish();
  }
  int w = 0, h = 0;
  EXPECT_NO_THROW(stewart::decodeFrameRgba(path, 4, w, h));
  try {
    stewart::decodeFrameRgba(path, 5, w, h);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame index 5"));
    EXPECT_THAT(e.what(), HasSubstr("5 frames"));
  }
  EXPECT_THROW(stewart::decodeFrameRgba(path, -1, w, h), InputError);
}

// Timing, not a pass/fail check: run with --gtest_also_run_disabled_tests.
// STEWART_VIDEO_BENCH_PRESETS (comma-separated) picks the presets; default medium,faster,veryfast.
TEST(Mp4WriterTiming, DISABLED_Encode300Frames1280x720) {
  constexpr int kWidth = 1280, kHeight = 720, kFrames = 300;
  std::vector<std::vector<std::uint8_t>> frames;
  frames.reserve(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kWidth) * kHeight * 4);
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * kWidth + x) * 4];
        p[0] = static_cast<std::uint8_t>(x + 3 * k);
        p[1] = static_cast<std::uint8_t>(y + 2 * k);
        p[2] = static_cast<std::uint8_t>(((x / 64 + y / 64 + k / 10) % 2) * 200);
        p[3] = 255;
      }
    }
    // A moving white disc.
    const int cx = 100 + 3 * k, cy = 360 + static_cast<int>(200 * std::sin(k * 0.05));
    for (int y = cy - 60; y < cy + 60; ++y) {
      for (int x = cx - 60; x < cx + 60; ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > 3600 || x < 0 || y < 0 || x >= kWidth || y >= kHeight) continue;
        std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * kWidth + x) * 4];
        p[0] = p[1] = p[2] = 255;
      }
    }
    frames.push_back(std::move(rgba));
  }
  std::string presets = "medium,faster,veryfast";
  if (const char* env = std::getenv("STEWART_VIDEO_BENCH_PRESETS")) presets = env;
  std::size_t start = 0;
  while (start <= presets.size()) {
    const std::size_t comma = presets.find(',', start);
    const std::string preset = presets.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? presets.size() + 1 : comma + 1;
    if (preset.empty()) continue;
    const fs::path path = outputDir() / ("timing_1280x720_" + preset + ".mp4");
    const auto t0 = std::chrono::steady_clock::now();
    Mp4Writer writer(path, kWidth, kHeight, VideoOptions{.fps = 30, .crf = 20, .preset = preset});
    for (const auto& f : frames) writer.addFrame(f.data());
    ASSERT_EQ(writer.finish(), kFrames);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("preset %-9s: %d frames 1280x720 in %.2f s = %.1f ms/frame, file %.2f MB\n", preset.c_str(), kFrames,
                seconds, 1000.0 * seconds / kFrames, static_cast<double>(fs::file_size(path)) / 1e6);
  }
}

}  // namespace
