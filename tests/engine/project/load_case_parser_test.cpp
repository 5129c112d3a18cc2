// The top-level "load_cases" array: defaults, every field, and every mistake
// named by its JSON pointer with the value and the choices.

#include "engine/project/load_case_parser.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// The example with its load cases replaced; its optimize jobs, which name the
// example's own load cases, are left out.
Project withLoadCases(const std::string& example, const char* load_cases) {
  json doc = readJsonFile(test::sourceDir() / "projects" / example);
  json jobs = json::array();
  for (const json& job : doc["jobs"])
    if (job["kind"] != "optimize") jobs.push_back(job);
  doc["jobs"] = jobs;
  doc["load_cases"] = json::parse(load_cases);
  return parseProject(doc, "p.json", "/base");
}

std::string errorFor(const char* load_cases, const std::string& example = "dlr_8dof.json") {
  return test::errorOf([&] { withLoadCases(example, load_cases); });
}

TEST(LoadCaseParser, DefaultsAndEveryField) {
  const Project p = withLoadCases("dlr_8dof.json", R"([
    {"name": "turntable_tilt", "cut": "axis7", "component": "mx"},
    {"name": "cabin_bolts", "cut": "axis8", "frame": "platform", "point": [0.1, -0.2, 1.5], "component": "fz",
     "note": "bolt circle of the roll bearing"}])");
  ASSERT_EQ(p.load_cases.size(), 2u);
  const LoadCase& a = p.load_cases[0];
  EXPECT_EQ(a.name, "turntable_tilt");
  EXPECT_EQ(a.cut_axis, 0);
  EXPECT_EQ(a.frame, 0);  // the cut's own axis
  EXPECT_EQ(a.point, Vec3::Zero());
  EXPECT_EQ(a.component, 3);
  EXPECT_EQ(a.note, "");
  const LoadCase& b = p.load_cases[1];
  EXPECT_EQ(b.cut_axis, 1);
  EXPECT_EQ(b.frame, -1);
  EXPECT_EQ(b.point, Vec3(0.1, -0.2, 1.5));
  EXPECT_EQ(b.component, 2);
  EXPECT_EQ(b.note, "bolt circle of the roll bearing");
}

TEST(LoadCaseParser, FrameDefaultsToTheCutAxisAndMayBeAnother) {
  const Project p = withLoadCases("dlr_8dof.json", R"([
    {"name": "a", "cut": "axis8", "component": "my"},
    {"name": "b", "cut": "axis7", "frame": "axis8", "component": "fy"}])");
  EXPECT_EQ(p.load_cases[0].frame, 1);
  EXPECT_EQ(p.load_cases[1].cut_axis, 0);
  EXPECT_EQ(p.load_cases[1].frame, 1);
}

TEST(LoadCaseParser, AbsentOrEmptyMeansNone) {
  EXPECT_TRUE(withLoadCases("dlr_8dof.json", "[]").load_cases.empty());
  json doc = readJsonFile(test::sourceDir() / "projects" / "organ_breathing.json");
  ASSERT_FALSE(doc.contains("load_cases"));
  EXPECT_TRUE(parseProject(doc, "p.json", "/b").load_cases.empty());
  // An empty array is harmless on a platform without serial axes.
  EXPECT_TRUE(withLoadCases("organ_breathing.json", "[]").load_cases.empty());
}

TEST(LoadCaseParser, MistakesNameTheirPointerValueAndChoices) {
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "mq"}])"),
              HasSubstr(R"(p.json: /load_cases/0/component: unknown value: got "mq", expected one of "fx", "fy", )"
                        R"("fz", "mx", "my", "mz")"));
  EXPECT_THAT(
      errorFor(
          R"([{"name": "a", "cut": "axis7", "component": "fx"}, {"name": "b", "cut": "axis9", "component": "fx"}])"),
      HasSubstr(R"(p.json: /load_cases/1/cut: "axis9" is not a serial axis of the model, expected one of "axis7", )"
                R"("axis8")"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "frame": "cabin", "component": "fx"}])"),
              HasSubstr(R"(p.json: /load_cases/0/frame: "cabin" is not a frame of the model, expected one of )"
                        R"("platform", "axis7", "axis8")"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "platform", "component": "fx"}])"),
              HasSubstr("/load_cases/0/cut: \"platform\" is not a serial axis"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "component": "fx"}])"),
              HasSubstr("/load_cases/0/cut: missing required key, expected a string"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7"}])"),
              HasSubstr("/load_cases/0/component: missing required key"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "fx", "point": [0, 0]}])"),
              HasSubstr("/load_cases/0/point: wrong type or size: got [0,0], expected an array of 3 numbers (m)"));
  EXPECT_THAT(errorFor(R"([{"name": "", "cut": "axis7", "component": "fx"}])"),
              HasSubstr("/load_cases/0/name: empty: got \"\", expected a non-empty load case name"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "fx"}, {"name": "a", "cut": "axis8",
                           "component": "fy"}])"),
              HasSubstr("/load_cases/1/name: duplicate load case name (also at /load_cases/0)"));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "fx", "points": [0, 0, 0]}])"),
              HasSubstr("/load_cases/0/points: unknown key \"points\""));
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "fx", "note": 3}])"),
              HasSubstr("/load_cases/0/note: wrong type (number): got 3, expected a string"));
  EXPECT_THAT(errorFor(R"({"name": "a"})"), HasSubstr("p.json: /load_cases: wrong type (object)"));
}

TEST(LoadCaseParser, ParsesAgainstAModelDirectly) {
  const Model model =
      parseProject(readJsonFile(test::sourceDir() / "projects" / "dlr_8dof.json"), "p.json", "/b").model;
  const project_detail::Location at{"lc.json", "/cases"};
  const std::vector<LoadCase> cases = project_detail::parseLoadCases(
      json::parse(R"([{"name": "flange", "cut": "axis8", "frame": "axis7", "point": [0, 0, 1.2], "component": "mz"}])"),
      at, model);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].cut_axis, 1);
  EXPECT_EQ(cases[0].frame, 0);
  EXPECT_EQ(cases[0].component, 5);
  EXPECT_THAT(describeLoadCase(cases[0]), HasSubstr("moment z"));
  EXPECT_THAT(test::errorOf([&] {
                project_detail::parseLoadCases(json::parse(R"([{"name": "x", "cut": "axis7",
      "component": "torque"}])"),
                                               at, model);
              }),
              HasSubstr("lc.json: /cases/0/component: unknown value: got \"torque\""));
}

TEST(LoadCaseParser, PlatformWithoutSerialAxesHasNoLoadCases) {
  EXPECT_THAT(errorFor(R"([{"name": "a", "cut": "axis7", "component": "fx"}])", "organ_breathing.json"),
              HasSubstr("p.json: /load_cases: the platform has no serial axes"));
}

}  // namespace
}  // namespace stewart
