// The "optimize" job kind: WorstCaseOptions' defaults, every setting, the
// objective resolved against the model and the project's load cases, and
// every mistake named by its JSON pointer.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr const char* kLoadCases = R"([
  {"name": "turntable_tilt", "cut": "axis7", "component": "mx"},
  {"name": "roll_bearing_axial", "cut": "axis8", "component": "fz"}])";

Project withJobs(const char* jobs, const std::string& example = "dlr_8dof.json") {
  json doc = readJsonFile(test::sourceDir() / "projects" / example);
  if (example == "dlr_8dof.json") doc["load_cases"] = json::parse(kLoadCases);
  doc["jobs"] = json::parse(jobs);
  return parseProject(doc, "p.json", "/base");
}

std::string errorFor(const char* jobs, const std::string& example = "dlr_8dof.json") {
  return test::errorOf([&] { withJobs(jobs, example); });
}

// An optimize job with `extra` keys (a JSON fragment starting with a comma, or empty).
std::string optimizeJob(const std::string& extra, const std::string& objective = "axis7") {
  return R"([{"name": "w", "kind": "optimize", "objective": ")" + objective + "\"" + extra + "}]";
}

TEST(OptimizeJobParser, DefaultsAreWorstCaseOptions) {
  const Project p = withJobs(R"([{"name": "w", "kind": "optimize", "objective": "axis7"}])");
  ASSERT_EQ(p.jobs.size(), 1u);
  EXPECT_EQ(p.jobs[0].kind, "optimize");
  const auto& spec = std::get<OptimizeJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(spec.objective, "axis7");
  EXPECT_EQ(spec.resolved.kind, WorstCaseObjective::Kind::AxisTorque);
  EXPECT_EQ(spec.resolved.axis, 0);
  const WorstCaseOptions defaults;
  const WorstCaseOptions& o = spec.options;
  EXPECT_EQ(o.control_points, defaults.control_points);
  EXPECT_DOUBLE_EQ(o.t_end, defaults.t_end);
  EXPECT_EQ(o.starts, defaults.starts);
  EXPECT_EQ(o.seed, defaults.seed);
  EXPECT_EQ(o.signs, (std::vector<int>{1, -1}));
  EXPECT_TRUE(o.peak_times.empty());
  EXPECT_TRUE(o.move_hexapod);
  EXPECT_TRUE(o.move_axes.empty());
  EXPECT_EQ(o.constraint_samples_per_span, defaults.constraint_samples_per_span);
  EXPECT_EQ(o.max_iterations, defaults.max_iterations);
  EXPECT_DOUBLE_EQ(o.tolerance, defaults.tolerance);
  EXPECT_DOUBLE_EQ(o.max_wall_time_s, defaults.max_wall_time_s);
}

TEST(OptimizeJobParser, EverySetting) {
  const Project p = withJobs(R"([{"name": "worst_case_axis8", "kind": "optimize", "objective": "axis8",
    "control_points": 20, "t_end": 3.0, "starts": 3, "seed": 12345678901234, "signs": "negative",
    "peak_times": [1.5, 2.0], "move": ["axis8", "hexapod"], "constraint_samples_per_span": 6,
    "max_iterations": 250, "tolerance": 1e-6, "max_wall_time_s": 60, "screening_starts": 12,
    "screening_iterations": 20, "workers": 3, "limit_leg_forces": false,
    "leg_drive": {"model": "rexroth_emc100", "lead": 0.025}, "note": "paper 000, axis 8"}])");
  const auto& spec = std::get<OptimizeJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(spec.resolved.axis, 1);
  const WorstCaseOptions& o = spec.options;
  EXPECT_EQ(o.control_points, 20);
  EXPECT_DOUBLE_EQ(o.t_end, 3.0);
  EXPECT_EQ(o.starts, 3);
  EXPECT_EQ(o.seed, 12345678901234u);
  EXPECT_EQ(o.signs, std::vector<int>{-1});
  EXPECT_EQ(o.peak_times, (std::vector<double>{1.5, 2.0}));
  EXPECT_TRUE(o.move_hexapod);
  EXPECT_EQ(o.move_axes, (std::vector<bool>{false, true}));
  EXPECT_EQ(o.constraint_samples_per_span, 6);
  EXPECT_EQ(o.max_iterations, 250);
  EXPECT_DOUBLE_EQ(o.tolerance, 1e-6);
  EXPECT_DOUBLE_EQ(o.max_wall_time_s, 60.0);
  EXPECT_EQ(o.screening_starts, 12);
  EXPECT_EQ(o.screening_iterations, 20);
  EXPECT_EQ(o.workers, 3);
  EXPECT_FALSE(o.limit_leg_forces);
  ASSERT_TRUE(spec.leg_drive.has_value());
  EXPECT_DOUBLE_EQ(spec.leg_drive->lead_m, 0.025);
  EXPECT_DOUBLE_EQ(spec.leg_drive->efficiency, rexrothEmc100Params().efficiency);
}

