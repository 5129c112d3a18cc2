#include "engine/project/pose_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace stewart {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

PoseTable parse(const std::string& text) {
  std::istringstream in(text);
  return parsePoseTable(in, "table.csv");
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

TEST(PoseTable, ConvertsUnitSuffixesToSi) {
  const PoseTable t = parse(
      "t_ms,x_mm,y_cm,z_m,roll_deg,pitch_rad,yaw\n"
      "0,10,2,0.125,90,0.1,0.2\n"
      "250,-5,0,0.13,-45,0,0\n");
  ASSERT_EQ(t.poses.size(), 2u);
  ASSERT_EQ(t.times.size(), 2u);
  EXPECT_DOUBLE_EQ(t.times[1], 0.25);
  EXPECT_DOUBLE_EQ(t.poses[0][kX], 0.010);
  EXPECT_DOUBLE_EQ(t.poses[0][kY], 0.02);
  EXPECT_DOUBLE_EQ(t.poses[0][kZ], 0.125);
  EXPECT_DOUBLE_EQ(t.poses[0][kRoll], 90 * kDeg);
  EXPECT_DOUBLE_EQ(t.poses[0][kPitch], 0.1);
  EXPECT_DOUBLE_EQ(t.poses[0][kYaw], 0.2);
  EXPECT_DOUBLE_EQ(t.poses[1][kX], -0.005);
  EXPECT_DOUBLE_EQ(t.poses[1][kRoll], -45 * kDeg);
}

TEST(PoseTable, SkipsCommentsAndBlankLinesAndDefaultsMissingColumnsToZero) {
  const PoseTable t = parse(
      "# breathing sample\n"
      "\n"
      "t, z_mm   # heave only\n"
      "  0.0, 125\n"
      "# a comment between rows\n"
      "\n"
      "0.5, 130.5\n");
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 0.5}));
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 0.1305);
  for (int k : {kX, kY, kRoll, kPitch, kYaw}) EXPECT_EQ(t.poses[1][k], 0.0);
}

TEST(PoseTable, AcceptsWhitespaceSeparatedFieldsAndNoTimeColumn) {
  const PoseTable t = parse("x\ty  z\n0.1 \t 0.2   1.5e0\n+0.3 -0.2 2\n");
  EXPECT_TRUE(t.times.empty());
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(t.poses[0][kZ], 1.5);
  EXPECT_DOUBLE_EQ(t.poses[1][kX], 0.3);
  EXPECT_DOUBLE_EQ(t.poses[1][kY], -0.2);
}

TEST(PoseTable, SkipsTheActuatorColumnsOfJobOutputs) {
  // As a trajectory job writes them; NaN in an actuator column (unreachable) is fine.
  const PoseTable t = parse("t_s,z_m,q1_m,qd1_m_per_s,qdd12_rad_per_s2\n0,2,2.1,nan,0\n0.5,2.1,2.2,0.2,1\n");
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(t.times[1], 0.5);
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 2.1);
  // Only q/qd/qdd with a leg number and a unit suffix are actuator columns.
  EXPECT_THAT(errorOf("t,q_m\n0,1\n"), HasSubstr("unknown column: got \"q_m\""));
  EXPECT_THAT(errorOf("t,q1\n0,1\n"), HasSubstr("unknown column: got \"q1\""));
}

TEST(PoseTable, BadNumberNamesLineColumnAndText) {
  const std::string e = errorOf("# header next\nt,x_mm,z\n0,1,2\n1,abc,2\n");
  EXPECT_THAT(e, HasSubstr("table.csv:4:"));
  EXPECT_THAT(e, HasSubstr("column \"x_mm\" (field 2)"));
  EXPECT_THAT(e, HasSubstr("\"abc\""));
  EXPECT_THAT(errorOf("x,z\n1,2x\n"), HasSubstr("table.csv:2: column \"z\" (field 2): not a number: got \"2x\""));
  EXPECT_THAT(errorOf("x,z\n1,\n"), HasSubstr("column \"z\""));
}

TEST(PoseTable, RejectsNonIncreasingTime) {
  const std::string e = errorOf("t,z\n0,1\n1,1\n1,1\n");
  EXPECT_THAT(e, HasSubstr("table.csv:4:"));
  EXPECT_THAT(e, HasSubstr("not strictly increasing"));
  EXPECT_THAT(e, HasSubstr("line 3"));
  EXPECT_THAT(errorOf("t,z\n2,1\n1,1\n"), HasSubstr("table.csv:3:"));
}

TEST(PoseTable, RejectsBadHeadersAndShapes) {
  EXPECT_THAT(errorOf("t,x_km\n0,1\n"), HasSubstr("table.csv:1: header field 2: unknown column: got \"x_km\""));
  EXPECT_THAT(errorOf("x,x_mm\n0,1\n"), HasSubstr("duplicate column: got \"x_mm\""));
  EXPECT_THAT(errorOf("x,y\n0,1,2\n"), HasSubstr("table.csv:2: wrong number of fields: got 3, expected 2"));
  EXPECT_THAT(errorOf("# only comments\n\n"), HasSubstr("no header row"));
  EXPECT_THAT(errorOf("x,y\n"), HasSubstr("no data rows"));
}

TEST(PoseTable, ReadsFilesAndNamesMissingOnes) {
  const auto path =
      std::filesystem::temp_directory_path() / ("stewart_pose_table_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(path);
    out << "t_s yaw_deg\n0 0\n0.1 10\n";
  }
  const PoseTable t = readPoseTable(path);
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_NEAR(t.poses[1][kYaw], 10 * kDeg, 1e-15);
  std::filesystem::remove(path);
  try {
    readPoseTable(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_THAT(e.what(), HasSubstr("cannot open the pose table"));
  }
}

}  // namespace
}  // namespace stewart
