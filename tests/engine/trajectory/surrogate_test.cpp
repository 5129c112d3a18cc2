#include "engine/trajectory/surrogate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include "engine/trajectory/pose_trace.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using test::TempDir;

using ::testing::HasSubstr;

SurrogateSignal parse(const std::string& text, const std::string& time_unit = "s") {
  std::istringstream in(text);
  return parseSurrogateSignal(in, "belt.txt", time_unit);
}

TEST(Surrogate, DecimalCommasWithSemicolonsAndTabs) {
  const SurrogateSignal s = parse("\xEF\xBB\xBFtime;belt\r\n0;0,125\r\n\r\n0,5;-0,25\r\n# pause\n1\t1,5\n1,5 2,0\n");
  ASSERT_EQ(s.times.size(), 4u);
  EXPECT_DOUBLE_EQ(s.times[1], 0.5);
  EXPECT_DOUBLE_EQ(s.values[0], 0.125);
  EXPECT_DOUBLE_EQ(s.values[1], -0.25);
  EXPECT_DOUBLE_EQ(s.times[2], 1.0);
  EXPECT_DOUBLE_EQ(s.values[2], 1.5);
  EXPECT_DOUBLE_EQ(s.times[3], 1.5);
  EXPECT_DOUBLE_EQ(s.values[3], 2.0);
}

TEST(Surrogate, CommaSeparatedWithDecimalPoints) {
  const SurrogateSignal s = parse("t,value\n0,0.5\n100,1.5\n", "ms");
  ASSERT_EQ(s.times.size(), 2u);
  EXPECT_DOUBLE_EQ(s.times[1], 0.1);
  EXPECT_DOUBLE_EQ(s.values[1], 1.5);
  EXPECT_EQ(parse("time,belt,mm\n0,0.5\n").values.at(0), 0.5);
}

TEST(Surrogate, AmbiguousCommasAreRejected) {
  EXPECT_THAT(errorOf([] { parse("0,0.5\n1,5,2,5\n"); }), HasSubstr("belt.txt:2: ambiguous commas in \"1,5,2,5\""));
}

TEST(Surrogate, MalformedRowsNameFileLineAndText) {
  EXPECT_THAT(errorOf([] { parse("0;1\n1;x1\n"); }), HasSubstr("belt.txt:2: column 2 (displacement): not a number: "
                                                               "got \"x1\""));
  EXPECT_THAT(errorOf([] { parse("0;1\n1;2;3\n"); }), HasSubstr("belt.txt:2: wrong number of fields in \"1;2;3\""));
  EXPECT_THAT(errorOf([] { parse("0;1\n1;nan\n"); }), HasSubstr("belt.txt:2: column 2"));
  EXPECT_THAT(errorOf([] { parse("0;1\n\n0;2\n"); }), HasSubstr("belt.txt:3: column 1 (t): time not strictly"));
  EXPECT_THAT(errorOf([] { parse("\n"); }), HasSubstr("no data rows"));
  EXPECT_THAT(errorOf([] { parse("0;1\n", "h"); }), HasSubstr("unknown unit \"h\""));
}

TEST(Surrogate, MapsOntoOneAxisWithGainAndOffset) {
  SurrogateOptions o;
  o.axis = trace_text::poseAxisFromName("pitch");
  o.gain = 0.01;  // signal unit -> rad
  o.offset = 0.002;
  o.centre = makePose(0.0, 0.0, 0.4, 0.0, 0.1, 0.0);
  const PoseTrajectory t = surrogateTrajectory(parse("0;1\n1;-2\n"), o);
  ASSERT_EQ(t.sampleCount(), 2);
  EXPECT_DOUBLE_EQ(t.poses[0][kPitch], 0.1 + 0.01 + 0.002);
  EXPECT_DOUBLE_EQ(t.poses[1][kPitch], 0.1 - 0.02 + 0.002);
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 0.4);
  EXPECT_EQ(trace_text::poseAxisFromName("Z"), kZ);
  EXPECT_THAT(errorOf([] { trace_text::poseAxisFromName("heave"); }), HasSubstr("\"heave\""));
}

TEST(Surrogate, ReadsAFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("stewart_surrogate_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "belt.csv";
  std::ofstream(path) << "t;mm\n0;0\n0,25;10\n0,5;0\n";
  SurrogateOptions o;
  o.gain = 1e-3;
  const PoseTrajectory t = readSurrogate(path, o);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(t.sampleCount(), 3);
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 0.01);
  EXPECT_THAT(errorOf([&] { readSurrogate(path, o); }), HasSubstr("cannot open"));
}

// --- Chosen columns, units and header rows ------------------------------------------

// A wide export without a header: amplitude [cm] in column 1, time [ms] in column 3,
// the other five columns other channels.
constexpr const char* kSevenColumns =
    "1.5,9,0,7,7,7,7\n"
    "2.25,9,250,7,7,7,7\n"
    "3.5,9,500,7,7,7,7\n";

