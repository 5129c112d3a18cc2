// `stewart optimize`: a small worst-case run on the 8-DOF example (axis 8
// alone, N = 10 over 3 s: a few seconds), its files, table and JSON, the
// exit code of an unconverged solve and of bad input, and --help.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "tests/app/cli_support.hpp"

namespace stewart::test::cli {
namespace {

using ::testing::HasSubstr;

// The quick problem of the job tests: only axis 8 moves, 10 control points, 3 s, one start per sign.
std::vector<std::string> quickArgs(const fs::path& out) {
  return {"optimize",    project("dlr_8dof.json").string(),
          "--objective", "axis8",
          "--move",      "axis8",
          "--N",         "10",
          "--t-end",     "3",
          "--starts",    "1",
          "--out",       out.string()};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The whitespace-separated cells of the table row that starts with `label`; empty if none.
std::vector<std::string> tableRow(const std::string& text, const std::string& label) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::vector<std::string> row;
    std::string cell;
    while (cells >> cell) row.push_back(cell);
    if (!row.empty() && row[0] == label) return row;
  }
  return {};
}

std::string firstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(CliOptimize, QuickRunWritesResultsCsvsAndFiguresAndPrintsThePeaks) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r = runCli(quickArgs(dir));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("worst case 'axis8' on 'DLR 8-DOF motion simulator': N = 10, t_end = 3 s, 1 start"));
  EXPECT_THAT(r.err, HasSubstr("optimize 'optimize_axis8' ok"));

  const json results = json::parse(readFile(dir / "results.json"));
  EXPECT_EQ(results["project"], "DLR 8-DOF motion simulator");
  ASSERT_EQ(results["jobs"].size(), 1u);
  const json& job = results["jobs"][0];
  EXPECT_EQ(job["name"], "optimize_axis8");
  EXPECT_EQ(job["kind"], "optimize");
  EXPECT_EQ(job["status"], "ok") << job["message"];
  EXPECT_TRUE(fs::exists(dir / "report.md"));

  // Every listed file exists; the CSVs and the figures are among them.
  std::set<std::string> files;
  for (const json& file : job["files"]) {
    files.insert(file.get<std::string>());
    EXPECT_TRUE(fs::exists(dir / file.get<std::string>())) << file;
  }
  for (const char* name :
       {"optimize_axis8_positive_trajectory.csv", "optimize_axis8_negative_trajectory.csv", "optimize_axis8_runs.csv",
        "optimize_axis8_history.csv", "optimize_axis8_value.png", "optimize_axis8_motion_positive_position.png",
        "optimize_axis8_motion_positive_velocity.png", "optimize_axis8_motion_negative_acceleration.png",
        "optimize_axis8_history.png", "optimize_axis8_starts.png"})
    EXPECT_EQ(files.count(name), 1u) << name;
  EXPECT_EQ(lineCount(dir / "optimize_axis8_runs.csv"), 2u + 1);  // one start per sign + header
  const std::string header = firstLine(dir / "optimize_axis8_positive_trajectory.csv");
  EXPECT_EQ(header.rfind("t_s,leg1_m,", 0), 0u) << header;
  EXPECT_THAT(header, HasSubstr(",axis8_rad_per_s2,axis7_torque_N_m,axis8_torque_N_m,value_N_m"));

  // The table's peaks and static estimate are the metrics of results.json (6 significant digits).
  const json& m = job["metrics"];
  const double static_estimate = m["static_estimate_N_m"].get<double>();
  EXPECT_GT(static_estimate, 0.0);
  for (const std::string sign : {"positive", "negative"}) {
    const std::vector<std::string> row = tableRow(r.out, sign);
    ASSERT_GE(row.size(), 9u) << sign << "\n" << r.out;
    const double peak = m[sign + "_peak_N_m"].get<double>();
    EXPECT_NEAR(std::stod(row[1]), peak, 1e-5 * std::abs(peak)) << sign;
    EXPECT_NEAR(std::stod(row[2]), m[sign + "_peak_time_s"].get<double>(), 1e-3) << sign;
    EXPECT_NEAR(std::stod(row[3]), static_estimate, 1e-5 * static_estimate) << sign;
    EXPECT_EQ(row[5], m[sign + "_ipopt_status"].get<std::string>()) << sign;
    EXPECT_GT(std::stoi(row[6]), 0) << sign << ": iterations";
    EXPECT_GT(std::stoi(row[7]), 0) << sign << ": evaluations";
  }
  // Maximising +torque and -torque give peaks of opposite signs.
  EXPECT_GT(m["positive_peak_N_m"].get<double>(), 0.0);
  EXPECT_LT(m["negative_peak_N_m"].get<double>(), 0.0);
}

