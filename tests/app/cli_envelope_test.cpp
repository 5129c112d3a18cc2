// `stewart envelope`: the vendor-style table, its JSON, and bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "tests/app/cli_support.hpp"

namespace stewart::test::cli {
namespace {

using ::testing::HasSubstr;

TEST(CliEnvelope, PrintsTheEnvelopePerDegreeOfFreedom) {
  const CliResult r = runCli({"envelope", project("dlr_8dof.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("motion envelope of 'DLR 8-DOF motion simulator' about home"));
  EXPECT_THAT(r.out, HasSubstr("and the motion limits)"));
  EXPECT_THAT(r.out, HasSubstr("  yaw    deg        -22        22   yaw motion limit min / yaw motion limit max"));
  EXPECT_THAT(r.out, HasSubstr("35 yaw motion limit            400 yaw motion limit\n"));
  EXPECT_THAT(r.out, HasSubstr("379.2 leg 5\n"));  // pitch: the legs bind below the 400 deg/s^2 limit
  EXPECT_THAT(r.out, HasSubstr("Jacobian condition number at home 1.67"));
  const CliResult m = runCli({"envelope", project("dlr_8dof.json").string(), "--mechanical"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_THAT(m.out, HasSubstr("mechanical motion envelope of 'DLR 8-DOF motion simulator'"));
  EXPECT_THAT(m.out, HasSubstr("  yaw    deg     -24.01     24.01   leg 1 stroke max / leg 2 stroke max"));
  EXPECT_THAT(m.out, HasSubstr("443.1 leg 4\n"));
  const CliResult j = runCli({"envelope", project("organ_breathing.json").string(), "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const json s = json::parse(j.out);
  ASSERT_EQ(s["dofs"].size(), 6u);
  EXPECT_EQ(s["dofs"][2]["dof"], "z");
  EXPECT_LT(s["dofs"][2]["min_m"].get<double>(), 0.0);
  EXPECT_GT(s["dofs"][2]["max_m"].get<double>(), 0.0);
  EXPECT_THAT(s["dofs"][2]["max_limited_by"].get<std::string>(), HasSubstr("lower joint cone"));
  EXPECT_GT(s["dofs"][5]["max_acceleration_rad_per_s2"].get<double>(), 0.0);
}

TEST(CliEnvelope, BadInputExitsTwo) {
  const CliResult missing = runCli({"envelope", "/no/such/project.json"});
  EXPECT_EQ(missing.exit_code, 2);
  const CliResult home = runCli({"envelope", project("dlr_8dof.json").string(), "--set", "platform.actuators.max=1.9"});
  EXPECT_EQ(home.exit_code, 2);
  EXPECT_THAT(home.err, HasSubstr("home"));
}

}  // namespace
}  // namespace stewart::test::cli