SurrogateOptions sevenColumnOptions(int time_column, int value_column) {
  SurrogateOptions o;
  o.time_unit = "ms";
  o.value_unit = "cm";
  o.columns = TraceColumns{time_column, {value_column}, 0, std::nullopt, TraceDelimiter::Auto};
  o.centre = makePose(0.0, 0.0, 0.4, 0.0, 0.0, 0.0);
  return o;
}

TEST(Surrogate, SevenColumnCsvReadsCentimetresInColumnOneAndMillisecondsInColumnThree) {
  TempDir dir;
  const auto path = dir.write("belt.csv", kSevenColumns);
  const PoseTrajectory t = readSurrogate(path, sevenColumnOptions(3, 1));
  ASSERT_EQ(t.sampleCount(), 3);
  EXPECT_NEAR(t.times[0], 0.0, 1e-15);
  EXPECT_NEAR(t.times[1], 0.25, 1e-15);
  EXPECT_NEAR(t.times[2], 0.5, 1e-15);
  EXPECT_NEAR(t.poses[0][kZ], 0.4 + 0.015, 1e-15);
  EXPECT_NEAR(t.poses[1][kZ], 0.4 + 0.0225, 1e-15);
  EXPECT_NEAR(t.poses[2][kZ], 0.4 + 0.035, 1e-15);
  for (const Pose& p : t.poses) EXPECT_EQ(p[kX], 0.0);
}

TEST(Surrogate, SwappedColumnsReadTheOtherFieldsAsTimeAndValue) {
  TempDir dir;
  const auto path = dir.write("belt.csv", kSevenColumns);
  // Time from column 1 (1.5, 2.25, 3.5 ms), value from column 3 (0, 250, 500 cm).
  const PoseTrajectory t = readSurrogate(path, sevenColumnOptions(1, 3));
  ASSERT_EQ(t.sampleCount(), 3);
  EXPECT_NEAR(t.times[0], 0.0015, 1e-15);
  EXPECT_NEAR(t.times[2], 0.0035, 1e-15);
  EXPECT_NEAR(t.poses[0][kZ], 0.4, 1e-15);
  EXPECT_NEAR(t.poses[1][kZ], 0.4 + 2.5, 1e-12);
  EXPECT_NEAR(t.poses[2][kZ], 0.4 + 5.0, 1e-12);
  // Column 2 as the value: the constant 9 cm.
  const PoseTrajectory constant = readSurrogate(path, sevenColumnOptions(3, 2));
  for (const Pose& p : constant.poses) EXPECT_NEAR(p[kZ], 0.4 + 0.09, 1e-15);
}

