#include "engine/trajectory/pose_trace.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using test::TempDir;

using ::testing::HasSubstr;

PoseTrajectory parse(const std::string& text, const PoseTraceOptions& options = {}) {
  std::istringstream in(text);
  return parsePoseTrace(in, "trace.txt", options);
}

void expectPoseNear(const Pose& a, const Pose& b, double tol = 1e-12) {
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], tol) << "coordinate " << i;
}

TEST(PoseTrace, MillimetreDegreeFileEqualsMetreRadianFile) {
  TempDir dir;
  const auto si = dir.write("si.txt",
                            "t x y z rx ry rz\n"
                            "0 0 0 0 0 0 0\n"
                            "0.5 0.001 -0.002 0.003 0.0174532925199433 0 -0.0349065850398866\n");
  const auto mm = dir.write("mm.csv",
                            "# exported trace\n"
                            "t_ms,x_mm,y_mm,z_mm,rx_deg,ry_deg,rz_deg\n"
                            "\n"
                            "0,0,0,0,0,0,0\n"
                            "500, 1, -2, 3, 1, 0, -2   # comment\n");
  PoseTraceOptions o;
  o.length_unit = "mm";
  o.angle_unit = "deg";
  o.time_unit = "ms";
  const PoseTrajectory a = readPoseTrace(si);
  const PoseTrajectory b = readPoseTrace(mm, o);
  ASSERT_EQ(a.sampleCount(), 2);
  ASSERT_EQ(b.sampleCount(), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(a.times[k], b.times[k], 1e-15);
    expectPoseNear(a.poses[k], b.poses[k], 1e-12);
  }
  EXPECT_NEAR(b.poses[1][kZ], 0.003, 1e-15);
  EXPECT_NEAR(b.poses[1][kYaw], -2.0 * std::numbers::pi / 180.0, 1e-12);
  {
    o.length_unit = "cm";
    const PoseTrajectory c = parse("0 1 0 0 0 0 0\n", o);
    EXPECT_NEAR(c.poses[0][kX], 0.01, 1e-15);
  }
}

TEST(PoseTrace, CentreIsAddedAndComposed) {
  PoseTraceOptions o;
  o.centre = makePose(0.1, 0.2, 0.5, 0.0, 0.0, 0.3);
  const PoseTrajectory t = parse("0 0.01 0 0 0 0 0.2\n", o);
  expectPoseNear(t.poses[0], makePose(0.11, 0.2, 0.5, 0.0, 0.0, 0.5));
}

TEST(PoseTrace, AxisMappingParsesNamesNumbersAndSigns) {
  const AxisMapping m = parseAxisMapping("x=LR, y=-AP, z=si", {"LR", "SI", "AP"});
  EXPECT_EQ(m.source, (std::array<int, 3>{0, 2, 1}));
  EXPECT_EQ(m.sign, (std::array<int, 3>{1, -1, 1}));
  const AxisMapping n = parseAxisMapping("z=2,x=1,y=-3");
  EXPECT_EQ(n.source, m.source);
  EXPECT_EQ(n.sign, m.sign);
  const AxisMapping id = parseAxisMapping("");
  EXPECT_TRUE(id.matrix().isIdentity());
  EXPECT_THAT(errorOf([] { parseAxisMapping("x=LR,y=LR,z=SI", {"LR", "SI", "AP"}); }), HasSubstr("used twice"));
  EXPECT_THAT(errorOf([] { parseAxisMapping("x=LR,y=AP", {"LR", "SI", "AP"}); }), HasSubstr("z not mapped"));
  EXPECT_THAT(errorOf([] {
                parseAxisMapping("x=LR,y=AP,z=CC", {"LR", "SI", "AP"});
              }),
              HasSubstr("unknown source axis \"CC\""));
  EXPECT_THAT(errorOf([] { parseAxisMapping("w=1,y=2,z=3"); }), HasSubstr("x, y or z"));
}

TEST(PoseTrace, AxisMappingMapsTranslationsWithSigns) {
  PoseTraceOptions o;
  o.source_axes = {"LR", "SI", "AP"};
  o.axis_mapping = "x=LR,y=-AP,z=SI";
  // LR = 1 mm, SI = 2 mm, AP = 3 mm.
  o.length_unit = "mm";
  const PoseTrajectory t = parse("0 1 2 3 0 0 0\n", o);
  expectPoseNear(t.poses[0], makePose(0.001, -0.003, 0.002, 0, 0, 0), 1e-15);
}