TEST(CliOptimize, JsonPrintsTheJobEntryOfResultsJson) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r = runCli(with(quickArgs(dir), {"--sign", "positive", "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json printed = parseOut(r);
  const json results = json::parse(readFile(dir / "results.json"));
  ASSERT_EQ(results["jobs"].size(), 1u);
  EXPECT_EQ(printed, results["jobs"][0]);
  EXPECT_EQ(printed["name"], "optimize_axis8");
  EXPECT_TRUE(printed["metrics"].contains("positive_peak_N_m"));
  EXPECT_FALSE(printed["metrics"].contains("negative_peak_N_m"));  // --sign positive
  EXPECT_EQ(printed["units"]["positive_peak_N_m"], "N m");
}

TEST(CliOptimize, UnconvergedSolveExits1AndStillWritesTheResults) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r = runCli(with(quickArgs(dir), {"--sign", "positive", "--max-iterations", "1"}));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("status    failed"));
  const json results = json::parse(readFile(dir / "results.json"));
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ(results["jobs"][0]["status"], "failed");
  EXPECT_TRUE(fs::exists(dir / "optimize_axis8_runs.csv"));
}

TEST(CliOptimize, BadInputExits2AndNamesTheFlagAndValue) {
  const fs::path dir = scratchDir();
  const fs::path out = dir / "o";
  const std::string dlr = project("dlr_8dof.json").string();
  const struct {
    std::vector<std::string> args;
    std::vector<std::string> expected;
  } cases[] = {
      {{"--objective", "axis9"}, {"--objective", "axis9"}},
      {{"--objective", "load:nope"}, {"--objective", "nope", "turntable_bearing_tilt"}},
      {{"--objective", "axis8", "--N", "5"}, {"--N: got \"5\"", "[7, 200]"}},
      {{"--objective", "axis8", "--t-end", "0"}, {"--t-end: got \"0\"", "(0, 1e+06]"}},
      {{"--objective", "axis8", "--t-end=-2"}, {"--t-end: got \"-2\""}},
      {{"--objective", "axis8", "--starts", "0"}, {"--starts: got \"0\""}},
      {{"--objective", "axis8", "--seed=-1"}, {"--seed: got \"-1\""}},
      {{"--objective", "axis8", "--sign", "sideways"}, {"--sign sideways", "both, positive or negative"}},
      {{"--objective", "axis8", "--move", "hexapod,legs"}, {"--move legs", "hexapod, axis7, axis8"}},
      {{"--objective", "axis8", "--max-iterations", "0"}, {"--max-iterations: got \"0\""}},
      {{"--objective", "axis8", "--N", "ten"}, {"--N", "ten"}},
      {{"--N", "10"}, {"--objective"}},
  };
  for (const auto& c : cases) {
    const CliResult r = runCli(with({"optimize", dlr, "--out", out.string()}, c.args));
    EXPECT_EQ(r.exit_code, 2) << c.args[1] << "\nstdout: " << r.out << "\nstderr: " << r.err;
    for (const std::string& text : c.expected) EXPECT_THAT(r.err, HasSubstr(text)) << c.args[1];
  }
  // A platform without serial axes has no axis to optimise.
  const CliResult organ =
      runCli({"optimize", project("organ_breathing.json").string(), "--objective", "axis7", "--out", out.string()});
  EXPECT_EQ(organ.exit_code, 2) << organ.err;
  EXPECT_THAT(organ.err, HasSubstr("--objective"));
  const CliResult no_out = runCli({"optimize", dlr, "--objective", "axis8"});
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_THAT(no_out.err, HasSubstr("--out"));
  EXPECT_FALSE(fs::exists(out / "results.json")) << "bad input must not write results";
}

// The legs' forces are bounded by default (here by 8 kN actuators, which the
// unbounded worst case exceeds) and not with --ignore-leg-forces.
TEST(CliOptimize, IgnoreLegForcesDropsTheActuatorForceBound) {
  const auto args = [](const fs::path& out) {
    return std::vector<std::string>{"optimize",    project("dlr_8dof.json").string(),
                                    "--objective", "axis8",
                                    "--N",         "10",
                                    "--t-end",     "3",
                                    "--sign",      "positive",
                                    "--set",       "platform.actuators.max_force=8000",
                                    "--json",      "--out",
                                    out.string()};
  };
  const CliResult bounded = runCli(args(scratchDir() / "bounded"));
  ASSERT_EQ(bounded.exit_code, 0) << bounded.err;
  const CliResult ignored = runCli(with(args(scratchDir() / "ignored"), {"--ignore-leg-forces"}));
  ASSERT_EQ(ignored.exit_code, 0) << ignored.err;
  const json b = parseOut(bounded)["metrics"], i = parseOut(ignored)["metrics"];
  EXPECT_LE(std::abs(b["positive_peak_leg_force_N"].get<double>()), 8000.0 * (1 + 1e-6));
  EXPECT_GT(std::abs(i["positive_peak_leg_force_N"].get<double>()), 8000.0 * 1.05);
  EXPECT_GT(i["positive_peak_N_m"].get<double>(), b["positive_peak_N_m"].get<double>());
}

TEST(CliOptimize, HelpListsTheFlagsWithUnitsAndDefaults) {
  const CliResult r = runCli({"optimize", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text :
       {"Usage", "--objective", "axis7|axis8|load:NAME", "--N", "--t-end", "[s]", "--starts", "--seed", "--sign",
        "--move", "--max-iterations", "--ignore-leg-forces", "--out", "--json", "--set", "default 30", "Exit codes"})
    EXPECT_THAT(r.out, HasSubstr(text));
  const CliResult top = runCli({"--help"});
  EXPECT_THAT(top.out, HasSubstr("optimize"));
}

}  // namespace
}  // namespace stewart::test::cli