TEST(Surrogate, ValueUnitConvertsBeforeTheGainAndMustSuitTheAxis) {
  SurrogateOptions o;
  o.axis = kPitch;
  o.value_unit = "deg";
  o.gain = -2.0;  // a plain factor once the unit is declared
  const PoseTrajectory t = surrogateTrajectory(parse("0;1\n1;-3\n"), o);
  EXPECT_NEAR(t.poses[0][kPitch], -2.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(t.poses[1][kPitch], 6.0 * std::numbers::pi / 180.0, 1e-15);
  o.value_unit = "mm";
  EXPECT_THAT(errorOf([&] { surrogateTrajectory(parse("0;1\n"), o); }),
              HasSubstr("surrogate value unit on axis pitch: unknown unit \"mm\", expected one of \"rad\", \"deg\""));
  o.axis = kY;
  o.value_unit = "deg";
  EXPECT_THAT(errorOf([&] { surrogateTrajectory(parse("0;1\n"), o); }),
              HasSubstr("on axis y: unknown unit \"deg\", expected one of \"m\", \"cm\", \"mm\""));
  o.value_unit = "mm";
  o.gain = 1.0;
  EXPECT_NEAR(surrogateTrajectory(parse("0;4\n"), o).poses[0][kY], 0.004, 1e-15);
}

SurrogateSignal parseColumns(const std::string& text, const TraceColumns& columns) {
  std::istringstream in(text);
  return parseSurrogateSignal(in, "belt.csv", "ms", columns);
}

TEST(Surrogate, HeaderRowsAreSkippedWhateverTheyHold) {
  TraceColumns c{3, {1}, 0, 2, TraceDelimiter::Auto};
  // Two header rows, the second one numeric: skipped because declared, not detected.
  const SurrogateSignal s = parseColumns("belt export\n0,0,0\n1.5,9,0\n2.25,9,250\n", c);
  ASSERT_EQ(s.times.size(), 2u);
  EXPECT_DOUBLE_EQ(s.values[0], 1.5);
  // Declared header rows switch detection off: a later text line is bad data, named by line and column.
  EXPECT_THAT(errorOf([&] { parseColumns("a\nb\ntime,x,t\n", c); }),
              HasSubstr("belt.csv:3: column 1 (displacement): not a number: got \"time\""));
  // Without the declaration one header line is detected by its time column.
  c.header_rows.reset();
  EXPECT_EQ(parseColumns("amp,x,time_ms\n1.5,9,0\n", c).values.at(0), 1.5);
  c.header_rows = 0;
  EXPECT_THAT(errorOf([&] { parseColumns("amp,x,time_ms\n1.5,9,0\n", c); }), HasSubstr("belt.csv:1: column 1"));
}

TEST(Surrogate, ChosenColumnErrorsNameFileLineColumnValueAndExpectation) {
  const TraceColumns c{3, {1}, 0, std::nullopt, TraceDelimiter::Auto};
  EXPECT_THAT(errorOf([&] { parseColumns("1.5,9,0\n2,9\n", c); }),
              HasSubstr("belt.csv:2: column 3 (t): out of range: got 2 fields in \"2,9\", expected at least 3"));
  EXPECT_THAT(errorOf([&] { parseColumns("1.5,9,0\n# note\nabc,9,10\n", c); }),
              HasSubstr("belt.csv:3: column 1 (displacement): not a number: got \"abc\", expected a finite decimal "
                        "number"));
  EXPECT_THAT(errorOf([&] { parseColumns("1.5,9,0\n2,9,x\n", c); }),
              HasSubstr("belt.csv:2: column 3 (t): not a number: got \"x\""));
  EXPECT_THAT(errorOf([&] { parseColumns("1.5,9,10\n2,9,10\n", c); }),
              HasSubstr("belt.csv:2: column 3 (t): time not strictly increasing: got \"10\", expected a time after "
                        "the one on line 1"));
  // The leftmost bad cell of a row is the one named.
  EXPECT_THAT(errorOf([&] { parseColumns("1.5,9,0\nq,9\n", c); }), HasSubstr("belt.csv:2: column 1 (displacement)"));
  EXPECT_THAT(errorOf([] {
                parseColumns("0,0\n", TraceColumns{2, {2}, 0, std::nullopt, TraceDelimiter::Auto});
              }),
              HasSubstr("surrogate columns: column 2 (displacement) is also the time column"));
  EXPECT_THAT(errorOf([] {
                parseColumns("0,0\n", TraceColumns{0, {2}, 0, std::nullopt, TraceDelimiter::Auto});
              }),
              HasSubstr("surrogate columns: time column 0, expected a column number from 1"));
  EXPECT_THAT(errorOf([] {
                parseColumns("0,0\n", TraceColumns{1, {2, 3}, 0, std::nullopt, TraceDelimiter::Auto});
              }),
              HasSubstr("surrogate columns: got 2 value columns, expected 1"));
}

TEST(Surrogate, CommaOnlyRowsOfChosenColumnsAreCsvButClassicRowsStayUnambiguous) {
  const TraceColumns c{1, {2}, 0, std::nullopt, TraceDelimiter::Auto};
  const SurrogateSignal s = parseColumns("0,1.5,7,7\n10,2.5,7,7\n", c);
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_DOUBLE_EQ(s.values[1], 2.5);
  EXPECT_DOUBLE_EQ(s.times[1], 0.01);
  EXPECT_THAT(errorOf([] { parse("0,0.5\n1,5,2,5\n"); }), HasSubstr("ambiguous commas"));
}

TEST(Surrogate, DeclaredDelimiters) {
  // Blanks after the commas: the automatic rule splits on the blanks; a declared comma does not.
  const TraceColumns comma{1, {2}, 0, std::nullopt, TraceDelimiter::Comma};
  const SurrogateSignal s = parseColumns("0.5, 0.125, x\n1.5, 0.25, y\n", comma);
  EXPECT_DOUBLE_EQ(s.values[0], 0.125);
  EXPECT_DOUBLE_EQ(s.times[1], 0.0015);
  // Semicolons with decimal commas, empty fields kept so a row does not shift.
  const TraceColumns semicolon{3, {1}, 0, std::nullopt, TraceDelimiter::Semicolon};
  EXPECT_DOUBLE_EQ(parseColumns("1,5;;0\n", semicolon).values.at(0), 1.5);
  EXPECT_THAT(errorOf([&] { parseColumns("1,5;;0\n;2;3\n", semicolon); }),
              HasSubstr("belt.csv:2: column 1 (displacement): not a number: got \"\""));
  const TraceColumns tab{2, {1}, 0, std::nullopt, TraceDelimiter::Tab};
  EXPECT_DOUBLE_EQ(parseColumns("0,25\t3\n", tab).values.at(0), 0.25);
  const TraceColumns blanks{2, {1}, 0, std::nullopt, TraceDelimiter::Whitespace};
  EXPECT_DOUBLE_EQ(parseColumns("  0,75 \t  3  \n", blanks).values.at(0), 0.75);
  EXPECT_EQ(trace_text::delimiterFromName("semicolon"), TraceDelimiter::Semicolon);
  EXPECT_THAT(errorOf([] { trace_text::delimiterFromName("pipe"); }),
              HasSubstr("unknown delimiter \"pipe\", expected one of \"auto\", \"comma\""));
}

}  // namespace
}  // namespace stewart
