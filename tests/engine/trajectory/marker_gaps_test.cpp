#include "engine/trajectory/marker_gaps.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace stewart {
namespace {

using ::testing::HasSubstr;

// A smooth known motion: a circle of radius 0.02 m with a period of 100 frames, plus a drift in z.
Vec3 truth(int frame, int marker) {
  const double w = 2.0 * std::numbers::pi / 100.0;
  return Vec3(0.02 * std::sin(w * frame + marker), 0.02 * std::cos(w * frame + marker), 0.001 * frame + marker);
}

// Markers M01..Mn over `frames` frames at 100 Hz, source frames from first_frame on.
MarkerRecording synthetic(int markers, int frames, std::int64_t first_frame = 100, double rate_hz = 100.0) {
  MarkerRecording r;
  r.source = "synthetic.csv";
  r.rate_hz = rate_hz;
  r.first_frame = first_frame;
  for (int m = 0; m < markers; ++m) r.marker_names.push_back("M0" + std::to_string(m + 1));
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m) {
      r.positions.push_back(truth(f, m));
      r.valid.push_back(1);
    }
  return r;
}

void drop(MarkerRecording& r, int marker, int first, int last) {
  for (int f = first; f <= last; ++f) {
    const std::size_t i = static_cast<std::size_t>(f) * r.markerCount() + marker;
    r.valid[i] = 0;
    r.positions[i] = Vec3::Constant(std::nan(""));
  }
}

