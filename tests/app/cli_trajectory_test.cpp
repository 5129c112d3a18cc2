// `stewart trajectory` and trajectory jobs through the built binary: the
// summary, the CSV, the exit codes, and malformed source files (truncated C3D,
// a bad CSV row, NaN, an unknown unit) exiting 2 with the file and the row or
// byte offset in the message.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/app/cli_support.hpp"
#include "tests/test_data.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using namespace stewart::test::cli;

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The organ example's platform (or another example's) with the given trajectories, one job per trajectory.
fs::path writeProject(const fs::path& dir, const json& trajectories,
                      const std::string& example = "organ_breathing.json") {
  json doc = json::parse(readFile(project(example)));
  doc["trajectories"] = trajectories;
  doc["jobs"] = json::array();
  for (const json& t : trajectories)
    doc["jobs"].push_back({{"name", t["name"]}, {"kind", "trajectory"}, {"trajectory", t["name"]}});
  const fs::path path = dir / "project.json";
  writeText(path, doc.dump(2));
  return path;
}

// A plain marker CSV of three markers moving slowly in z, 50 frames.
std::string markerCsv(int bad_line = -1, const std::string& bad_cell = "") {
  std::string text = "A X,A Y,A Z,B X,B Y,B Z,C X,C Y,C Z\n";
  for (int f = 0; f < 50; ++f) {
    const std::string z = std::to_string(0.1 * f);
    std::string row = "0,0," + z + ",100,0," + z + ",50,80," + z;
    if (f + 2 == bad_line) row = "0," + bad_cell + "," + z + ",100,0," + z + ",50,80," + z;
    text += row + "\n";
  }
  return text;
}

json markerSource(const std::string& file) {
  return {{"name", "rec"}, {"type", "markers"}, {"file", file}, {"markers", {"A", "B", "C"}}, {"rate", 100}};
}

TEST(CliTrajectory, PrintsASummaryAndWritesTheCsv) {
  const fs::path dir = scratchDir();
  const fs::path csv = dir / "breathing.csv";
  const CliResult r = runCli(
      {"trajectory", project("organ_breathing.json").string(), "--source", "breathing_model", "--out", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("trajectory 'breathing_model' (breathing_model) on 'Organ-motion platform (6-RSS)'"));
  EXPECT_THAT(r.out, HasSubstr("samples    12001 over 120 s from t = 0 s, 100 Hz"));
  EXPECT_THAT(r.out, HasSubstr("limits     within every limit"));
  EXPECT_THAT(r.out, HasSubstr("wrote      " + csv.string()));
  EXPECT_EQ(lineCount(csv), 12001u + 1);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(0, 50), "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,q1_rad,");
}