TEST(PoseTrace, RotationAboutSourceSiMapsToPlatformZ) {
  PoseTraceOptions o;
  o.source_axes = {"LR", "SI", "AP"};
  o.axis_mapping = "x=LR,y=-AP,z=SI";
  // A pure rotation of 0.1 rad about SI (source axis 2, i.e. "ry" in the file) is a yaw in the platform frame.
  const PoseTrajectory si = parse("0 0 0 0 0 0.1 0\n", o);
  expectPoseNear(si.poses[0], makePose(0, 0, 0, 0, 0, 0.1));
  // About AP (source 3): platform y is -AP, so it is a pitch of -0.1.
  const PoseTrajectory ap = parse("0 0 0 0 0 0 0.1\n", o);
  expectPoseNear(ap.poses[0], makePose(0, 0, 0, 0, -0.1, 0));
  // About LR: roll.
  const PoseTrajectory lr = parse("0 0 0 0 0.1 0 0\n", o);
  expectPoseNear(lr.poses[0], makePose(0, 0, 0, 0.1, 0, 0));
  // A combined rotation: R_platform = P R_source P^T.
  const PoseTrajectory c = parse("0 0 0 0 0.1 0.2 -0.3\n", o);
  const Mat3 P = parseAxisMapping(o.axis_mapping, o.source_axes).matrix();
  const Mat3 expected = P * rotationFromRpy(0.1, 0.2, -0.3) * P.transpose();
  EXPECT_TRUE(rotationOf(c.poses[0]).isApprox(expected, 1e-12));
}

TEST(PoseTrace, MalformedRowsNameFileLineAndColumn) {
  EXPECT_THAT(errorOf([] { parse("0 0 0 0 0 0 0\n1 0 0 abc 0 0 0\n"); }),
              HasSubstr("trace.txt:2: column 4 (z): not a number: got \"abc\""));
  EXPECT_THAT(errorOf([] { parse("0 0 0 0 0 0 0\n\n1 0 0 0 0 0\n"); }),
              HasSubstr("trace.txt:3: wrong number of fields: got 6, expected 7"));
  EXPECT_THAT(errorOf([] { parse("0 0 0 0 0 0 0\n1 nan 0 0 0 0 0\n"); }), HasSubstr("trace.txt:2: column 2 (x)"));
  EXPECT_THAT(errorOf([] { parse("0 0 0 0 0 0 0\n1,0,,0,0,0,0\n"); }), HasSubstr("trace.txt:2: column 3 (y)"));
  EXPECT_THAT(errorOf([] { parse("0 0 0 0 0 0 0\n0 0 0 0 0 0 0\n"); }),
              HasSubstr("trace.txt:2: column 1 (t): time not strictly increasing"));
  EXPECT_THAT(errorOf([] { parse("# only a comment\n"); }), HasSubstr("trace.txt: no data rows"));
}

TEST(PoseTrace, UnknownUnitNamesTheUnitAndTheAcceptedOnes) {
  PoseTraceOptions o;
  o.length_unit = "in";
  const std::string e = errorOf([&] { parse("0 0 0 0 0 0 0\n", o); });
  EXPECT_THAT(e, HasSubstr("\"in\""));
  EXPECT_THAT(e, HasSubstr("\"m\", \"cm\", \"mm\""));
  o.length_unit = "m";
  o.angle_unit = "grad";
  EXPECT_THAT(errorOf([&] { parse("0 0 0 0 0 0 0\n", o); }), HasSubstr("\"rad\", \"deg\""));
  o.angle_unit = "rad";
  o.time_unit = "min";
  EXPECT_THAT(errorOf([&] { parse("0 0 0 0 0 0 0\n", o); }), HasSubstr("\"s\", \"ms\""));
}

TEST(PoseTrace, CrlfBomAndMissingFile) {
  const PoseTrajectory t = parse("\xEF\xBB\xBFt,x,y,z,rx,ry,rz\r\n0,0,0,0.5,0,0,0\r\n1,0,0,0.25,0,0,0\r\n");
  ASSERT_EQ(t.sampleCount(), 2);
  EXPECT_DOUBLE_EQ(t.poses[1][kZ], 0.25);
  EXPECT_THAT(errorOf([] { readPoseTrace("/nonexistent/stewart_trace.txt"); }), HasSubstr("cannot open"));
}

TEST(PoseTrace, YawStaysContinuousAcrossPi) {
  const PoseTrajectory t = parse("0 0 0 0 0 0 3.1\n1 0 0 0 0 0 3.2\n");
  EXPECT_NEAR(t.poses[1][kYaw], 3.2, 1e-12);
}

// --- Chosen columns ----------------------------------------------------------------

PoseTraceOptions withColumns(int time, std::vector<int> values, TraceDelimiter delimiter = TraceDelimiter::Auto) {
  PoseTraceOptions o;
  o.columns = TraceColumns{time, std::move(values), 0, std::nullopt, delimiter};
  return o;
}