std::string fillError(MarkerRecording& r, const std::vector<int>& markers, int max_gap) {
  try {
    fillShortGaps(r, markers, max_gap);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MarkerGaps, FillsShortGapsCloseToTheSmoothMotionAndReportsEach) {
  MarkerRecording r = synthetic(3, 200);
  drop(r, 0, 50, 54);    // 5 frames, two valid samples on each side: cubic
  drop(r, 0, 150, 150);  // 1 frame
  drop(r, 1, 80, 82);    // 3 frames, cubic
  drop(r, 1, 120, 121);  // 2 frames; frame 123 is missing too, so only frame 122 after: linear
  drop(r, 1, 123, 123);  // 1 frame; 122 before it and 124, 125 after, but 121 missing: linear
  const GapReport report = fillShortGaps(r, {0, 1}, 10);

  ASSERT_EQ(report.gaps.size(), 5u);
  const std::vector<std::array<int, 3>> expected{{0, 50, 54}, {0, 150, 150}, {1, 80, 82}, {1, 120, 121}, {1, 123, 123}};
  for (std::size_t g = 0; g < expected.size(); ++g) {
    EXPECT_EQ(report.gaps[g].marker, expected[g][0]) << g;
    EXPECT_EQ(report.gaps[g].first_frame, expected[g][1]) << g;
    EXPECT_EQ(report.gaps[g].last_frame, expected[g][2]) << g;
    EXPECT_TRUE(report.gaps[g].filled) << g;
  }
  EXPECT_EQ(std::count(r.valid.begin(), r.valid.end(), 0), 0);
  // Cubic: error of a 4-point interpolation of a 100-frame sine over a 5-frame gap is ~1e-4 of the amplitude.
  for (int f = 50; f <= 54; ++f) EXPECT_LT((r.at(f, 0) - truth(f, 0)).norm(), 0.02 * 2e-4) << f;
  for (int f = 80; f <= 82; ++f) EXPECT_LT((r.at(f, 1) - truth(f, 1)).norm(), 0.02 * 5e-5) << f;
  EXPECT_LT((r.at(150, 0) - truth(150, 0)).norm(), 0.02 * 1e-5);
  // Linear: ~ w^2 h^2 / 8 of the amplitude, and exact for the drift in z.
  for (int f : {120, 121, 123}) {
    EXPECT_LT((r.at(f, 1) - truth(f, 1)).norm(), 0.02 * 5e-3) << f;
    EXPECT_NEAR(r.at(f, 1).z(), truth(f, 1).z(), 1e-12) << f;
  }
  // A linear fill is visibly less exact than a cubic one would be: it is really linear.
  EXPECT_GT((r.at(120, 1) - truth(120, 1)).norm(), 0.02 * 1e-4);
  // Untouched samples stay as they were.
  EXPECT_EQ(r.at(49, 0), truth(49, 0));
  EXPECT_EQ(r.at(52, 2), truth(52, 2));
}

TEST(MarkerGaps, FindGapsListsEveryGapWithoutFilling) {
  MarkerRecording r = synthetic(2, 50);
  drop(r, 0, 0, 2);
  drop(r, 0, 10, 30);
  drop(r, 1, 49, 49);
  const GapReport report = findGaps(r, {});
  ASSERT_EQ(report.gaps.size(), 3u);
  EXPECT_EQ(report.gaps[0].first_frame, 0);
  EXPECT_EQ(report.gaps[0].last_frame, 2);
  EXPECT_EQ(report.gaps[1].first_frame, 10);
  EXPECT_EQ(report.gaps[1].last_frame, 30);
  EXPECT_EQ(report.gaps[2].marker, 1);
  EXPECT_EQ(report.gaps[2].first_frame, 49);
  for (const auto& gap : report.gaps) EXPECT_FALSE(gap.filled);
  EXPECT_FALSE(r.isValid(1, 0));
}

TEST(MarkerGaps, LongGapThrowsWithFramesTimesAndLimitAndLeavesTheRecordingAlone) {
  MarkerRecording r = synthetic(3, 100);  // source frames 100..199
  drop(r, 1, 5, 6);                       // short, would be filled
  drop(r, 2, 20, 61);                     // source frames 120..161
  const MarkerRecording before = r;
  EXPECT_EQ(fillError(r, {1, 2}, 10),
            "synthetic.csv: marker \"M03\": frames 120..161 (1.20..1.61 s) missing, longer than the 10 frames that may "
            "be interpolated");
  EXPECT_EQ(r.valid, before.valid);
  EXPECT_FALSE(r.isValid(5, 1));
  // Only the selected markers matter.
  const GapReport report = fillShortGaps(r, {1}, 10);
  ASSERT_EQ(report.gaps.size(), 1u);
  EXPECT_TRUE(r.isValid(5, 1));
  EXPECT_FALSE(r.isValid(20, 2));
}

TEST(MarkerGaps, GapsAtTheStartOrEndThrow) {
  MarkerRecording start = synthetic(3, 100, 0);
  drop(start, 0, 0, 1);
  EXPECT_EQ(
      fillError(start, {0}, 10),
      "synthetic.csv: marker \"M01\": frames 0..1 (0.00..0.01 s) missing at the start of the recording; only gaps "
      "with samples on both sides may be interpolated");

  MarkerRecording end = synthetic(3, 100, 0, 1000.0);
  drop(end, 2, 97, 99);
  drop(end, 1, 97, 99);
  EXPECT_EQ(fillError(end, {}, 10),
            "synthetic.csv: marker \"M02\": frames 97..99 (0.097..0.099 s) missing at the end of the recording; only "
            "gaps with samples on both sides may be interpolated (and 1 more gaps that cannot be interpolated)");

  MarkerRecording no_rate = synthetic(1, 20, 7, 0.0);
  drop(no_rate, 0, 0, 19);
  EXPECT_EQ(fillError(no_rate, {0}, 10),
            "synthetic.csv: marker \"M01\": frames 7..26 missing: the marker has no sample at all");
}

TEST(MarkerGaps, GapOfExactlyTheLimitIsFilledAndZeroAllowsNone) {
  MarkerRecording r = synthetic(1, 60);
  drop(r, 0, 20, 29);
  EXPECT_EQ(fillShortGaps(r, {0}, 10).gaps.size(), 1u);
  EXPECT_TRUE(r.isValid(25, 0));
  MarkerRecording single = synthetic(1, 60);
  drop(single, 0, 20, 20);
  EXPECT_THAT(fillError(single, {0}, 0), HasSubstr("longer than the 0 frames that may be interpolated"));
  EXPECT_TRUE(fillShortGaps(single, {}, 1).gaps.at(0).filled);
}

TEST(MarkerGaps, BadArgumentsAreInputErrors) {
  MarkerRecording r = synthetic(2, 10);
  EXPECT_THAT(fillError(r, {2}, 10), HasSubstr("marker index 2 is out of range (the recording has 2 markers)"));
  EXPECT_THAT(fillError(r, {-1}, 10), HasSubstr("marker index -1 is out of range"));
  EXPECT_THAT(fillError(r, {0}, -1), HasSubstr("must be >= 0 frames, got -1"));
}

}  // namespace
}  // namespace stewart
