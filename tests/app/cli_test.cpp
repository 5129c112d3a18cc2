// Runs the built `stewart` binary (STEWART_CLI) and checks its output, files
// and exit codes. Scratch files go under STEWART_TEST_OUTPUT_DIR/cli/<test>.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/app/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace stewart::test::cli;

// The pose of the JSON as x y z roll pitch yaw [m, rad].
std::vector<double> poseOf(const json& pose) {
  return {pose["x_m"], pose["y_m"], pose["z_m"], pose["roll_rad"], pose["pitch_rad"], pose["yaw_rad"]};
}

std::string joinNumbers(const json& array) {
  std::string text;
  for (const auto& v : array) {
    if (!text.empty()) text += ' ';
    text += nlohmann::json(v.get<double>()).dump();
  }
  return text;
}

// Home pose and home actuator values of the 8-DOF example, from `describe`.
struct Home {
  std::vector<double> pose;
  json actuators;
};
Home dlrHome() {
  const CliResult r = runCli({"describe", project("dlr_8dof.json").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json d = parseOut(r);
  return {poseOf(d["home"]), d["home_ik"]["actuators"]};
}

// The jobs of an example project except its "optimize" jobs (paper 000's
// worst cases take minutes; tests/app/cli_optimize_test.cpp runs a small one),
// comma-separated for --jobs.
std::string jobsExceptOptimize(const std::string& file) {
  const json doc = json::parse(readFile(project(file)));
  std::string names;
  for (const json& job : doc["jobs"]) {
    if (job["kind"] == "optimize") continue;
    if (!names.empty()) names += ',';
    names += job["name"].get<std::string>();
  }
  return names;
}

// Writes a copy of the 8-DOF example with one change applied to its JSON.
template <typename Edit>
fs::path modifiedProject(const fs::path& dir, const std::string& name, Edit edit) {
  json doc = json::parse(readFile(project("dlr_8dof.json")));
  edit(doc);
  const fs::path path = dir / name;
  std::ofstream(path) << doc.dump(2);
  return path;
}

TEST(CliValidate, AllExampleProjectsAreValid) {
  const CliResult r = runCli({"validate", project("dlr_8dof.json").string(), project("organ_breathing.json").string(),
                              project("stewart_lift.json").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dlr_8dof.json: hexapod, 6 legs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("organ_breathing.json: rss6, 6 legs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stewart_lift.json: rss3_lift, 3 legs, 19 trajectories, 24 jobs"), std::string::npos) << r.out;
}

TEST(CliValidate, ContinuesAfterABadFileAndExits2) {
  const CliResult r = runCli({"validate", "no_such_project.json", project("stewart_lift.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_project.json"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ok "), std::string::npos) << r.out;
}

TEST(CliDescribe, FamilyAndLegCountMatch) {
  const struct {
    const char* file;
    const char* family;
    int legs;
    int dof;
  } cases[] = {{"dlr_8dof.json", "hexapod", 6, 6},
               {"organ_breathing.json", "rss6", 6, 6},
               {"stewart_lift.json", "rss3_lift", 3, 3}};
  for (const auto& c : cases) {
    const CliResult r = runCli({"describe", project(c.file).string()});
    ASSERT_EQ(r.exit_code, 0) << c.file << ": " << r.err;
    const json d = parseOut(r);
    EXPECT_EQ(d["family"], c.family) << c.file;
    EXPECT_EQ(d["leg_count"], c.legs) << c.file;
    EXPECT_EQ(d["legs"].size(), static_cast<std::size_t>(c.legs)) << c.file;
    EXPECT_EQ(d["dof"], c.dof) << c.file;
    EXPECT_TRUE(d["home_ik"]["within_limits"].get<bool>()) << c.file;
    EXPECT_GT(d["home_jacobian"]["condition_number"].get<double>(), 1.0 - 1e-12) << c.file;
  }
}

TEST(CliDescribe, RotaryLegsReportCrankGeometryInRadAndDeg) {
  const CliResult r = runCli({"describe", project("organ_breathing.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json leg = parseOut(r)["legs"][0];
  EXPECT_NEAR(leg["crank_length_m"].get<double>(), 0.030, 1e-12);
  EXPECT_NEAR(leg["rod_length_m"].get<double>(), 0.110, 1e-12);
  // Paper 001, Table I: crank angle 30 deg at home.
  EXPECT_NEAR(leg["home_crank_angle_deg"].get<double>(), 30.0, 1e-6);
  EXPECT_NEAR(leg["home_crank_angle_rad"].get<double>(), std::numbers::pi / 6, 1e-8);
}

TEST(CliIk, HomePoseIsWithinLimits) {
  const Home home = dlrHome();
  const CliResult r = runCli({"ik", project("dlr_8dof.json").string(), "--pose", joinNumbers(json(home.pose))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = parseOut(r);
  ASSERT_EQ(d["results"].size(), 1u);
  const json& pose = d["results"][0];
  EXPECT_TRUE(pose["within_limits"].get<bool>());
  EXPECT_TRUE(pose["reachable"].get<bool>());
  EXPECT_EQ(pose["actuators"].size(), 6u);
  EXPECT_EQ(pose["unit"], "m");
  EXPECT_TRUE(pose["violations"].empty());
}

TEST(CliIk, PoseBeyondTheStrokeReportsAStrokeViolation) {
  // 1.7 m above home: every leg is far longer than the 2.32 m maximum.
  const CliResult r = runCli({"ik", project("dlr_8dof.json").string(), "--pose", "0 0 3.2 0 0 0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json pose = parseOut(r)["results"][0];
  EXPECT_FALSE(pose["within_limits"].get<bool>());
  ASSERT_FALSE(pose["violations"].empty());
  const json& v = pose["violations"][0];
  EXPECT_EQ(v["kind"], "stroke");
  EXPECT_GE(v["leg"].get<int>(), 1);
  EXPECT_LE(v["leg"].get<int>(), 6);
  EXPECT_GT(v["value"].get<double>(), v["limit"].get<double>());
}

TEST(CliIk, DegreesAndCommasAreAccepted) {
  const CliResult rad = runCli({"ik", project("dlr_8dof.json").string(), "--pose", "0 0 2 0.0872664625997165 0 0"});
  const CliResult deg = runCli({"ik", project("dlr_8dof.json").string(), "--pose", "0,0,2,5,0,0", "--degrees"});
  ASSERT_EQ(rad.exit_code, 0) << rad.err;
  ASSERT_EQ(deg.exit_code, 0) << deg.err;
  const json a = parseOut(rad)["results"][0]["actuators"], b = parseOut(deg)["results"][0]["actuators"];
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i].get<double>(), b[i].get<double>(), 1e-12);
}

TEST(CliFk, HomeLegLengthsGiveTheHomePose) {
  const Home home = dlrHome();
  const CliResult r = runCli({"fk", project("dlr_8dof.json").string(), "--actuators", joinNumbers(home.actuators)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = parseOut(r);
  EXPECT_EQ(d["status"], "converged");
  const std::vector<double> pose = poseOf(d["pose"]);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(pose[c], home.pose[c], 1e-9) << "coordinate " << c;
  EXPECT_LT(d["residual_m"].get<double>(), 1e-9);
}

TEST(CliFk, AllAssemblyModesIncludeHome) {
  const Home home = dlrHome();
  const CliResult r =
      runCli({"fk", project("dlr_8dof.json").string(), "--actuators", joinNumbers(home.actuators), "--all"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = parseOut(r);
  ASSERT_GE(d["count"].get<int>(), 1);
  EXPECT_EQ(d["assembly_modes"].size(), d["count"].get<std::size_t>());
  bool found_home = false;
  for (const json& mode : d["assembly_modes"]) {
    const std::vector<double> pose = poseOf(mode["pose"]);
    double distance = 0.0;
    for (int c = 0; c < 6; ++c) distance = std::max(distance, std::abs(pose[c] - home.pose[c]));
    if (distance < 1e-6) found_home = found_home || mode["within_limits"].get<bool>();
  }
  EXPECT_TRUE(found_home) << r.out;
}

TEST(CliFk, UnreachableLegLengthsExit1) {
  // Legs of 0.1 m cannot span the 2 m between base and platform joint circles.
  const CliResult r = runCli({"fk", project("dlr_8dof.json").string(), "--actuators", "0.1 0.1 0.1 0.1 0.1 0.1"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_FALSE(parseOut(r)["converged"].get<bool>());
}

TEST(CliWorkspace, SummaryAndCsvAgree) {
  const fs::path dir = scratchDir();
  const fs::path csv = dir / "ws.csv";
  const CliResult r =
      runCli({"workspace", project("organ_breathing.json").string(), "--samples", "11", "--out", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = parseOut(r);
  EXPECT_EQ(d["grid_points"], 11 * 11 * 11);
  const auto reachable = d["reachable_points"].get<std::size_t>();
  EXPECT_GT(reachable, 0u);
  EXPECT_GT(d["volume_m3"].get<double>(), 0.0);
  EXPECT_EQ(d["units"]["volume_m3"], "m^3");
  EXPECT_EQ(lineCount(csv), reachable + 1);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x_m,y_m,z_m");
}

TEST(CliRun, WritesResultsAndCsvFiles) {
  const fs::path dir = scratchDir() / "out";
  // The video job at a small size, to keep the test quick.
  const CliResult r = runCli({"run", project("dlr_8dof.json").string(), "--out", dir.string(), "--set",
                              "jobs.5.size=[320,180]", "--jobs", jobsExceptOptimize("dlr_8dof.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[1/9] ik 'ik_around_home' ok"), std::string::npos) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  EXPECT_EQ(results["project"], "DLR 8-DOF motion simulator");
  EXPECT_EQ(fs::path(results["project_file"].get<std::string>()).filename(), "dlr_8dof.json");
  EXPECT_EQ(results["software"]["name"], "stewart");
  EXPECT_FALSE(results["software"]["version"].get<std::string>().empty());
  EXPECT_EQ(results["started_utc"].get<std::string>().size(), 20u);  // 2024-05-01T12:34:56Z
  EXPECT_TRUE(results["overrides"].is_array());
  // ik, workspace, three trajectories, a video, a simulation on the ideal and one on the realistic plant, the envelope
  ASSERT_EQ(results["jobs"].size(), 9u);
  for (const json& job : results["jobs"]) {
    for (const char* key : {"name", "kind", "status", "message", "wall_time_s", "metrics", "units", "files"})
      EXPECT_TRUE(job.contains(key)) << key;
    EXPECT_EQ(job["status"], "ok") << job["message"];
    // One file each, plus five figures per trajectory job and seven per simulate job.
    const std::size_t figures = job["kind"] == "trajectory" ? 5u : job["kind"] == "simulate" ? 7u : 0u;
    ASSERT_EQ(job["files"].size(), 1u + figures) << job["name"];
    for (const json& file : job["files"]) EXPECT_TRUE(fs::exists(dir / file.get<std::string>())) << file;
  }
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  const json& ik = results["jobs"][0];
  EXPECT_EQ(ik["kind"], "ik");
  EXPECT_EQ(ik["metrics"]["pose_count"], 5);
  // The example's last pose is beyond the stroke on purpose.
  EXPECT_EQ(ik["metrics"]["within_limits_count"], 4);
  EXPECT_EQ(ik["metrics"]["first_violation_pose_index"], 4);
  EXPECT_EQ(lineCount(dir / "ik_around_home_ik.csv"), 5u + 1);
  const json& ws = results["jobs"][1];
  EXPECT_EQ(ws["kind"], "workspace");
  EXPECT_EQ(lineCount(dir / ws["files"][0].get<std::string>()),
            ws["metrics"]["reachable_points"].get<std::size_t>() + 1);
  EXPECT_EQ(ws["units"]["volume_m3"], "m^3");
}

TEST(CliRun, TimedPosesGetVelocityColumnsAndMetrics) {
  const fs::path dir = scratchDir() / "out";
  const CliResult r =
      runCli({"run", project("organ_breathing.json").string(), "--out", dir.string(), "--jobs", "ik_breathing_poses"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  ASSERT_EQ(results["jobs"].size(), 1u);
  const json& m = results["jobs"][0]["metrics"];
  EXPECT_GT(m["max_crank_velocity_rad_per_s"].get<double>(), 0.0);
  EXPECT_TRUE(m.contains("worst_velocity_limit_ratio"));
  std::ifstream in(dir / "ik_breathing_poses_ik.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,x_m,", 0), 0u) << header;
  EXPECT_NE(header.find("q1_rad"), std::string::npos);
  EXPECT_NE(header.find("qd6_rad_per_s"), std::string::npos);
  EXPECT_NE(header.find("qdd1_rad_per_s2"), std::string::npos);
}

TEST(CliRun, SeveralProjectsGetOneFolderEachAndAnIndex) {
  const fs::path dir = scratchDir() / "out";
  const std::string jobs = jobsExceptOptimize("dlr_8dof.json") + "," + jobsExceptOptimize("stewart_lift.json");
  const CliResult r = runCli({"run", project("dlr_8dof.json").string(), project("stewart_lift.json").string(), "--out",
                              dir.string(), "--jobs", jobs});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json index = json::parse(readFile(dir / "results.json"));
  ASSERT_EQ(index["projects"].size(), 2u);
  EXPECT_EQ(index["projects"][1]["folder"], "stewart_lift");
  const json lift = json::parse(readFile(dir / "stewart_lift" / "results.json"));
  EXPECT_EQ(lift["project"], "Stewart lift (3-RSS)");
  EXPECT_TRUE(fs::exists(dir / "dlr_8dof" / "results.json"));
}

TEST(CliRun, OverrideChangesAResultButNotTheProjectFile) {
  const fs::path dir = scratchDir();
  const std::string before = readFile(project("dlr_8dof.json"));
  // With 2.6 m of maximum stroke and the heave envelope raised to +0.6 m, the
  // last pose (0.5 m above home, legs at 2.57 m) is within limits too.
  const CliResult r =
      runCli({"run", project("dlr_8dof.json").string(), "--out", dir.string(), "--set", "platform.actuators.max=2.6",
              "--set", "platform.motion_limits.z.max=0.6", "--jobs", "ik_around_home"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  EXPECT_EQ(results["overrides"], json::array({"platform.actuators.max=2.6", "platform.motion_limits.z.max=0.6"}));
  EXPECT_EQ(results["jobs"][0]["metrics"]["within_limits_count"], 5);
  EXPECT_EQ(readFile(project("dlr_8dof.json")), before);
}

TEST(CliRun, EmptyWorkspaceFailsTheJobAndExits1) {
  const fs::path dir = scratchDir();
  const std::string before = readFile(project("dlr_8dof.json"));
  const CliResult r = runCli({"run", project("dlr_8dof.json").string(), "--out", dir.string(), "--set",
                              "/jobs/1/orientation_deg=[80,0,0]", "--jobs", "position_workspace"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("failed"), std::string::npos) << r.err;
  const json results = json::parse(readFile(dir / "results.json"));
  EXPECT_EQ(results["jobs"][0]["status"], "failed");
  EXPECT_EQ(results["status"], "failed");
  EXPECT_EQ(readFile(project("dlr_8dof.json")), before);
}

// Each bad input exits 2 and names what is wrong on stderr.
struct BadInputCase {
  std::string label;
  std::vector<std::string> args;
  std::vector<std::string> expected_in_stderr;
};

TEST(CliBadInput, Exits2AndNamesTheField) {
  const fs::path dir = scratchDir();
  const fs::path unknown_key =
      modifiedProject(dir, "unknown_key.json", [](json& d) { d["platform"]["bogus_key"] = 1; });
  const fs::path wrong_type =
      modifiedProject(dir, "wrong_type.json", [](json& d) { d["platform"]["actuators"]["max"] = "long"; });
  const fs::path out_of_range =
      modifiedProject(dir, "out_of_range.json", [](json& d) { d["platform"]["geometry"]["base_radius"] = -1.2; });
  const std::string dlr = project("dlr_8dof.json").string();
  const std::vector<BadInputCase> cases = {
      {"unknown key", {"validate", unknown_key.string()}, {"unknown_key.json", "/platform/bogus_key"}},
      {"wrong type", {"describe", wrong_type.string()}, {"wrong_type.json", "/platform/actuators/max", "\"long\""}},
      {"out of range",
       {"ik", out_of_range.string(), "--pose", "0 0 2 0 0 0"},
       {"/platform/geometry/base_radius", "-1.2"}},
      {"missing file", {"describe", (dir / "missing.json").string()}, {"missing.json"}},
      {"five pose numbers", {"ik", dlr, "--pose", "0 0 2 0 0"}, {"--pose", "5"}},
      {"not a number", {"ik", dlr, "--pose", "0 0 two 0 0 0"}, {"--pose", "two"}},
      {"wrong actuator count", {"fk", dlr, "--actuators", "2 2 2"}, {"--actuators", "3"}},
      {"bad override path",
       {"describe", dlr, "--set", "platform.nothere.x=1"},
       {"platform.nothere.x", "/platform/nothere"}},
      {"override on run", {"run", dlr, "--out", (dir / "o").string(), "--set", "nope.x=1"}, {"nope.x"}},
      {"unknown job",
       {"run", dlr, "--out", (dir / "o").string(), "--jobs", "ik_around_home,nojob"},
       {"nojob", "ik_around_home", "position_workspace"}},
      {"unknown option", {"ik", dlr, "--bogus"}, {"--bogus"}},
      {"no subcommand", {}, {"subcommand"}},
      {"bad mode", {"workspace", dlr, "--mode", "sideways"}, {"sideways"}},
  };
  for (const BadInputCase& c : cases) {
    const CliResult r = runCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.label << "\nstdout: " << r.out << "\nstderr: " << r.err;
    for (const std::string& text : c.expected_in_stderr)
      EXPECT_NE(r.err.find(text), std::string::npos) << c.label << ": stderr lacks '" << text << "': " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "results.json")) << "a run with bad input must not write results";
}

TEST(CliHelp, EverySubcommandPrintsUsageAndExits0) {
  for (const char* sub : {"validate", "describe", "ik", "fk", "workspace", "run"}) {
    const CliResult r = runCli({sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  }
  const CliResult top = runCli({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* sub : {"validate", "describe", "ik", "fk", "workspace", "run"})
    EXPECT_NE(top.out.find(sub), std::string::npos) << sub;
}

TEST(CliHelp, VersionPrintsTheVersion) {
  const CliResult r = runCli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string(STEWART_VERSION) + "\n");
}

}  // namespace
