// `stewart simulate`: the text and JSON summaries, the CSV, the exit codes for
// a diverging run and for bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/app/cli_support.hpp"

namespace stewart::test::cli {
namespace {

using ::testing::HasSubstr;

TEST(CliSimulate, PrintsTrackingFiguresAndWritesTheTimeSeries) {
  const fs::path dir = scratchDir();
  const fs::path csv = dir / "heave.csv";
  const CliResult r = runCli({"simulate", project("dlr_8dof.json").string(), "--source", "heave_sine", "--set",
                              "trajectories.0.duration=2", "--out", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("simulation of 'heave_sine' on 'DLR 8-DOF motion simulator'"));
  EXPECT_THAT(r.out, HasSubstr("  status     2 s in steps of 1 ms"));
  EXPECT_THAT(r.out, HasSubstr("  pose       axis    RMS error   max error  unit        R^2"));
  EXPECT_THAT(r.out, HasSubstr("  actuators  #   RMS err [mm] max err [mm] peak effort [N]"));
  EXPECT_THAT(r.out, HasSubstr("  wrote      " + csv.string()));
  const std::string table = readFile(csv);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 201 + 1);  // 100 rows per second over 2 s + header
  EXPECT_EQ(table.rfind("t_s,x_cmd_m,", 0), 0u);
}

TEST(CliSimulate, JsonCarriesTheJobMetricsAndUnits) {
  const CliResult r = runCli({"simulate", project("stewart_lift.json").string(), "--source", "test1_unloaded_up_V3",
                              "--json", "--gains", "20,0,0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["trajectory"], "test1_unloaded_up_V3");
  EXPECT_EQ(s["metrics"]["simulation_status"], "completed");
  EXPECT_GT(s["metrics"]["peak_motor_torque_crank1_N_m"].get<double>(), 0.0);
  EXPECT_EQ(s["units"]["moe_motor_torque_crank1_N2_m2_s"], "N^2 m^2 s");
  EXPECT_TRUE(s["metrics"].contains("r2_z"));
  EXPECT_FALSE(s["metrics"].contains("r2_x"));  // x is held by the lift's guidance
}

TEST(CliSimulate, DivergenceExitsOneAndBadInputTwo) {
  const CliResult diverged =
      runCli({"simulate", project("dlr_8dof.json").string(), "--source", "heave_sine", "--drift-tolerance", "1e-15"});
  EXPECT_EQ(diverged.exit_code, 1) << diverged.err;
  EXPECT_THAT(diverged.out, HasSubstr("diverged"));
  const CliResult unknown = runCli({"simulate", project("dlr_8dof.json").string(), "--source", "nope"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no trajectory 'nope'"));
  const CliResult gains = runCli({"simulate", project("dlr_8dof.json").string(), "--gains", "1,2"});
  EXPECT_EQ(gains.exit_code, 2);
  EXPECT_THAT(gains.err, HasSubstr("--gains"));
  const CliResult overwrite =
      runCli({"simulate", project("dlr_8dof.json").string(), "--out", project("dlr_8dof.json").string()});
  EXPECT_EQ(overwrite.exit_code, 2);
  EXPECT_THAT(overwrite.err, HasSubstr("is an input of this run"));
}

}  // namespace
}  // namespace stewart::test::cli