TEST(CliTrajectory, JsonSummaryHasRangesLimitsAndNotes) {
  const CliResult r =
      runCli({"trajectory", project("stewart_lift.json").string(), "--source", "test5_tilted_up_V2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = parseOut(r);
  EXPECT_EQ(s["family"], "rss3_lift");
  EXPECT_EQ(s["type"], "lift_test");
  EXPECT_NEAR(s["range"]["z_m"]["span"].get<double>(), 0.240, 1e-12);  // 10 mm -> 250 mm
  EXPECT_NEAR(s["range"]["roll_deg"]["min"].get<double>(), -2.5, 1e-4);
  EXPECT_NEAR(s["range"]["roll_rad"]["min"].get<double>(), -0.043633, 1e-6);
  EXPECT_EQ(s["limits"]["within_limits"], true);
  EXPECT_TRUE(s["limits"]["kinds"].contains("velocity"));
  EXPECT_EQ(s["actuators"].size(), 3u);
  EXPECT_DOUBLE_EQ(s["rate_hz"].get<double>(), 1000.0);
}

TEST(CliTrajectory, ListsSourcesAndAsksWhichWhenThereAreSeveral) {
  const CliResult list = runCli({"trajectory", project("dlr_8dof.json").string(), "--list"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(parseOut(list)["trajectories"].size(), 3u);
  const CliResult ambiguous = runCli({"trajectory", project("dlr_8dof.json").string()});
  EXPECT_EQ(ambiguous.exit_code, 2);
  EXPECT_THAT(ambiguous.err, HasSubstr("3 trajectories; choose one with --source NAME: heave_sine, roll_chirp"));
  const CliResult unknown = runCli({"trajectory", project("dlr_8dof.json").string(), "--source", "yaw"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no trajectory 'yaw'; its trajectories are: heave_sine, roll_chirp, leg1_step"));
}

TEST(CliTrajectory, ViolationsAreAReportUnlessAskedToFail) {
  const std::vector<std::string> args = {"trajectory", project("dlr_8dof.json").string(), "--source", "roll_chirp"};
  const CliResult report = runCli(args);
  EXPECT_EQ(report.exit_code, 0) << report.err;
  EXPECT_THAT(report.out, HasSubstr("limits     VIOLATED"));
  EXPECT_THAT(report.out, HasSubstr("violation  leg "));
  EXPECT_THAT(report.out, HasSubstr("more reported intervals (--json lists them all)"));
  std::vector<std::string> strict = args;
  strict.push_back("--fail-on-violation");
  EXPECT_EQ(runCli(strict).exit_code, 1);
}

TEST(CliTrajectory, RefusesToWriteOverItsSource) {
  const fs::path dir = scratchDir();
  writeText(dir / "rec.csv", markerCsv());
  const fs::path p = writeProject(dir, json::array({markerSource("rec.csv")}));
  const std::string before = readFile(dir / "rec.csv");
  const CliResult r = runCli({"trajectory", p.string(), "--out", (dir / "rec.csv").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is an input of this run"));
  EXPECT_EQ(readFile(dir / "rec.csv"), before);
}

TEST(CliTrajectory, BadCsvRowNamesTheFileLineAndColumn) {
  const fs::path dir = scratchDir();
  writeText(dir / "rec.csv", markerCsv(17, "1.2.3"));
  const fs::path p = writeProject(dir, json::array({markerSource("rec.csv")}));
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("trajectory 'rec': " + (dir / "rec.csv").string() + ": line 17"));
  EXPECT_THAT(r.err, HasSubstr("A Y"));
  EXPECT_THAT(r.err, HasSubstr("1.2.3"));
  EXPECT_TRUE(r.out.empty());
}

TEST(CliTrajectory, NanInAPoseTraceNamesTheFileAndLine) {
  const fs::path dir = scratchDir();
  writeText(dir / "trace.txt", "t x y z rx ry rz\n0 0 0 0 0 0 0\n0.1 0 0 nan 0 0 0\n0.2 0 0 0 0 0 0\n");
  const fs::path p =
      writeProject(dir, json::array({{{"name", "trace"}, {"type", "pose_trace"}, {"file", "trace.txt"}}}));
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr((dir / "trace.txt").string() + ":3"));
  EXPECT_THAT(r.err, HasSubstr("nan"));
}

TEST(CliTrajectory, NanInASurrogateTraceNamesTheFileAndLine) {
  const fs::path dir = scratchDir();
  writeText(dir / "belt.csv", "time;belt\n0;0,5\n0,5;NaN\n1;0,2\n");
  const fs::path p = writeProject(
      dir, json::array({{{"name", "belt"}, {"type", "surrogate"}, {"file", "belt.csv"}, {"gain", 0.001}}}));
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr((dir / "belt.csv").string() + ":3"));
}

TEST(CliTrajectory, UnknownUnitIsNamedByItsJsonPointer) {
  const fs::path dir = scratchDir();
  writeText(dir / "trace.txt", "0 0 0 0 0 0 0\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n");
  const fs::path p = writeProject(
      dir, json::array({{{"name", "trace"}, {"type", "pose_trace"}, {"file", "trace.txt"}, {"length_unit", "inch"}}}));
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(p.string() + ": /trajectories/0/length_unit: "));
  EXPECT_THAT(r.err, HasSubstr("\"inch\""));
  EXPECT_THAT(r.err, HasSubstr("\"mm\""));
}

TEST(CliTrajectory, TruncatedC3dNamesTheFileAndByteOffset) {
  STEWART_REQUIRE_SHARED_DATA();
  const fs::path dir = scratchDir();
  const std::string whole = readFile(stewart::test::sharedDataDir() / "c3d" / "ezc3d_Qualisys.c3d");
  ASSERT_GT(whole.size(), 100000u);
  writeText(dir / "cut.c3d", whole.substr(0, 100000));  // ends inside the point data
  json source = {{"name", "cut"}, {"type", "markers"}, {"file", "cut.c3d"}, {"markers", {"a", "b", "c"}}};
  const fs::path p = writeProject(dir, json::array({source}));
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("trajectory 'cut': " + (dir / "cut.c3d").string() + ": byte "));
  writeText(dir / "cut.c3d", whole.substr(0, 300));  // inside the header
  const CliResult header = runCli({"trajectory", p.string()});
  EXPECT_EQ(header.exit_code, 2);
  EXPECT_THAT(header.err, HasSubstr((dir / "cut.c3d").string() + ": byte "));
}

TEST(CliTrajectory, ValidateChecksThatSourceFilesExist) {
  const std::string organ = project("organ_breathing.json").string();
  const CliResult optional = runCli({"validate", organ, "--set", "trajectories.1.file=absent.csv"});
  EXPECT_EQ(optional.exit_code, 0) << optional.err;
  EXPECT_THAT(optional.err, HasSubstr("note: " + organ + ": trajectory 'chest_recording': source file "));
  EXPECT_THAT(optional.err, HasSubstr("absent.csv not found; its jobs will be skipped"));
  const CliResult required = runCli(
      {"validate", organ, "--set", "trajectories.1.file=absent.csv", "--set", "trajectories.1.if_missing=error"});
  EXPECT_EQ(required.exit_code, 2);
  EXPECT_THAT(required.err, HasSubstr("error: " + organ + ": trajectory 'chest_recording': source file "));
}

TEST(CliTrajectory, RunWritesFiguresAndAReport) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r =
      runCli({"run", project("dlr_8dof.json").string(), "--out", dir.string(), "--jobs", "heave_sine,leg1_step"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  const json& files = results["jobs"][0]["files"];
  ASSERT_EQ(files.size(), 6u);  // the CSV and five charts
  for (const json& f : files) EXPECT_TRUE(fs::exists(dir / f.get<std::string>())) << f;
  const std::string report = readFile(dir / "report.md");
  EXPECT_THAT(report, HasSubstr("# DLR 8-DOF motion simulator"));
  EXPECT_THAT(report, HasSubstr("## heave_sine (trajectory): ok"));
  EXPECT_THAT(report, HasSubstr("![heave_sine_actuator_velocities.png](heave_sine_actuator_velocities.png)"));
  EXPECT_THAT(report, HasSubstr("| duration_s | 10 | s |"));
  const fs::path bare = scratchDir() / "bare";
  const CliResult no_figures = runCli(
      {"run", project("dlr_8dof.json").string(), "--out", bare.string(), "--jobs", "heave_sine", "--no-figures"});
  ASSERT_EQ(no_figures.exit_code, 0) << no_figures.err;
  EXPECT_FALSE(fs::exists(bare / "heave_sine_actuator_positions.png"));
  EXPECT_TRUE(fs::exists(bare / "report.md"));
}

TEST(CliTrajectory, RunSkipsAnAbsentOptionalRecording) {
  const fs::path dir = scratchDir();
  const CliResult r = runCli({"run", project("organ_breathing.json").string(), "--out", (dir / "out").string(), "--set",
                              "trajectories.1.file=absent.csv", "--jobs", "chest_recording"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("trajectory 'chest_recording' skipped"));
  const json results = json::parse(readFile(dir / "out" / "results.json"));
  EXPECT_EQ(results["status"], "ok");
  EXPECT_EQ(results["jobs"][0]["status"], "skipped");
}

TEST(CliTrajectory, RunStopsAtAMalformedRecordingButKeepsTheResultsSoFar) {
  const fs::path dir = scratchDir();
  writeText(dir / "good.csv", markerCsv());
  writeText(dir / "bad.csv", markerCsv(30, "x"));
  json good = markerSource("good.csv"), bad = markerSource("bad.csv");
  good["name"] = "good";
  bad["name"] = "bad";
  const fs::path p = writeProject(dir, json::array({good, bad}));
  const CliResult r = runCli({"run", p.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.csv: line 30"));
  const json results = json::parse(readFile(dir / "out" / "results.json"));
  ASSERT_EQ(results["jobs"].size(), 2u);
  EXPECT_EQ(results["jobs"][0]["status"], "ok");
  EXPECT_EQ(results["jobs"][1]["status"], "failed");
  EXPECT_THAT(results["jobs"][1]["message"].get<std::string>(), HasSubstr("bad input: trajectory 'bad'"));
  EXPECT_EQ(results["status"], "failed");
  EXPECT_TRUE(fs::exists(dir / "out" / "good_trajectory.csv"));
}

// A 7-column export without a header: amplitude [cm] in column 1, time [ms] in
// column 3, other channels elsewhere; 30 cm of heave at 0.6 Hz, 200 Hz for 5 s.
// `bad_line` (1-based) gets "x" as its time.
std::string sevenColumnBelt(int bad_line = -1) {
  std::string text;
  for (int k = 0; k <= 1000; ++k) {
    const double t_ms = 5.0 * k;
    const double amplitude_cm = 30.0 * std::sin(2.0 * std::numbers::pi * 0.6 * t_ms / 1000.0);
    text += std::to_string(amplitude_cm) + "," + std::to_string(k % 7) + "," +
            (k + 1 == bad_line ? std::string("x") : std::to_string(t_ms)) + ",1,2,3,4\n";
  }
  return text;
}

json sevenColumnSource() {
  return {{"name", "belt"},     {"type", "surrogate"},
          {"file", "belt.csv"}, {"axis", "z"},
          {"time_column", 3},   {"value_column", 1},
          {"value_unit", "cm"}, {"time_unit", "ms"},
          {"header_rows", 0},   {"conditioning", json::array({{{"step", "scale_to_fit"}, {"margin", 0.0}}})}};
}

// Issue 15 part 6: a recording read by its columns and units, scaled until the
// fastest leg of the 8-DOF simulator moves at its 0.6 m/s limit (the stroke alone would keep it whole).
// The example's heave motion limit (0.6 m/s of the platform, which would bind
// first) is raised so that the legs' limit binds.
TEST(CliTrajectory, SevenColumnSurrogateIsReadByItsColumnsAndScaledToTheVelocityLimit) {
  const fs::path dir = scratchDir();
  writeText(dir / "belt.csv", sevenColumnBelt());
  const fs::path p = writeProject(dir, json::array({sevenColumnSource()}), "dlr_8dof.json");
  const fs::path csv = dir / "belt_trajectory.csv";
  const std::string heave_rate = "platform.motion_limits.z.max_velocity=5";
  const CliResult r = runCli({"trajectory", p.string(), "--json", "--out", csv.string(), "--set", heave_rate});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = parseOut(r);
  EXPECT_EQ(s["fit_binding"], "velocity");
  const double scale = s["fit_scale"].get<double>();
  // 0.6 m/s over the 1.13 m/s peak heave times the legs' 0.76 share of it at home.
  EXPECT_GT(scale, 0.65);
  EXPECT_LT(scale, 0.75);
  EXPECT_EQ(s["samples"], 1001);
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 5.0);
  EXPECT_THAT(s["notes"].dump(), HasSubstr("velocity 0.600000 m/s beyond +-0.600000 m/s at t = "));
  EXPECT_THAT(s["notes"].dump(), HasSubstr("(velocity limit)"));
  EXPECT_EQ(s["limits"]["within_limits"], true);

  // The CSV: seconds from the millisecond column, metres from the centimetre column, legs at the limit.
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  const json doc = json::parse(readFile(p));
  const double home_z = doc["platform"]["home"]["position"][2].get<double>();
  double peak_velocity = 0.0;
  for (int k = 0; std::getline(in, line); ++k) {
    std::vector<double> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(std::stod(cell));
    ASSERT_EQ(cells.size(), 7u + 18u) << line;  // t, pose, then q, qd, qdd of 6 legs
    EXPECT_NEAR(cells[0], 0.005 * k, 1e-12);
    EXPECT_NEAR(cells[3], home_z + scale * 0.30 * std::sin(2.0 * std::numbers::pi * 0.6 * 0.005 * k), 1e-6) << k;
    for (int leg = 0; leg < 6; ++leg) peak_velocity = std::max(peak_velocity, std::abs(cells[13 + leg]));
  }
  EXPECT_LE(peak_velocity, 0.6 + 1e-9);
  EXPECT_NEAR(peak_velocity, 0.6, 1e-6);

  // Without rate limits only the stroke counts, and the motion fits as it is.
  const CliResult ik_only = runCli({"trajectory", p.string(), "--json", "--set", "platform.actuators.max_velocity=0",
                                    "--set", "platform.actuators.max_acceleration=0", "--set", heave_rate});
  ASSERT_EQ(ik_only.exit_code, 0) << ik_only.err;
  EXPECT_EQ(parseOut(ik_only)["fit_scale"], 1.0);
  // With the example's heave limit, the platform's 0.6 m/s binds before any leg.
  const json limited = parseOut(runCli({"trajectory", p.string(), "--json"}));
  EXPECT_EQ(limited["fit_binding"], "pose_velocity");
  EXPECT_NEAR(limited["fit_scale"].get<double>() * 0.30 * 2.0 * std::numbers::pi * 0.6, 0.6, 0.01);
}

TEST(CliTrajectory, BadCellOfAChosenColumnNamesTheFileLineAndColumn) {
  const fs::path dir = scratchDir();
  writeText(dir / "belt.csv", sevenColumnBelt(4));
  const fs::path p = writeProject(dir, json::array({sevenColumnSource()}), "dlr_8dof.json");
  const CliResult r = runCli({"trajectory", p.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("trajectory 'belt': " + (dir / "belt.csv").string() +
                               ":4: column 3 (t): not a number: got \"x\", expected a finite decimal number"));
  json source = sevenColumnSource();
  source["value_column"] = 3;
  const CliResult same = runCli({"validate", writeProject(dir, json::array({source}), "dlr_8dof.json").string()});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_THAT(same.err, HasSubstr("/trajectories/0/value_column: is also the time column: got 3"));
}

}  // namespace
