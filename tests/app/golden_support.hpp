#pragma once
// Golden-image comparison shared by the renderer's goldens
// (tests/app/render/golden_test.cpp) and the GUI panel goldens
// (tests/app/gui/gui_test.cpp). An unchanged picture matches its golden
// exactly on llvmpipe (0 differing pixels), so the allowance is a small
// absolute count of pixels, not a share of the image: a share of 0.5 % let a
// missing leg (0.1 % of a 640 x 360 frame), a 1 degree yaw, a 1 % height, the
// frame axes, a 1 % scaled chart series and a changed number in a panel pass.
// The count still absorbs a few anti-aliased edge pixels that another Mesa
// version may round differently. On every comparison the actual image and a
// diff (differing pixels in red) are written beside each other.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/render/image.hpp"

namespace stewart::test {

// A pixel differs when a channel is off by more than kGoldenChannelTolerance;
// an image matches when at most kGoldenMaxDifferingPixels pixels differ.
constexpr int kGoldenChannelTolerance = 24;
constexpr std::int64_t kGoldenMaxDifferingPixels = 8;

// STEWART_UPDATE_GOLDEN=1: tests rewrite their goldens (and skip).
inline bool updatingGoldens() {
  const char* v = std::getenv("STEWART_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

struct GoldenComparison {
  render::ImageDiff diff;
  std::int64_t differing_pixels = 0;
  bool matches = false;
  std::filesystem::path actual_file, diff_file;
  std::string describe(const std::string& name, const std::filesystem::path& golden) const {
    return name + ": " + std::to_string(differing_pixels) + " pixels (" +
           std::to_string(diff.fraction_differing * 100) + " %) differ by more than " +
           std::to_string(kGoldenChannelTolerance) + ", allowed " + std::to_string(kGoldenMaxDifferingPixels) +
           " (largest channel difference " + std::to_string(diff.max_channel_difference) + "); actual " +
           actual_file.string() + ", golden " + golden.string() + ", diff " + diff_file.string();
  }
};

// Compares `actual` with the golden PNG and writes OUT_DIR/NAME_actual.png and
// OUT_DIR/NAME_diff.png. Does not assert: sensitivity tests expect a mismatch.
inline GoldenComparison compareWithGolden(const render::Image& actual, const std::filesystem::path& golden,
                                          const std::filesystem::path& out_dir, const std::string& name) {
  std::filesystem::create_directories(out_dir);
  GoldenComparison c;
  c.actual_file = out_dir / (name + "_actual.png");
  c.diff_file = out_dir / (name + "_diff.png");
  render::writePng(actual, c.actual_file);
  c.diff = render::compareImages(actual, render::readPng(golden), kGoldenChannelTolerance);
  c.differing_pixels = std::llround(c.diff.fraction_differing * static_cast<double>(actual.width) * actual.height);
  c.matches = c.differing_pixels <= kGoldenMaxDifferingPixels;
  render::writePng(c.diff.diff_image, c.diff_file);
  return c;
}

// The golden test itself: rewrites the golden under STEWART_UPDATE_GOLDEN=1
// (and skips), fails naming the files when the image does not match.
inline void expectMatchesGolden(const render::Image& actual, const std::filesystem::path& golden,
                                const std::filesystem::path& out_dir, const std::string& name) {
  if (updatingGoldens()) {
    render::writePng(actual, golden);
    GTEST_SKIP() << "golden written: " << golden << " (look at it before committing)";
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << "no golden " << golden << " (run with STEWART_UPDATE_GOLDEN=1 to create it)";
  const GoldenComparison c = compareWithGolden(actual, golden, out_dir, name);
  EXPECT_TRUE(c.matches) << c.describe(name, golden);
}

// A changed picture must not pass as its golden: used by the tests that
// show the comparison catches what it guards.
inline void expectDiffersFromGolden(const render::Image& changed, const std::filesystem::path& golden,
                                    const std::filesystem::path& out_dir, const std::string& name) {
  ASSERT_TRUE(std::filesystem::exists(golden)) << "no golden " << golden;
  const GoldenComparison c = compareWithGolden(changed, golden, out_dir, name);
  EXPECT_FALSE(c.matches) << "a changed picture passes as the golden: " << c.describe(name, golden);
  std::printf("%s: %lld differing pixels\n", name.c_str(), static_cast<long long>(c.differing_pixels));
}

}  // namespace stewart::test
