#include "engine/trajectory/surrogate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "engine/trajectory/pose_trace.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;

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

}  // namespace
}  // namespace stewart
