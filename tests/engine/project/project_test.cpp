#include "engine/project/project.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include "engine/kinematics/kinematics.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using test::TempDir;

using ::testing::HasSubstr;
using json = nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path projectsDir() {
  return std::filesystem::path(STEWART_SOURCE_DIR) / "projects";
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kProjectFiles[] = {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"};

// --- Example projects ----------------------------------------------------------

TEST(Project, Rss6ExampleMatchesPaper001TableI) {
  const Project p = loadProject(projectsDir() / "organ_breathing.json");
  const Model& m = p.model;
  EXPECT_EQ(m.family, Family::Rss6);
  EXPECT_TRUE(m.isRotary());
  ASSERT_EQ(m.legCount(), 6);
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = m.legs[i];
    EXPECT_NEAR(leg.base.head<2>().norm(), 0.102, 1e-12) << i;
    EXPECT_NEAR(leg.platform.head<2>().norm(), 0.118, 1e-12) << i;
    EXPECT_NEAR(leg.crank_length, 0.030, 1e-15);
    EXPECT_NEAR(leg.rod_length, 0.110, 1e-15);
    EXPECT_NEAR(leg.crank_u.z(), 0.0, 1e-15);
    EXPECT_NEAR((leg.crank_v - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR((m.legs[2 * j].base - m.legs[2 * j + 1].base).norm(), 0.082, 1e-12);
    EXPECT_NEAR((m.legs[2 * j].platform - m.legs[2 * j + 1].platform).norm(), 0.060, 1e-12);
    // The cranks of a pair point away from each other.
    EXPECT_LT(m.legs[2 * j].crank_u.dot(m.legs[2 * j + 1].crank_u), 0.0);
  }
  EXPECT_NEAR(m.characteristic_length, 0.118, 1e-12);
  EXPECT_NEAR(m.home[kZ], 0.125, 1e-15);
  EXPECT_NEAR(m.actuator_limits[0].max_force, 1.275, 1e-12);
  EXPECT_NEAR(m.actuator_limits[0].max_velocity, 300 * kDeg, 1e-12);
  EXPECT_NEAR(m.joint_limits.lower_cone_max, 40 * kDeg, 1e-12);
  // The servo shaft height is below the home height by r sin(30 deg) plus the rod's rise.
  EXPECT_GT(m.legs[0].base.z(), 0.0);
  EXPECT_LT(m.legs[0].base.z(), 0.125 - 0.015);
}

TEST(Project, Rss6DerivedServoHeightPutsEveryCrankAt30DegAtHome) {
  const Model m = loadProject(projectsDir() / "organ_breathing.json").model;
  VecN q;
  ASSERT_TRUE(actuatorCoordinates(m, m.home, q));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(q[i], 30 * kDeg, 1e-9) << "leg " << i + 1;
  const IkResult ik = inverseKinematics(m, m.home);
  EXPECT_TRUE(ik.withinLimits());
  // Neutral joint axes are the rod directions at home: zero cone angles there.
  VecN lower, upper;
  jointConeAngles(m, m.home, q, lower, upper);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(lower[i], 0.0, 1e-6) << i;
    EXPECT_NEAR(upper[i], 0.0, 1e-6) << i;
  }
}

TEST(Project, HexapodExampleCompilesWithSerialAxes) {
  const Project p = loadProject(projectsDir() / "dlr_8dof.json");
  const Model& m = p.model;
  EXPECT_EQ(m.family, Family::Hexapod);
  ASSERT_EQ(m.legCount(), 6);
  // Leg 1: base at -7.5 deg on 1.8 m, platform at -52.5 deg on 1.2 m.
  EXPECT_NEAR((m.legs[0].base - Vec3(1.8 * std::cos(-7.5 * kDeg), 1.8 * std::sin(-7.5 * kDeg), 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.legs[0].platform - Vec3(1.2 * std::cos(-52.5 * kDeg), 1.2 * std::sin(-52.5 * kDeg), 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR((m.legs[5].platform - Vec3(1.2 * std::cos(292.5 * kDeg), 1.2 * std::sin(292.5 * kDeg), 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR(m.characteristic_length, 1.2, 1e-12);
  VecN q;
  ASSERT_TRUE(actuatorCoordinates(m, m.home, q));
  const double horizontal = (m.legs[0].base - m.legs[0].platform).head<2>().norm();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(q[i], std::hypot(1.5, horizontal), 1e-12);
    EXPECT_NEAR(q[i], 0.5 * (1.62 + 2.32), 0.002);  // mid-stroke
    // The legs lean 40 deg from vertical at home (the project's notes).
    EXPECT_NEAR(std::acos(1.5 / q[i]) / kDeg, 40.4, 0.05);
  }
  ASSERT_EQ(m.serial_axes.size(), 2u);
  EXPECT_NEAR(m.serial_axes[0].max_velocity, 230 * kDeg, 1e-12);
  EXPECT_NEAR(m.serial_axes[0].max_acceleration, 100 * kDeg, 1e-12);
  EXPECT_NEAR(m.serial_axes[1].max_velocity, 130 * kDeg, 1e-12);
  EXPECT_NEAR(m.serial_axes[1].max_acceleration, 130 * kDeg, 1e-12);
  EXPECT_TRUE(m.serial_axes[1].endless);
  // Axis 8 turns about a horizontal axis perpendicular to axis 7's.
  const Eigen::Isometry3d f7 = serialAxisFrame(m, m.home, {0.0, 0.0}, 0);
  const Eigen::Isometry3d f8 = serialAxisFrame(m, m.home, {0.0, 0.0}, 1);
  EXPECT_NEAR(f7.linear().col(2).dot(Vec3::UnitZ()), 1.0, 1e-12);
  EXPECT_NEAR(f8.linear().col(2).dot(Vec3::UnitZ()), 0.0, 1e-12);
  EXPECT_NEAR(m.cabin.mass, 500.0, 0);

  // ik, workspace, three trajectory jobs, a render job, a simulation, then paper 000's worst cases: axes 7 and 8
  // and one job per load case; the simulation on a realistic plant; the motion envelope; last the
  // brake-holding worst cases of axes 7 and 8.
  ASSERT_EQ(p.jobs.size(), 17u);
  EXPECT_EQ(p.jobs[14].kind, "envelope");
  EXPECT_EQ(p.jobs.back().name, "brake_axis8");
  EXPECT_EQ(p.jobs[0].kind, "ik");
  EXPECT_EQ(p.jobs[2].kind, "trajectory");
  ASSERT_EQ(p.load_cases.size(), 4u);
  for (std::size_t k : {7, 8, 9, 10, 11, 12, 15, 16}) EXPECT_EQ(p.jobs[k].kind, "optimize") << p.jobs[k].name;
  EXPECT_EQ(p.jobs[13].kind, "simulate");
  const auto& axis7 = std::get<OptimizeJobSpec>(p.jobs[7].spec);
  EXPECT_EQ(axis7.resolved.kind, WorstCaseObjective::Kind::AxisTorque);
  EXPECT_EQ(axis7.resolved.axis, 0);
  EXPECT_EQ(axis7.options.control_points, 30);  // paper 000: N = 30, 5 s for axis 7, 3 s for axis 8
  EXPECT_EQ(axis7.options.t_end, 5.0);
  const auto& axis8 = std::get<OptimizeJobSpec>(p.jobs[8].spec);
  EXPECT_EQ(axis8.resolved.axis, 1);
  EXPECT_EQ(axis8.options.control_points, 30);
  EXPECT_EQ(axis8.options.t_end, 3.0);
  for (std::size_t k = 0; k < p.load_cases.size(); ++k) {
    const auto& load = std::get<OptimizeJobSpec>(p.jobs[9 + k].spec);
    EXPECT_EQ(p.jobs[9 + k].name, "load_" + p.load_cases[k].name);
    EXPECT_EQ(load.resolved.kind, WorstCaseObjective::Kind::Load);
    EXPECT_EQ(load.resolved.load.name, p.load_cases[k].name);
    EXPECT_FALSE(p.load_cases[k].note.empty()) << p.load_cases[k].name;
  }
  // The turntable bearing's tilting moment: cut and frame axis 7, moment about x.
  EXPECT_EQ(p.load_cases[0].cut_axis, 0);
  EXPECT_EQ(p.load_cases[0].frame, 0);
  EXPECT_EQ(p.load_cases[0].component, 3);
  EXPECT_EQ(p.load_cases[2].cut_axis, 1);
  EXPECT_EQ(p.load_cases[2].component, 0);
  ASSERT_EQ(p.trajectories.size(), 3u);
  const auto& ik = std::get<IkJobSpec>(p.jobs[0].spec);
  ASSERT_EQ(ik.poses.size(), 5u);
  EXPECT_TRUE(ik.times.empty());
  EXPECT_NEAR(ik.poses[2][kRoll], 5 * kDeg, 1e-15);
  EXPECT_TRUE(inverseKinematics(m, ik.poses[1]).withinLimits());
  const IkResult beyond = inverseKinematics(m, ik.poses[4]);
  ASSERT_FALSE(beyond.violations.empty());
  EXPECT_EQ(beyond.violations[0].kind, LimitViolation::Kind::Stroke);
  const auto& ws = std::get<WorkspaceJobSpec>(p.jobs[1].spec);
  EXPECT_EQ(ws.mode, WorkspaceResult::Mode::Position);
  EXPECT_EQ(ws.samples_per_axis, 21);
  EXPECT_FALSE(ws.grid.has_value());
}

TEST(Project, LiftExampleMovesInHeaveRollPitchOnly) {
  const Project p = loadProject(projectsDir() / "stewart_lift.json");
  const Model& m = p.model;
  EXPECT_EQ(m.family, Family::Rss3Lift);
  ASSERT_EQ(m.legCount(), 3);
  EXPECT_EQ(m.free_coordinates, (std::array<bool, 6>{false, false, true, true, true, false}));
  EXPECT_EQ(m.dof(), 3);
  EXPECT_EQ(m.freeCoordinateIndices(), (std::vector<int>{kZ, kRoll, kPitch}));
  ASSERT_TRUE(m.lift_drive.has_value());
  EXPECT_DOUBLE_EQ(m.lift_drive->gear_ratio, 100.0);
  EXPECT_DOUBLE_EQ(m.lift_drive->efficiency, 0.9);
  EXPECT_NEAR(m.lift_drive->motor_max_speed, 3000 * 2 * std::numbers::pi / 60, 1e-12);
  EXPECT_DOUBLE_EQ(m.platform.mass, 30.0);
  EXPECT_DOUBLE_EQ(m.leg_inertia[0].upper_mass, 5.0);
  EXPECT_DOUBLE_EQ(m.leg_inertia[0].lower_mass, 10.0);
  // Pivot 1 lies on x and its arm turns about y (paper 002).
  EXPECT_NEAR((m.legs[0].base - Vec3(0.35, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(std::abs(m.legs[0].crank_u.cross(m.legs[0].crank_v).dot(Vec3::UnitY())), 1.0, 1e-15);
  EXPECT_NEAR((m.legs[1].platform - m.legs[2].platform).norm(), 0.25 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(m.home[kZ], 0.30, 1e-15);
  // Home and the rated 425.5 mm above it are within the arm range.
  EXPECT_TRUE(inverseKinematics(m, m.home).withinLimits());
  EXPECT_TRUE(inverseKinematics(m, makePose(0, 0, 0.30 + 0.4255, 0, 0, 0)).withinLimits());
  EXPECT_TRUE(inverseKinematics(m, makePose(0, 0, 0.55, -0.043633, 0.043633, 0)).withinLimits());
}

TEST(Project, RoundTripIsByteIdentical) {
  for (const char* file : kProjectFiles) {
    SCOPED_TRACE(file);
    const Project p = loadProject(projectsDir() / file);
    const std::string first = serializeProject(p.document);
    ASSERT_FALSE(first.empty());
    EXPECT_EQ(first.back(), '\n');
    const Project again = parseProject(json::parse(first), file, projectsDir());
    EXPECT_EQ(serializeProject(again.document), first);
  }
}

TEST(Project, SaveAtomicallyThenResaveIsByteIdentical) {
  TempDir dir;
  std::ptrdiff_t saved_files = 0;
  for (const char* file : kProjectFiles) {
    SCOPED_TRACE(file);
    const Project p = loadProject(projectsDir() / file);
    const auto target = dir.path() / file;
    saveProjectAtomically(p.document, target);
    const std::string saved = readText(target);
    EXPECT_EQ(saved, serializeProject(p.document));
    const Project reloaded = loadProject(target);
    saveProjectAtomically(reloaded.document, target);
    EXPECT_EQ(readText(target), saved);
    // No temporary file is left behind.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), ++saved_files);
  }
}

TEST(Project, FailedSaveLeavesTheOriginalIntact) {
  TempDir dir;
  const Project p = loadProject(projectsDir() / "stewart_lift.json");
  json changed = p.document;
  changed["name"] = "changed";

  // Nonexistent directory.
  const auto missing = dir.path() / "no_such_dir" / "lift.json";
  EXPECT_THAT(errorOf([&] { saveProjectAtomically(changed, missing); }), HasSubstr(missing.string()));
  EXPECT_FALSE(std::filesystem::exists(missing.parent_path()));

  // A file named like the temporary file of a live process (this one) is left
  // alone: temporary names are unique per write, so the save goes through.
  const auto target = dir.path() / "lift.json";
  saveProjectAtomically(p.document, target);
  const auto lookalike = dir.path() / (".lift.json.stewart-tmp-" + std::to_string(::getpid()) + "-1");
  std::ofstream(lookalike) << "someone else's";
  saveProjectAtomically(changed, target);
  EXPECT_EQ(readText(target), serializeProject(changed));
  EXPECT_EQ(readText(lookalike), "someone else's");

  // The target is a folder: refused before anything is written.
  const auto dir_target = dir.path() / "a_directory";
  std::filesystem::create_directories(dir_target / "inside");
  EXPECT_THAT(errorOf([&] { saveProjectAtomically(changed, dir_target); }), HasSubstr("is a folder"));
  EXPECT_TRUE(std::filesystem::is_directory(dir_target / "inside"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 3) << "lift.json, lookalike, folder";
}

// Issue 14, case 6: saves through a symbolic link replaced the link with a
// file (the real project was never updated), a read-only project was
// overwritten without a word, and killed saves left p.json.tmp-PID forever.
TEST(Project, Issue14Case06_SavesFollowLinksRefuseReadOnlyFilesAndCleanUpAfterCrashes) {
  TempDir dir;
  const Project p = loadProject(projectsDir() / "stewart_lift.json");
  json changed = p.document;
  changed["name"] = "changed";
  namespace fs = std::filesystem;

  // Through a relative symbolic link: the link stays, its target gets the new text.
  fs::create_directories(dir.path() / "real");
  const fs::path real = dir.path() / "real" / "lift.json";
  saveProjectAtomically(p.document, real);
  fs::create_symlink("real/lift.json", dir.path() / "link.json");
  saveProjectAtomically(changed, dir.path() / "link.json");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link.json"));
  EXPECT_EQ(readText(real), serializeProject(changed));

  // The mode of the replaced file is kept.
  fs::permissions(real, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  saveProjectAtomically(p.document, real);
  EXPECT_EQ(fs::status(real).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);

  // A read-only file is refused (even for root: the mode bits count).
  fs::permissions(real, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const std::string before = readText(real);
  const std::string message = errorOf([&] { saveProjectAtomically(changed, real); });
  EXPECT_THAT(message, HasSubstr(real.string()));
  EXPECT_THAT(message, HasSubstr("read-only"));
  EXPECT_EQ(readText(real), before);

  // Temporary files of killed saves (in this and the old naming) go with the
  // next save into their folder; those of a live process stay.
  const long dead = test::deadPid();
  ASSERT_GT(dead, 0);
  const fs::path folder = dir.path() / "crashes";
  fs::create_directories(folder);
  const fs::path old_style = folder / ("p.json.tmp-" + std::to_string(dead));
  const fs::path new_style = folder / (".p.json.stewart-tmp-" + std::to_string(dead) + "-3");
  const fs::path live = folder / (".p.json.stewart-tmp-" + std::to_string(::getppid()) + "-1");
  for (const fs::path& f : {old_style, new_style, live}) std::ofstream(f) << "{";
  saveProjectAtomically(p.document, folder / "p.json");
  EXPECT_FALSE(fs::exists(old_style));
  EXPECT_FALSE(fs::exists(new_style));
  EXPECT_TRUE(fs::exists(live)) << "a live process's temporary file is never removed";
}

TEST(Project, ReadOnlyFileIsReplacedWhenTheCallerSaysSoAndKeepsItsMode) {
  TempDir dir;
  namespace fs = std::filesystem;
  const Project p = loadProject(projectsDir() / "stewart_lift.json");
  json changed = p.document;
  changed["name"] = "changed";
  const fs::path target = dir.path() / "lift.json";
  saveProjectAtomically(p.document, target);
  const fs::perms read_only = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  fs::permissions(target, read_only);
  saveProjectAtomically(changed, target, {.overwrite_read_only = true});
  EXPECT_EQ(readText(target), serializeProject(changed));
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, read_only);
}

// --- Validation ----------------------------------------------------------------

json exampleDocument(const char* file) {
  return readJsonFile(projectsDir() / file);
}

// Explicit-leg form of the 6-RSS example, built from its compiled model.
json explicitRss6Document() {
  json doc = exampleDocument("organ_breathing.json");
  const Model m = parseProject(doc, "x.json", projectsDir()).model;
  json legs = json::array();
  for (const Leg& leg : m.legs) {
    const auto v = [](const Vec3& x) { return json::array({x.x(), x.y(), x.z()}); };
    legs.push_back({{"pivot", v(leg.base)},
                    {"crank_u", v(leg.crank_u)},
                    {"crank_v", v(leg.crank_v)},
                    {"platform", v(leg.platform)},
                    {"crank_length", leg.crank_length},
                    {"rod_length", leg.rod_length},
                    {"branch", leg.crank_branch}});
  }
  doc["platform"]["geometry"] = {{"legs", legs}};
  doc["platform"]["home"] = {{"position", {0.0, 0.0, 0.125}}};
  return doc;
}

TEST(Project, ExplicitRss6LegsReproduceTheGeneratedModel) {
  const Model generated = loadProject(projectsDir() / "organ_breathing.json").model;
  const Model explicit_model = parseProject(explicitRss6Document(), "x.json", projectsDir()).model;
  VecN q;
  ASSERT_TRUE(actuatorCoordinates(explicit_model, explicit_model.home, q));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(q[i], 30 * kDeg, 1e-9);
    EXPECT_NEAR((explicit_model.legs[i].lower_joint_axis - generated.legs[i].lower_joint_axis).norm(), 0, 1e-12);
  }
}

struct MalformedCase {
  const char* description;
  const char* file;  // example the document starts from; nullptr: explicit-leg 6-RSS
  std::function<void(json&)> mutate;
  const char* pointer;  // must appear in the message
  const char* detail;   // must also appear
};

TEST(Project, MalformedDocumentsNameTheField) {
  const std::vector<MalformedCase> cases = {
      {"unknown key", "organ_breathing.json", [](json& d) { d["platform"]["geometry"]["bogus"] = 1; },
       "/platform/geometry/bogus", "unknown key"},
      {"unknown top-level key", "organ_breathing.json", [](json& d) { d["extra"] = true; }, "/extra", "unknown key"},
      {"wrong type", "organ_breathing.json", [](json& d) { d["platform"]["geometry"]["base_radius"] = "0.1"; },
       "/platform/geometry/base_radius", "got \"0.1\", expected a number > 0 (m)"},
      {"out of range", "organ_breathing.json", [](json& d) { d["platform"]["geometry"]["crank_length"] = -0.03; },
       "/platform/geometry/crank_length", "out of range: got -0.03"},
      {"missing required key", "organ_breathing.json", [](json& d) { d["platform"]["geometry"].erase("rod_length"); },
       "/platform/geometry/rod_length", "missing required key"},
      {"duplicate job name", "organ_breathing.json", [](json& d) { d["jobs"][1]["name"] = d["jobs"][0]["name"]; },
       "/jobs/1/name", "duplicate job name"},
      {"bad format_version", "organ_breathing.json", [](json& d) { d["format_version"] = 2; }, "/format_version",
       "got 2, expected 1"},
      {"bad family", "organ_breathing.json", [](json& d) { d["platform"]["family"] = "octopod"; }, "/platform/family",
       "\"hexapod\", \"rss6\", \"rss3_lift\""},
      {"rod too short for the home pose", "organ_breathing.json",
       [](json& d) { d["platform"]["geometry"]["rod_length"] = 0.03; }, "/platform/geometry/rod_length", "too short"},
      {"non-unit crank vector", nullptr,
       [](json& d) {
         d["platform"]["geometry"]["legs"][2]["crank_u"] = {1.0, 1.0, 0.0};
       },
       "/platform/geometry/legs/2/crank_u", "not a unit vector"},
      {"crank vectors not orthogonal", nullptr,
       [](json& d) {
         d["platform"]["geometry"]["legs"][0]["crank_v"] = d["platform"]["geometry"]["legs"][0]["crank_u"];
       },
       "/platform/geometry/legs/0/crank_v", "not orthogonal"},
      {"max below min", "organ_breathing.json", [](json& d) { d["platform"]["actuators"]["max_deg"] = -70.0; },
       "/platform/actuators/max_deg", "must exceed min (-60 deg): got -70.0, expected a number > -60"},
      {"stroke max below min", "dlr_8dof.json", [](json& d) { d["platform"]["actuators"]["max"] = 1.5; },
       "/platform/actuators/max", "must exceed min (1.62 m): got 1.5, expected a number > 1.62"},
      {"home outside the stroke", "dlr_8dof.json", [](json& d) { d["platform"]["home"]["position"][2] = 3.0; },
       "/platform/home", "outside its actuator range"},
      {"per-leg override of the wrong size", "dlr_8dof.json",
       [](json& d) { d["platform"]["actuators"]["per_leg"] = json::array({json::object()}); },
       "/platform/actuators/per_leg", "an array of 6"},
      {"unknown job kind", "organ_breathing.json", [](json& d) { d["jobs"][0]["kind"] = "teleport"; }, "/jobs/0/kind",
       "one of \"envelope\", \"ik\", \"lift_study\", \"optimize\", \"render\", \"simulate\", \"trajectory\", \"tune\", "
       "\"workspace\""},
      {"ik job without poses", "organ_breathing.json", [](json& d) { d["jobs"][0].erase("poses"); }, "/jobs/0/poses",
       "exactly one of"},
      {"pose without position", "dlr_8dof.json", [](json& d) { d["jobs"][0]["poses"][3].erase("position"); },
       "/jobs/0/poses/3/position", "missing required key"},
      {"non-increasing pose times", "organ_breathing.json", [](json& d) { d["jobs"][0]["poses"][2]["t"] = 0.5; },
       "/jobs/0/poses/2/t", "not after the previous pose's time"},
      {"workspace samples out of range", "organ_breathing.json", [](json& d) { d["jobs"][1]["samples_per_axis"] = 1; },
       "/jobs/1/samples_per_axis", "an integer in [2, 1001]"},
      {"lift home off axis", "stewart_lift.json",
       [](json& d) {
         d["platform"]["home"] = {{"position", {0.1, 0, 0.3}}};
       },
       "/platform/home/position", "cannot move in x or y"},
      {"lift without drive", "stewart_lift.json", [](json& d) { d["platform"].erase("drive"); }, "/platform/drive",
       "missing required key"},
      {"lift efficiency above 1", "stewart_lift.json", [](json& d) { d["platform"]["drive"]["efficiency"] = 1.2; },
       "/platform/drive/efficiency", "a number in (0, 1]"},
      {"lift rod cannot reach", "stewart_lift.json", [](json& d) { d["platform"]["geometry"]["rod_length"] = 2.0; },
       "/platform/geometry/rod_length", "cannot reach"},
      {"serial axes on a 6-RSS", "organ_breathing.json", [](json& d) { d["platform"]["serial_axes"] = json::array(); },
       "/platform/serial_axes", "unknown key"},
      {"endless axis with a range", "dlr_8dof.json", [](json& d) { d["platform"]["serial_axes"][0]["min_deg"] = -90; },
       "/platform/serial_axes/0/min_deg", "endless axis has no range"},
      {"unphysical inertia", "dlr_8dof.json",
       [](json& d) {
         d["platform"]["masses"]["platform"]["inertia"] = {1.0, 1.0, 5.0};
       },
       "/platform/masses/platform/inertia", "triangle inequality"},
      {"asymmetric inertia", "dlr_8dof.json",
       [](json& d) {
         d["platform"]["cabin"]["inertia"] = {{300.0, 1.0, 0.0}, {0.0, 350.0, 0.0}, {0.0, 0.0, 250.0}};
       },
       "/platform/cabin/inertia", "not symmetric"},
      {"note must be a string", "dlr_8dof.json", [](json& d) { d["platform"]["geometry"]["note"] = 3; },
       "/platform/geometry/note", "expected a string"},
  };
  for (const MalformedCase& c : cases) {
    SCOPED_TRACE(c.description);
    json doc = c.file ? exampleDocument(c.file) : explicitRss6Document();
    c.mutate(doc);
    const std::string message = errorOf([&] { parseProject(doc, "projects/x.json", projectsDir()); });
    EXPECT_THAT(message, HasSubstr(std::string("projects/x.json: ") + c.pointer));
    EXPECT_THAT(message, HasSubstr(c.detail));
  }
}

TEST(Project, JsonSyntaxErrorNamesLineAndColumn) {
  TempDir dir;
  const auto path = dir.path() / "broken.json";
  {
    std::ofstream out(path);
    out << "{\n  \"format_version\": 1,\n  \"name\": ,\n}\n";
  }
  const std::string e = errorOf([&] { readJsonFile(path); });
  EXPECT_THAT(e, HasSubstr(path.string() + ":3:11: JSON syntax error"));
  EXPECT_THAT(errorOf([&] { readJsonFile(dir.path() / "absent.json"); }), HasSubstr("absent.json: cannot open"));
}

TEST(Project, Issue14Case07_NumbersBeyondADoubleNameFileLineAndColumn) {
  // Before: nlohmann's out_of_range "number overflow" escaped as an internal error naming no file.
  TempDir dir;
  const auto top = dir.write("version.json", "{\"format_version\": 1e400}\n");
  EXPECT_THAT(errorOf([&] { loadProject(top); }), HasSubstr(top.string() + ":1:20: number out of range: got 1e400"));
  std::string text = readText(projectsDir() / "organ_breathing.json");
  const std::string field = "\"crank_length\": 0.030";
  ASSERT_NE(text.find(field), std::string::npos);
  text.replace(text.find(field), field.size(), "\"crank_length\": 1e309");
  const auto organ = dir.write("organ.json", text);
  EXPECT_THAT(errorOf([&] { loadProject(organ); }),
              HasSubstr(organ.string() + ":19:23: number out of range: got 1e309"));
}

TEST(Project, Issue14Case07_DeepNestingIsRefusedBeforeAnythingRecursesOverIt) {
  // Before: 100000 nested arrays parsed, and the "wrong type" message dumped the
  // value recursively: a stack overflow (SIGSEGV) instead of an error.
  TempDir dir;
  const auto deep = dir.write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_THAT(errorOf([&] { loadProject(deep); }),
              HasSubstr(deep.string() + ":1:257: JSON nested too deeply: got more than 256 levels"));
  const auto deep_field = dir.write("deep_field.json", "{\"format_version\": 1, \"name\": " + std::string(100000, '[') +
                                                           std::string(100000, ']') + "}");
  EXPECT_THAT(errorOf([&] { loadProject(deep_field); }),
              HasSubstr(deep_field.string() + ":1:286: JSON nested too deeply"));
}

TEST(Project, DuplicateKeyNamesItsPointer) {
  TempDir dir;
  const auto path = dir.path() / "twice.json";
  {
    std::ofstream out(path);
    out << R"({"format_version": 1, "platform": {"geometry": {"crank_length": 0.03, "crank_length": 0.04}}})";
  }
  const std::string e = errorOf([&] { readJsonFile(path); });
  EXPECT_THAT(e, HasSubstr(path.string() + ": /platform/geometry/crank_length: duplicate key"));
  std::ofstream(path) << R"({"jobs": [{"name": "a"}, {"name": "b", "kind": "ik", "kind": "ik"}]})";
  EXPECT_THAT(errorOf([&] { readJsonFile(path); }), HasSubstr(": /jobs/1/kind: duplicate key"));
}

TEST(Project, ApplyOverrideAcceptsPointerAndDottedPaths) {
  json doc = exampleDocument("organ_breathing.json");
  applyOverride(doc, "/platform/geometry/rod_length=0.12");
  EXPECT_DOUBLE_EQ(doc["platform"]["geometry"]["rod_length"].get<double>(), 0.12);
  applyOverride(doc, "platform.actuators.max_deg=100");
  EXPECT_EQ(doc["platform"]["actuators"]["max_deg"], 100);
  applyOverride(doc, "jobs.0.name=\"renamed\"");
  EXPECT_EQ(doc["jobs"][0]["name"], "renamed");
  applyOverride(doc, "name=My platform");  // not JSON: taken as a string
  EXPECT_EQ(doc["name"], "My platform");
  applyOverride(doc, "jobs.0.poses.0.position=[0, 0, 0.13]");
  EXPECT_EQ(doc["jobs"][0]["poses"][0]["position"], json::parse("[0, 0, 0.13]"));
  const Project p = parseProject(doc, "x.json", projectsDir());
  EXPECT_EQ(p.name, "My platform");
  EXPECT_NEAR(p.model.legs[0].rod_length, 0.12, 1e-15);
  EXPECT_NEAR(p.model.actuator_limits[3].max, 100 * kDeg, 1e-15);
}

TEST(Project, ApplyOverrideRejectsBadPaths) {
  json doc = exampleDocument("organ_breathing.json");
  EXPECT_THAT(errorOf([&] { applyOverride(doc, "platform.nothing.here=1"); }),
              HasSubstr("override \"platform.nothing.here=1\": the parent /platform/nothing does not exist"));
  const std::string jobs = std::to_string(doc["jobs"].size());
  const std::string past_end = "jobs." + jobs + "=x";
  const std::string expected = "\"" + jobs + "\" is not an index of the array /jobs (size " + jobs + ")";
  EXPECT_THAT(errorOf([&] { applyOverride(doc, past_end); }), HasSubstr(expected));
  EXPECT_THAT(errorOf([&] { applyOverride(doc, "name.first=x"); }), HasSubstr("not an object or array"));
  EXPECT_THAT(errorOf([&] { applyOverride(doc, "no_equals_sign"); }), HasSubstr("expected PATH=VALUE"));
  EXPECT_THAT(errorOf([&] { applyOverride(doc, "platform..family=x"); }), HasSubstr("empty path component"));
  // A new key is accepted here and rejected by validation, with its pointer.
  applyOverride(doc, "platform.geometry.radius=1");
  EXPECT_THAT(errorOf([&] { parseProject(doc, "x.json", projectsDir()); }), HasSubstr("/platform/geometry/radius"));
}

TEST(Project, LoadProjectAppliesOverrides) {
  const Project p = loadProject(projectsDir() / "stewart_lift.json", {"platform.masses.payload.mass=40.3"});
  EXPECT_DOUBLE_EQ(p.model.payload.mass, 40.3);
  EXPECT_DOUBLE_EQ(p.document["platform"]["masses"]["payload"]["mass"].get<double>(), 40.3);
  EXPECT_EQ(p.path, projectsDir() / "stewart_lift.json");
}

// --- Jobs ------------------------------------------------------------------------

TEST(Project, IkJobReadsPoseTableRelativeToTheProject) {
  TempDir dir;
  {
    std::ofstream out(dir.path() / "poses.csv");
    out << "# t in s\nt,z_mm,roll_deg\n0,125,0\n0.5,130,2\n";
  }
  json doc = exampleDocument("organ_breathing.json");
  doc["jobs"][0].erase("poses");
  doc["jobs"][0]["poses_file"] = "poses.csv";
  const Project p = parseProject(doc, "x.json", dir.path());
  const auto& ik = std::get<IkJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(ik.source_file, dir.path() / "poses.csv");
  EXPECT_EQ(ik.times, (std::vector<double>{0.0, 0.5}));
  EXPECT_NEAR(ik.poses[1][kZ], 0.130, 1e-15);
  EXPECT_NEAR(ik.poses[1][kRoll], 2 * kDeg, 1e-15);

  doc["jobs"][0]["poses_file"] = "missing.csv";
  const std::string e = errorOf([&] { parseProject(doc, "x.json", dir.path()); });
  EXPECT_THAT(e, HasSubstr("x.json: /jobs/0/poses_file: "));
  EXPECT_THAT(e, HasSubstr("missing.csv"));
}

TEST(Project, WorkspaceJobWithExplicitGrids) {
  json doc = exampleDocument("organ_breathing.json");
  doc["jobs"][1] = {
      {"name", "ws"},
      {"kind", "workspace"},
      {"mode", "position"},
      {"orientation_deg", {0, 0, 10}},
      {"grid", {{"lower", {-0.05, -0.05, 0.1}}, {"upper", {0.05, 0.05, 0.15}}, {"samples", {11, 11, 6}}}}};
  doc["jobs"].push_back({{"name", "orient"},
                         {"kind", "workspace"},
                         {"mode", "orientation"},
                         {"grid", {{"lower_deg", {-20, -20, 0}}, {"upper_deg", {20, 20, 0}}, {"samples", {9, 9, 1}}}}});
  const Project p = parseProject(doc, "x.json", projectsDir());
  const auto& ws = std::get<WorkspaceJobSpec>(p.jobs[1].spec);
  ASSERT_TRUE(ws.grid.has_value());
  EXPECT_NEAR(ws.fixed[2], 10 * kDeg, 1e-15);
  EXPECT_EQ(ws.grid->counts, (std::array<int, 3>{11, 11, 6}));
  EXPECT_DOUBLE_EQ(ws.grid->upper[2], 0.15);
  const auto& orient = std::get<WorkspaceJobSpec>(p.jobs.back().spec);
  EXPECT_EQ(orient.mode, WorkspaceResult::Mode::Orientation);
  EXPECT_NEAR(orient.grid->lower[0], -20 * kDeg, 1e-15);
  EXPECT_NEAR(orient.fixed[2], 0.125, 1e-15);  // defaults to the home position

  doc["jobs"].back()["grid"]["upper_deg"][1] = -30;
  const std::string last = std::to_string(doc["jobs"].size() - 1);
  EXPECT_THAT(errorOf([&] { parseProject(doc, "x.json", projectsDir()); }),
              HasSubstr("/jobs/" + last + "/grid/upper_deg/1: must not be below the lower bound"));
}

}  // namespace
}  // namespace stewart