TEST(OptimizeJobParser, SignsAndMoveSubsets) {
  const Project p = withJobs(R"([
    {"name": "a", "kind": "optimize", "objective": "axis7", "signs": "positive", "move": ["axis7"]},
    {"name": "b", "kind": "optimize", "objective": "axis7", "signs": "both", "move": ["hexapod"]}])");
  const auto& a = std::get<OptimizeJobSpec>(p.jobs[0].spec).options;
  EXPECT_TRUE(a.limit_leg_forces);  // the default: the actuators' force limits hold
  EXPECT_EQ(a.signs, std::vector<int>{1});
  EXPECT_FALSE(a.move_hexapod);
  EXPECT_EQ(a.move_axes, (std::vector<bool>{true, false}));
  const auto& b = std::get<OptimizeJobSpec>(p.jobs[1].spec).options;
  EXPECT_EQ(b.signs, (std::vector<int>{1, -1}));
  EXPECT_TRUE(b.move_hexapod);
  EXPECT_EQ(b.move_axes, (std::vector<bool>{false, false}));
}

TEST(OptimizeJobParser, LoadCaseObjectiveCopiesTheProjectsLoadCase) {
  const Project p = withJobs(R"([{"name": "w", "kind": "optimize", "objective": "load:roll_bearing_axial"}])");
  const auto& spec = std::get<OptimizeJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(spec.objective, "load:roll_bearing_axial");
  EXPECT_EQ(spec.resolved.kind, WorstCaseObjective::Kind::Load);
  EXPECT_EQ(spec.resolved.load.name, "roll_bearing_axial");
  EXPECT_EQ(spec.resolved.load.cut_axis, 1);
  EXPECT_EQ(spec.resolved.load.component, 2);
  EXPECT_EQ(spec.resolved.label(), "load:roll_bearing_axial");
  EXPECT_STREQ(spec.resolved.unit(), "N");
}

TEST(OptimizeJobParser, ObjectiveMistakes) {
  EXPECT_THAT(errorFor(R"([{"name": "w", "kind": "optimize"}])"),
              HasSubstr("p.json: /jobs/0/objective: missing required key, expected a string"));
  EXPECT_THAT(
      errorFor(optimizeJob("", "axis9").c_str()),
      HasSubstr("p.json: /jobs/0/objective: \"axis9\" is not an objective, expected axis7, axis8, or load:NAME"));
  EXPECT_THAT(errorFor(optimizeJob("", "load:nope").c_str()),
              HasSubstr("p.json: /jobs/0/objective: no load case 'nope' in the project (it has: turntable_tilt, "
                        "roll_bearing_axial)"));
  // A platform without serial axes has no axis to optimise.
  EXPECT_THAT(errorFor(optimizeJob("").c_str(), "organ_breathing.json"),
              HasSubstr("p.json: /jobs/0/objective: \"axis7\" is not an objective"));
}

