#include "panels/plot_ticks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace stewart::panels {
namespace {

void expectValues(const Ticks& t, const std::vector<double>& expected) {
  ASSERT_EQ(t.values.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(t.values[i], expected[i], 1e-12 * std::max(1.0, std::abs(expected[i]))) << "tick " << i;
  }
}

TEST(NiceTicks, UnitRangeInFifths) {
  const Ticks t = niceTicks(0, 1, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  expectValues(t, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(t.values[3], 0.6);  // computed as 6/10, not 3 x 0.2
}

TEST(NiceTicks, StepsAreOneTwoFive) {
  EXPECT_DOUBLE_EQ(niceTicks(0, 10, 10).step, 1);
  EXPECT_DOUBLE_EQ(niceTicks(0, 10, 5).step, 2);
  EXPECT_DOUBLE_EQ(niceTicks(0, 10, 2).step, 5);
  EXPECT_DOUBLE_EQ(niceTicks(0, 100, 1).step, 100);
  EXPECT_DOUBLE_EQ(niceTicks(0, 7, 5).step, 1);  // raw 1.4 rounds to 1 (nearer than 2 in log scale)
  EXPECT_DOUBLE_EQ(niceTicks(0, 8, 5).step, 2);  // raw 1.6 rounds to 2
}

TEST(NiceTicks, AllInsideRange) {
  const Ticks t = niceTicks(0.13, 0.97, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  expectValues(t, {0.2, 0.4, 0.6, 0.8});
  for (double v : t.values) {
    EXPECT_GE(v, 0.13);
    EXPECT_LE(v, 0.97);
  }
}

TEST(NiceTicks, NegativeRanges) {
  expectValues(niceTicks(-1, 0, 5), {-1, -0.8, -0.6, -0.4, -0.2, 0});
  const Ticks t = niceTicks(-0.35, 0.35, 4);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  expectValues(t, {-0.2, 0, 0.2});
  EXPECT_EQ(t.values[1], 0.0);
  expectValues(niceTicks(-2500, -1000, 3), {-2500, -2000, -1500, -1000});
}

TEST(NiceTicks, ReversedBoundsAreSwapped) {
  expectValues(niceTicks(1, 0, 5), {0, 0.2, 0.4, 0.6, 0.8, 1.0});
}

TEST(NiceTicks, TinySpan) {
  const Ticks t = niceTicks(1.0, 1.0 + 1e-9, 5);
  EXPECT_NEAR(t.step, 2e-10, 1e-24);
  ASSERT_GE(t.values.size(), 5u);
  ASSERT_LE(t.values.size(), 6u);
  for (double v : t.values) {
    EXPECT_GE(v, 1.0);
    EXPECT_LE(v, 1.0 + 1e-9);
  }
  expectValues(niceTicks(0, 3e-7, 3), {0, 1e-7, 2e-7, 3e-7});
}

TEST(NiceTicks, HugeSpan) {
  const Ticks t = niceTicks(0, 1e12, 5);
  EXPECT_DOUBLE_EQ(t.step, 2e11);
  expectValues(t, {0, 2e11, 4e11, 6e11, 8e11, 1e12});
  EXPECT_DOUBLE_EQ(niceTicks(-1e300, 1e300, 4).step, 5e299);
}

TEST(NiceTicks, EqualBoundsGiveOneTick) {
  Ticks t = niceTicks(3, 3, 5);
  expectValues(t, {3});
  EXPECT_GT(t.step, 0);
  t = niceTicks(0, 0, 5);
  expectValues(t, {0});
  EXPECT_GT(t.step, 0);
}

TEST(NiceTicks, NonFiniteGivesNothing) {
  EXPECT_TRUE(niceTicks(0, std::numeric_limits<double>::infinity(), 5).values.empty());
  EXPECT_TRUE(niceTicks(std::nan(""), 1, 5).values.empty());
  EXPECT_TRUE(niceTicks(-1.7e308, 1.7e308, 5).values.empty());  // span overflows
}

TEST(NiceTicks, SpanBelowResolutionGivesBounds) {
  const double lo = 1e16;
  const Ticks t = niceTicks(lo, lo + 4, 5);
  expectValues(t, {lo, lo + 4});
}

TEST(FormatTick, DecimalsFollowTheStep) {
  EXPECT_EQ(formatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(formatTick(1500, 500), "1500");
  EXPECT_EQ(formatTick(0.2, 0.2), "0.2");
  EXPECT_EQ(formatTick(1, 0.2), "1.0");
  EXPECT_EQ(formatTick(0.5, 0.25), "0.50");  // a non-nice step still prints exactly
  EXPECT_EQ(formatTick(-3, 1), "-3");
  EXPECT_EQ(formatTick(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(formatTick(0.0003, 0.0001), "0.0003");
}

TEST(FormatTick, NoNegativeZero) {
  EXPECT_EQ(formatTick(-0.0, 0.1), "0.0");
  EXPECT_EQ(formatTick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(formatTick(-0.0, 1), "0");
  EXPECT_EQ(formatTick(-1e-20, 1e-5), "0");
}

TEST(FormatTick, ExponentFormForLargeValuesAndTinySteps) {
  EXPECT_EQ(formatTick(2e6, 1e6), "2e6");
  EXPECT_EQ(formatTick(2.5e6, 5e5), "2.5e6");
  EXPECT_EQ(formatTick(-1.5e9, 5e8), "-1.5e9");
  EXPECT_EQ(formatTick(5e-5, 5e-5), "5e-5");
  EXPECT_EQ(formatTick(1.2e-5, 2e-6), "1.2e-5");
  EXPECT_EQ(formatTick(999999, 1), "999999");
}

TEST(FormatValue, FourSignificantDigitsAndUnit) {
  EXPECT_EQ(formatValue(0.012345, "m"), "0.01235 m");
  EXPECT_EQ(formatValue(1.5, "s"), "1.500 s");
  EXPECT_EQ(formatValue(-123.456, "N"), "-123.5 N");
  EXPECT_EQ(formatValue(12345.6, "N"), "12346 N");
  EXPECT_EQ(formatValue(9.99996, "m"), "10.00 m");  // rounding moves to the next decade
  EXPECT_EQ(formatValue(0, "rad"), "0 rad");
  EXPECT_EQ(formatValue(2.5, ""), "2.500");
  EXPECT_EQ(formatValue(1.23456e-7, "m"), "1.235e-7 m");
  EXPECT_EQ(formatValue(6.02e23, ""), "6.020e23");
  EXPECT_EQ(formatValue(std::nan(""), "m"), "-");
  EXPECT_EQ(formatValue(-std::numeric_limits<double>::infinity(), "m"), "-inf m");
}

}  // namespace
}  // namespace stewart::panels
