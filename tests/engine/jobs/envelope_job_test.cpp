// The "envelope" job: the same envelope as `stewart envelope`, as a CSV,
// flat metrics and a table.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <string>

#include "engine/jobs/run.hpp"
#include "engine/kinematics/envelope.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/jobs/job_test_support.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::jobNamed;
using ::testing::HasSubstr;

TEST(EnvelopeJob, WritesTheEnvelopeOfTheExample) {
  test::TempDir dir;
  const Project p = loadProject(test::exampleProject("dlr_8dof.json"));
  const JobOutcome o = runJob(p, jobNamed(p, "motion_envelope"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  EXPECT_EQ(o.files, std::vector<std::string>{"motion_envelope_envelope.csv"});
  const MotionEnvelope envelope = motionEnvelope(p.model);
  EXPECT_DOUBLE_EQ(o.metrics["yaw_max_rad"].get<double>(), envelope.dofs[5].max);
  EXPECT_DOUBLE_EQ(o.metrics["z_min_m"].get<double>(), envelope.dofs[2].min);
  EXPECT_EQ(o.units["yaw_max_acceleration_rad_per_s2"], "rad/s^2");
  // The example's motion limits end the yaw at 22 deg and cap it at 400 deg/s^2.
  EXPECT_NEAR(o.metrics["yaw_max_acceleration_rad_per_s2"].get<double>() * 180.0 / std::numbers::pi, 400.0, 1e-9);
  ASSERT_EQ(o.tables["envelope"].size(), 6u);
  EXPECT_EQ(o.tables["envelope"][5]["max_limited_by"], "yaw motion limit max");
  EXPECT_EQ(o.tables["envelope"][5]["acceleration_limited_by"], "yaw motion limit");
  EXPECT_THAT(o.message, HasSubstr("yaw -22..22 deg"));
  std::ifstream in(dir.path() / "motion_envelope_envelope.csv");
  std::string header, yaw;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("dof,unit,min,max,min_limited_by,max_limited_by,", 0), 0u);
  for (std::string line; std::getline(in, line);) yaw = line.rfind("yaw,", 0) == 0 ? line : yaw;
  EXPECT_THAT(yaw, HasSubstr(",yaw motion limit min,yaw motion limit max,"));
}

TEST(EnvelopeJob, TheMechanicalEnvelopeSetsTheMotionLimitsAside) {
  test::TempDir dir;
  nlohmann::json doc = test::exampleDocument("dlr_8dof.json");
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "m", "kind": "envelope", "mechanical": true}])");
  const Project p = parseProject(doc, test::exampleProject("dlr_8dof.json").string(),
                                 test::exampleProject("dlr_8dof.json").parent_path());
  const JobOutcome o = runJob(p, jobNamed(p, "m"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  EXPECT_NEAR(o.metrics["yaw_max_acceleration_rad_per_s2"].get<double>() * 180.0 / std::numbers::pi, 443.0, 0.5);
  EXPECT_EQ(o.tables["envelope"][5]["max_limited_by"], "leg 2 stroke max");
  EXPECT_THAT(o.message, HasSubstr("mechanical excursions about home"));
  EXPECT_THAT(o.message, HasSubstr("yaw -24.01..24.01 deg (combined -26.84..26.84)"));
  // The combined excursions (the other coordinates free): further than the single ones.
  EXPECT_NEAR(o.metrics["y_combined_max_m"].get<double>(), 0.7136, 0.00005);
  EXPECT_GT(o.metrics["y_combined_max_m"].get<double>(), o.metrics["y_max_m"].get<double>());
  EXPECT_EQ(o.units["roll_combined_min_rad"], "rad");
  EXPECT_THAT(o.tables["envelope"][1]["combined_max_limited_by"].get<std::string>(), HasSubstr("stroke"));
}

TEST(EnvelopeJob, TakesOnlyTheMechanicalSetting) {
  nlohmann::json doc = test::exampleDocument("dlr_8dof.json");
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "e", "kind": "envelope", "samples": 3}])");
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", test::exampleProject("dlr_8dof.json").parent_path()); }),
              HasSubstr("/jobs/0/samples: unknown key"));
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "e", "kind": "envelope", "mechanical": 1}])");
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", test::exampleProject("dlr_8dof.json").parent_path()); }),
              HasSubstr("/jobs/0/mechanical"));
}

}  // namespace
}  // namespace stewart