TEST(PoseTrace, TranslationOnlyTraceReadsItsChosenColumnsInDeclaredUnits) {
  TempDir dir;
  // An export with a header, semicolons and decimal commas: z, t [ms], a label, y, x [cm].
  const auto path = dir.write("trace.csv",
                              "SI;time;label;AP;LR\n"
                              "0,5;0;a;-1;2\n"
                              "1,5;40;b;-2;2,5\n");
  PoseTraceOptions o = withColumns(2, {5, 4, 1}, TraceDelimiter::Semicolon);
  o.length_unit = "cm";
  o.time_unit = "ms";
  o.centre = makePose(0.1, 0.0, 0.5, 0.0, 0.0, 0.3);
  const PoseTrajectory t = readPoseTrace(path, o);
  ASSERT_EQ(t.sampleCount(), 2);
  EXPECT_NEAR(t.times[1], 0.04, 1e-15);
  expectPoseNear(t.poses[0], makePose(0.1 + 0.02, -0.01, 0.5 + 0.005, 0.0, 0.0, 0.3), 1e-15);
  expectPoseNear(t.poses[1], makePose(0.1 + 0.025, -0.02, 0.5 + 0.015, 0.0, 0.0, 0.3), 1e-15);
}

TEST(PoseTrace, ReorderedSixColumnsEqualTheClassicLayout) {
  const std::string classic = "0 1 2 3 0.1 0.2 0.3\n1 4 5 6 -0.1 0.05 0.2\n";
  // The same samples as rz ry rx z y x, t, plus an ignored column.
  const std::string reordered = "0.3,0.2,0.1,3,2,1,0,99\n0.2,0.05,-0.1,6,5,4,1,99\n";
  const PoseTrajectory a = parse(classic);
  const PoseTrajectory b = parse(reordered, withColumns(7, {6, 5, 4, 3, 2, 1}));
  ASSERT_EQ(b.sampleCount(), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(a.times[k], b.times[k]);
    expectPoseNear(a.poses[k], b.poses[k], 0.0);
  }
  // The classic column order on the reordered file reads other values: x = 0.2 (its column 2), and so on.
  const PoseTrajectory wrong = parse(reordered, withColumns(7, {2, 3, 4, 5, 6, 1}));
  EXPECT_DOUBLE_EQ(wrong.poses[0][kX], 0.2);
  EXPECT_DOUBLE_EQ(wrong.poses[0][kZ], 3.0);
}

TEST(PoseTrace, ChosenColumnErrorsNameFileLineColumnValueAndExpectation) {
  const PoseTraceOptions three = withColumns(1, {2, 3, 9});
  EXPECT_THAT(errorOf([&] { parse("0 0 0 0 0 0 0 0 0\n1 0 0 0 0 0 0\n", three); }),
              HasSubstr("trace.txt:2: column 9 (z): out of range: got 7 fields in \"1 0 0 0 0 0 0\", expected at "
                        "least 9"));
  EXPECT_THAT(errorOf([&] { parse("0 0 0 0 0 0 0 0 0\n1 0 mm 0 0 0 0 0 0\n", three); }),
              HasSubstr("trace.txt:2: column 3 (y): not a number: got \"mm\", expected a finite decimal number"));
  EXPECT_THAT(errorOf([&] { parse("5 0 0 0 0 0 0 0 0\n\n4 0 0 0 0 0 0 0 0\n", three); }),
              HasSubstr("trace.txt:3: column 1 (t): time not strictly increasing: got \"4\""));
  EXPECT_THAT(errorOf([] {
                parse("0 0 0 0\n", withColumns(1, {2, 3, 2}));
              }),
              HasSubstr("pose trace columns: column 2 (z) is chosen twice (also for x)"));
  EXPECT_THAT(errorOf([] {
                parse("0 0 0 0\n", withColumns(3, {2, 3, 4}));
              }),
              HasSubstr("pose trace columns: column 3 (y) is also the time column"));
  EXPECT_THAT(errorOf([] {
                parse("0 0 0 0\n", withColumns(1, {2, 3, 4, 5}));
              }),
              HasSubstr("got 4 value columns, expected 3 (x y z) or 6 (x y z rx ry rz)"));
  // Rows of chosen columns may be wider or narrower than seven fields, as long as they hold the columns.
  EXPECT_EQ(parse("0 1 2 3\n1 1 2 3 4 5 6 7 8\n", withColumns(1, {2, 3, 4})).sampleCount(), 2);
}

TEST(PoseTrace, DeclaredHeaderRowsAndDelimiter) {
  PoseTraceOptions o = withColumns(1, {2, 3, 4}, TraceDelimiter::Tab);
  o.columns.header_rows = 3;
  const PoseTrajectory t = parse("Recorder v2\n\nt\tx\ty\tz\n0\t0,001\t0\t0\n1\t0,002\t0\t0\n", o);
  ASSERT_EQ(t.sampleCount(), 2);
  EXPECT_NEAR(t.poses[1][kX], 0.002, 1e-15);
  o.columns.header_rows = 2;
  EXPECT_THAT(errorOf([&] { parse("Recorder v2\n\nt\tx\ty\tz\n0\t0\t0\t0\n", o); }),
              HasSubstr("trace.txt:3: column 1 (t): not a number: got \"t\""));
  // The classic layout still checks seven fields on a header and on every row.
  EXPECT_THAT(errorOf([] { parse("t x y z\n0 0 0 0 0 0 0\n"); }),
              HasSubstr("trace.txt:1: wrong number of fields: got 4, expected 7"));
}

}  // namespace
}  // namespace stewart
