#include "engine/plot/chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

namespace stewart {
namespace {

// True when step is 1, 2 or 5 times a power of ten.
bool isNiceStep(double step) {
  const double exponent = std::floor(std::log10(step));
  const double mantissa = step / std::pow(10.0, exponent);
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(mantissa - m) < 1e-9 * m) return true;
  }
  return false;
}

void expectEvenlySpaced(const std::vector<double>& ticks) {
  ASSERT_GE(ticks.size(), 2u);
  const double step = ticks[1] - ticks[0];
  EXPECT_TRUE(isNiceStep(step)) << step;
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
}

TEST(ChartTest, NiceTicksUnitRange) {
  const std::vector<double> ticks = niceTicks(0.0, 1.0);
  ASSERT_EQ(ticks.size(), 6u);
  for (int i = 0; i <= 5; ++i) EXPECT_NEAR(ticks[i], 0.2 * i, 1e-12);
  EXPECT_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 1.0);
}

TEST(ChartTest, NiceTicksCoverAnUnevenRange) {
  const std::vector<double> ticks = niceTicks(-3.7, 12.2);
  expectEvenlySpaced(ticks);
  EXPECT_LE(ticks.front(), -3.7);
  EXPECT_GE(ticks.back(), 12.2);
  EXPECT_GE(ticks.size(), 4u);
  EXPECT_LE(ticks.size(), 9u);
  // Step 5: -5, 0, 5, 10, 15.
  EXPECT_DOUBLE_EQ(ticks[1] - ticks[0], 5.0);
  EXPECT_DOUBLE_EQ(ticks.front(), -5.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 15.0);
}

TEST(ChartTest, NiceTicksAtExtremeMagnitudes) {
  for (auto [lo, hi] : {std::pair{1e-9, 3e-9}, {-2e12, 7e12}, {1000.0, 1000.5}, {-1e-300, 1e-300}}) {
    const std::vector<double> ticks = niceTicks(lo, hi);
    expectEvenlySpaced(ticks);
    EXPECT_LE(ticks.front(), lo);
    EXPECT_GE(ticks.back(), hi);
    EXPECT_LE(ticks.size(), 12u);
  }
  EXPECT_EQ(niceTicks(1.0, 1.0), std::vector<double>{1.0});
  EXPECT_TRUE(niceTicks(std::nan(""), 1.0).empty());
  EXPECT_LE(niceTicks(1e6, 1e6 + 1e-10).size(), 1000u);  // below double resolution: no endless loop
  EXPECT_EQ(niceTicks(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()).size(), 2u);
}

TEST(ChartTest, SeriesColoursAreDistinct) {
  std::set<std::tuple<float, float, float>> colours;
  for (int i = 0; i < 8; ++i) {
    const Rgba c = seriesColour(i);
    EXPECT_EQ(c.a, 1.0f);
    EXPECT_LT(0.299f * c.r + 0.587f * c.g + 0.114f * c.b, 0.8f) << "too light on white: " << i;
    colours.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(colours.size(), 8u);
  EXPECT_EQ(seriesColour(8).r, seriesColour(0).r);
  EXPECT_EQ(seriesColour(-1).g, seriesColour(7).g);
}

ChartSeries series(std::vector<double> x, std::vector<double> y) {
  ChartSeries s;
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

TEST(ChartTest, RangesPadDataAndIncludeLimits) {
  Chart chart;
  chart.series.push_back(series({0, 5, 10}, {-1, 0.5, 1}));
  const auto r0 = chartRanges(chart);
  const double x0 = r0[0], x1 = r0[1];
  double y0 = r0[2], y1 = r0[3];
  EXPECT_DOUBLE_EQ(x0, 0.0);  // time is not padded
  EXPECT_DOUBLE_EQ(x1, 10.0);
  EXPECT_LT(y0, -1.04);  // 5 % of 2 below -1, then a tick
  EXPECT_GT(y1, 1.04);
  EXPECT_GE(y0, -2.0);
  EXPECT_LE(y1, 2.0);

  chart.limits.push_back({"max", 3.3});
  const auto r = chartRanges(chart);
  y0 = r[2];
  y1 = r[3];
  EXPECT_GE(y1, 3.3 + 0.05 * 4.3 - 1e-9);
  EXPECT_LE(y0, -1.0);

  chart.x_min = 2;
  chart.x_max = 4;
  chart.y_min = -0.5;
  chart.y_max = 0.5;
  EXPECT_EQ(chartRanges(chart), (std::array<double, 4>{2, 4, -0.5, 0.5}));
}

TEST(ChartTest, RangesOfDegenerateData) {
  Chart chart;
  EXPECT_EQ(chartRanges(chart), (std::array<double, 4>{0, 1, 0, 1}));  // nothing at all
  const double nan = std::nan("");
  chart.series.push_back(series({0, 1, 2}, {nan, nan, nan}));
  EXPECT_EQ(chartRanges(chart), (std::array<double, 4>{0, 1, 0, 1}));
  chart.series[0] = series({0, 1, 2}, {5, 5, 5});  // flat: +-10 %
  auto r = chartRanges(chart);
  EXPECT_LE(r[2], 4.5);
  EXPECT_GE(r[3], 5.5);
  EXPECT_GE(r[2], 4.0);
  EXPECT_LE(r[3], 6.0);
  chart.series[0] = series({3}, {0});  // one point at zero: +-1
  r = chartRanges(chart);
  EXPECT_LT(r[0], 3.0);
  EXPECT_GT(r[1], 3.0);
  EXPECT_LE(r[2], -1.0);
  EXPECT_GE(r[3], 1.0);
  chart.series[0] = series({0, 1}, {1e-9, 3e-9});
  r = chartRanges(chart);
  EXPECT_LE(r[2], 1e-9);
  EXPECT_GE(r[3], 3e-9);
  EXPECT_LT(r[3] - r[2], 1e-8);
}

TEST(ChartTest, FormatTickIsCompact) {
  EXPECT_EQ(formatTick(0.2, 0.2), "0.2");
  EXPECT_EQ(formatTick(1.0, 0.2), "1");
  EXPECT_EQ(formatTick(-5, 5), "-5");
  EXPECT_EQ(formatTick(12.5, 0.5), "12.5");
  EXPECT_EQ(formatTick(1e-17, 0.1), "0");
  EXPECT_EQ(formatTick(-1e-17, 0.1), "0");
  EXPECT_EQ(formatTick(0.004, 0.002), "0.004");
  EXPECT_EQ(formatTick(1500000, 500000, 2e6), "1.5e6");
  EXPECT_EQ(formatTick(2e-5, 1e-5, 5e-5), "2e-5");
  EXPECT_EQ(formatTick(0, 1e-5, 5e-5), "0");
  EXPECT_EQ(formatTick(250000, 50000), "250000");
}

}  // namespace
}  // namespace stewart