TEST(OptimizeJobParser, SettingMistakesNameTheirField) {
  const auto error = [](const std::string& extra) { return errorFor(optimizeJob(extra).c_str()); };
  EXPECT_THAT(error(R"(, "control_points": 6)"),
              HasSubstr("/jobs/0/control_points: out of range: got 6, expected an integer in [7, 200]"));
  EXPECT_THAT(error(R"(, "control_points": 201)"), HasSubstr("/jobs/0/control_points: out of range"));
  EXPECT_THAT(error(R"(, "t_end": 0)"),
              HasSubstr("/jobs/0/t_end: out of range: got 0, expected a number in (0, 1000000] (s)"));
  EXPECT_THAT(error(R"(, "starts": 0)"),
              HasSubstr("/jobs/0/starts: out of range: got 0, expected an integer in [1, 100]"));
  EXPECT_THAT(error(R"(, "seed": -1)"),
              HasSubstr("/jobs/0/seed: not a non-negative integer: got -1, expected an integer >= 0"));
  EXPECT_THAT(error(R"(, "seed": 1.5)"), HasSubstr("/jobs/0/seed: not a non-negative integer: got 1.5"));
  EXPECT_THAT(error(R"(, "signs": "up")"),
              HasSubstr(R"(/jobs/0/signs: unknown value: got "up", expected one of "both", "positive", "negative")"));
  EXPECT_THAT(error(R"(, "t_end": 3, "peak_times": [3])"),
              HasSubstr("/jobs/0/peak_times/0: out of range: got 3, expected a number in (0, 3) (s)"));
  EXPECT_THAT(error(R"(, "peak_times": [0])"), HasSubstr("/jobs/0/peak_times/0: out of range: got 0"));
  EXPECT_THAT(error(R"(, "starts": 2, "peak_times": [1, 2, 3])"),
              HasSubstr("/jobs/0/peak_times: wrong number of elements (3): got [1,2,3], expected an array of 0 to 2 "
                        "instants in (0, t_end) (s), at most one per start (starts = 2)"));
  EXPECT_THAT(error(R"(, "move": [])"), HasSubstr("/jobs/0/move: wrong number of elements (0)"));
  EXPECT_THAT(error(R"(, "move": ["axis7", "cabin"])"),
              HasSubstr(R"(/jobs/0/move/1: not a motor group of the platform: got "cabin", expected one of )"
                        R"("hexapod", "axis7", "axis8")"));
  EXPECT_THAT(error(R"(, "move": ["axis7", "axis7"])"),
              HasSubstr(R"(/jobs/0/move/1: listed twice (also at /jobs/0/move/0): got "axis7")"));
  EXPECT_THAT(error(R"(, "move": "hexapod")"), HasSubstr("/jobs/0/move: wrong type (string)"));
  EXPECT_THAT(error(R"(, "constraint_samples_per_span": 0)"),
              HasSubstr("/jobs/0/constraint_samples_per_span: out of range: got 0, expected an integer in [1, 50]"));
  EXPECT_THAT(error(R"(, "max_iterations": 0)"), HasSubstr("/jobs/0/max_iterations: out of range"));
  EXPECT_THAT(error(R"(, "tolerance": 0)"), HasSubstr("/jobs/0/tolerance: out of range: got 0, expected a number > 0"));
  EXPECT_THAT(error(R"(, "max_wall_time_s": -1)"),
              HasSubstr("/jobs/0/max_wall_time_s: out of range: got -1, expected a number >= 0 (s)"));
  EXPECT_THAT(error(R"(, "starts": 3, "screening_starts": 2)"),
              HasSubstr("/jobs/0/screening_starts: fewer than the starts solved to the end: got 2, expected 0 (no "
                        "screening) or at least starts (3)"));
  EXPECT_THAT(error(R"(, "screening_iterations": 0)"), HasSubstr("/jobs/0/screening_iterations: out of range"));
  EXPECT_THAT(error(R"(, "workers": -1)"),
              HasSubstr("/jobs/0/workers: out of range: got -1, expected an integer in [0, 256]"));
  EXPECT_THAT(error(R"(, "iterations": 10)"), HasSubstr("/jobs/0/iterations: unknown key \"iterations\""));
  EXPECT_THAT(error(R"(, "leg_drive": {"model": "linear_motor"})"), HasSubstr("/jobs/0/leg_drive/model"));
  EXPECT_THAT(error(R"(, "leg_drive": {"model": "rexroth_emc100", "lead": 0})"),
              HasSubstr("/jobs/0/leg_drive/lead: out of range: got 0"));
}

}  // namespace
}  // namespace stewart
