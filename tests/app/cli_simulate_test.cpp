// `stewart simulate`: the text and JSON summaries, the CSV, the exit codes for
// a diverging run and for bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

// The plant: a job's preset by --plant-of, single values on top, the ideal
// plant's figures beside with --compare-ideal; mistakes exit 2 naming the
// option or field.
TEST(CliSimulate, PlantOfAJobComparedWithTheIdealPlant) {
  const CliResult r = runCli({"simulate", project("dlr_8dof.json").string(), "--source", "heave_sine", "--set",
                              "trajectories.0.duration=1", "--plant-of", "heave_sine_on_the_machine", "--delay",
                              "0.002", "--compare-ideal", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_THAT(s["plant"].get<std::string>(), HasSubstr("Coulomb friction 200 N, viscous friction 1000 N s/m"));
  EXPECT_THAT(s["plant"].get<std::string>(), HasSubstr("delay 2 ms"));  // the option over the job's 1 ms
  ASSERT_TRUE(s.contains("ideal_plant"));
  const double real = s["metrics"]["max_rms_error_m"].get<double>();
  const double ideal = s["ideal_plant"]["max_rms_error_m"].get<double>();
  EXPECT_GT(real, 3.0 * ideal);
  const CliResult text = runCli({"simulate", project("dlr_8dof.json").string(), "--source", "heave_sine", "--set",
                                 "trajectories.0.duration=0.5", "--friction", "200,1000", "--compare-ideal"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("  plant      Coulomb friction 200 N, viscous friction 1000 N s/m\n"));
  EXPECT_THAT(text.out, HasSubstr("R^2   ideal plant: RMS error   R^2"));
  EXPECT_THAT(text.out, HasSubstr("  ideal plant worst leg RMS error "));
}

TEST(CliSimulate, PlantMistakesExitTwoNamingWhatIsWrong) {
  const std::string dlr = project("dlr_8dof.json").string();
  const CliResult job = runCli({"simulate", dlr, "--plant-of", "nope"});
  EXPECT_EQ(job.exit_code, 2);
  EXPECT_THAT(job.err, HasSubstr("--plant-of nope: the project has no job of that name (simulate jobs: "
                                 "heave_sine_simulation, heave_sine_on_the_machine)"));
  const CliResult kind = runCli({"simulate", dlr, "--plant-of", "ik_around_home"});
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_THAT(kind.err, HasSubstr("is a \"ik\" job, expected a \"simulate\" job"));
  const CliResult delay = runCli({"simulate", dlr, "--delay", "0.0015"});
  EXPECT_EQ(delay.exit_code, 2);
  EXPECT_THAT(delay.err, HasSubstr("plant.delay is 0.0015 s, expected a whole number of 0.001 s steps"));
  const CliResult both = runCli({"simulate", dlr, "--ideal-plant", "--friction", "1,0"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("--ideal-plant cannot be combined"));
  const CliResult compare = runCli({"simulate", dlr, "--compare-ideal"});
  EXPECT_EQ(compare.exit_code, 2);
  EXPECT_THAT(compare.err, HasSubstr("--compare-ideal needs a plant"));
  const CliResult friction = runCli({"simulate", dlr, "--friction", "1"});
  EXPECT_EQ(friction.exit_code, 2);
  EXPECT_THAT(friction.err, HasSubstr("--friction"));
}

// Paper 001's cascaded scheme from the command line: --plant-of a servo job
// brings its outer loop (the crank sensors serve it), --servo-loop sets one;
// a loop without servos, or crank sensors without a loop, exit 2.
TEST(CliSimulate, ServoLoopOverTheServos) {
  const std::string organ = project("organ_breathing.json").string();
  const std::vector<std::string> short_run = {"simulate",        organ,   "--source",
                                              "breathing_model", "--set", "trajectories.0.duration=0.2"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = short_run;
    args.insert(args.end(), extra.begin(), extra.end());
    return runCli(args);
  };
  const CliResult job = with({"--plant-of", "breathing_on_the_servos", "--json"});
  ASSERT_EQ(job.exit_code, 0) << job.err;
  EXPECT_EQ(json::parse(job.out)["metrics"]["feedback"], "servo_cascade");
  const CliResult set = with({"--servo", "mg995", "--servo-loop", "1,20,0"});
  ASSERT_EQ(set.exit_code, 0) << set.err;
  EXPECT_THAT(set.out, HasSubstr("  feedback   cascaded: a PID on the measured cranks sets the servos' setpoints\n"));
  const CliResult alone = with({"--servo", "mg995", "--json"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(json::parse(alone.out)["metrics"]["feedback"], "hobby_servo");
  const CliResult no_servo = with({"--servo-loop", "1,20,0"});
  EXPECT_EQ(no_servo.exit_code, 2);
  EXPECT_THAT(no_servo.err, HasSubstr("--servo-loop: an outer loop over hobby servos needs servos"));
  const CliResult sensor = with({"--servo", "mg995", "--sensor-resolution", "0.0015"});
  EXPECT_EQ(sensor.exit_code, 2);
  EXPECT_THAT(sensor.err, HasSubstr("without an outer loop (control.servo_loop) the controller measures nothing"));
  const CliResult negative = with({"--servo", "mg995", "--servo-loop", "1,-2,0"});
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_THAT(negative.err, HasSubstr("--servo-loop 1,-2,0: gains must be >= 0"));
}

}  // namespace
}  // namespace stewart::test::cli
