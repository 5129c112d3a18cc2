// The "simulate", "lift_study" and "tune" job kinds through runJob: files,
// metrics, paper 001's R^2 comparison on generated and recorded breathing,
// paper 002's table layout, divergence as a failed job, and the tuning table.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>

#include "engine/jobs/run.hpp"
#include "engine/jobs/simulation_report.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/jobs/job_test_support.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::jobNamed;

using ::testing::HasSubstr;

using test::exampleDocument;

std::vector<std::string> csvLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The organ project with its breathing shortened to `seconds`.
Project organWithBreathing(double seconds) {
  nlohmann::json doc = exampleDocument("organ_breathing.json");
  doc["trajectories"][0]["duration"] = seconds;
  return parseProject(doc, test::sourceDir() / "projects" / "organ_breathing.json", test::sourceDir() / "projects");
}

TEST(SimulateJob, BreathingStudyBeatsThePaperReferenceAndWritesItsFiles) {
  test::TempDir dir;
  const Project p = organWithBreathing(20.0);
  const JobOutcome o = runJob(p, jobNamed(p, "breathing_study"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  ASSERT_GE(o.files.size(), 1u);
  EXPECT_EQ(o.files[0], "breathing_study_simulation.csv");
  // Tracking error, efforts, power, pose position and orientation, and paper
  // 001's figures 19-22: joint angles and joint rates against their targets.
  ASSERT_EQ(o.figures.size(), 7u);
  EXPECT_EQ(o.figures[5].file, "breathing_study_joint_positions.png");
  EXPECT_EQ(o.figures[6].file, "breathing_study_joint_rates.png");
  EXPECT_EQ(o.figures[5].chart.series.size(), 12u);  // commanded and actual for each crank
  EXPECT_EQ(o.figures[6].chart.y_unit, "deg/s");
  const nlohmann::json& m = o.metrics;
  EXPECT_EQ(m["simulation_status"], "completed");
  EXPECT_NEAR(m["stop_time_s"].get<double>(), 20.0, 1e-9);
  // The generated breathing moves in x, y and z (the chest recording's
  // principal direction). On the job's realistic plant (an unknown phantom,
  // friction, backlash, a 12-bit encoder, 1 ms delay) the paper's gains
  // track it to about half a millimetre in z, R^2 still far above Patel et
  // al.'s; the ideal plant beside it, the controller's own model, to
  // nanometres.
  for (const char* axis : {"x", "y", "z"}) {
    SCOPED_TRACE(axis);
    EXPECT_GT(m[std::string("r2_") + axis].get<double>(), 0.95);
    EXPECT_LT(m[std::string("r2_") + axis].get<double>(), 0.9999);
    EXPECT_GT(m[std::string("ideal_plant_r2_") + axis].get<double>(), 0.999999);
    EXPECT_EQ(m[std::string("r2_above_reference_") + axis], true);
  }
  EXPECT_EQ(m["reference_r2_z"], 0.14);
  EXPECT_GT(m["rms_error_z_m"].get<double>(), 1e-4);
  EXPECT_LT(m["rms_error_z_m"].get<double>(), 1e-3);
  EXPECT_LT(m["ideal_plant_rms_error_z_m"].get<double>(), 1e-7);
  EXPECT_EQ(o.units["ideal_plant_rms_error_z_m"], "m");
  EXPECT_EQ(m["ideal_plant_simulation_status"], "completed");
  EXPECT_THAT(m["plant"].get<std::string>(), HasSubstr("payload 0.1 kg (model 0 kg)"));
  EXPECT_THAT(o.message, HasSubstr("; ideal plant: 20 s in steps of 1 ms"));
  EXPECT_LT(m["max_loop_drift_m"].get<double>(), 1e-4);
  EXPECT_GT(m["peak_effort_N_m"].get<double>(), 0.0);
  EXPECT_LE(m["peak_effort_N_m"].get<double>(), 1.275 + 1e-9);  // MG-995 stall torque
  EXPECT_EQ(o.units["peak_effort_crank1_N_m"], "N m");
  EXPECT_THAT(o.message, HasSubstr("(reference x 0.69 y 0.49 z 0.14)"));

  const std::vector<std::string> lines = csvLines(dir.path() / "breathing_study_simulation.csv");
  ASSERT_EQ(lines.size(), 2001u + 1u);  // 100 rows per second over 20 s, plus the header
  EXPECT_EQ(lines[0].rfind("t_s,x_cmd_m,y_cmd_m,z_cmd_m,roll_cmd_rad,pitch_cmd_rad,yaw_cmd_rad,x_m,", 0), 0u);
  EXPECT_THAT(lines[0], HasSubstr(",q1_cmd_rad,q1_rad,q1_rate_cmd_rad_per_s,q1_rate_rad_per_s,feedforward1_N_m,"
                                  "effort1_N_m,motor_speed1_rad_per_s,motor_torque1_N_m,power1_W,saturated1,"));
  EXPECT_EQ(lines[0].substr(lines[0].size() - 13), ",loop_drift_m");
  EXPECT_EQ(lines[1].rfind("0,", 0), 0u);
  EXPECT_EQ(lines.back().rfind("20,", 0), 0u);
}

TEST(SimulateJob, ChestRecordingIsTrackedAsWellAsTheGeneratedMotion) {
  STEWART_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  const Project p = loadProject(test::sourceDir() / "projects" / "organ_breathing.json");
  const JobOutcome o = runJob(p, jobNamed(p, "chest_recording_study"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  // The recording moves in every axis; each R^2 beats the reference, on
  // the realistic plant and (far more so) on the ideal one.
  for (const char* axis : {"x", "y", "z"}) {
    SCOPED_TRACE(axis);
    EXPECT_GT(o.metrics[std::string("r2_") + axis].get<double>(), 0.95);
    EXPECT_GT(o.metrics[std::string("ideal_plant_r2_") + axis].get<double>(), 0.999999);
    EXPECT_EQ(o.metrics[std::string("r2_above_reference_") + axis], true);
  }
  EXPECT_LT(o.metrics["rms_error_z_m"].get<double>(), 1e-3);
  EXPECT_LT(o.metrics["ideal_plant_rms_error_z_m"].get<double>(), 1e-7);
}

// The README's figures for `stewart run projects/organ_breathing.json --jobs
// breathing_study,chest_recording_study` (section "Dynamics, simulation and
// control"), to their printed precision: on the realistic plant the
// generated breathing is tracked to 0.46 mm RMS in z (R^2 0.985), the chest
// recording to 0.41 mm (R^2 0.989), the worst crank 1.2 deg; on the ideal
// plant to 1.7 nm and 1.0 nm, R^2 = 1.000 in every axis.
TEST(SimulateJob, Issue14Case12_OrganStudiesMatchTheReadmeFigures) {
  STEWART_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  const Project p = loadProject(test::sourceDir() / "projects" / "organ_breathing.json");
  const JobOutcome breathing = runJob(p, jobNamed(p, "breathing_study"), dir.path());
  ASSERT_EQ(breathing.status, "ok") << breathing.message;
  const nlohmann::json& b = breathing.metrics;
  EXPECT_NEAR(b["rms_error_z_m"].get<double>(), 0.46e-3, 0.005e-3) << b.dump();
  EXPECT_NEAR(b["r2_z"].get<double>(), 0.985, 0.0005);
  EXPECT_NEAR(b["max_rms_error_rad"].get<double>() * 180.0 / std::numbers::pi, 1.2, 0.05);
  EXPECT_NEAR(b["ideal_plant_rms_error_z_m"].get<double>(), 1.7e-9, 0.05e-9);
  const JobOutcome chest = runJob(p, jobNamed(p, "chest_recording_study"), dir.path());
  ASSERT_EQ(chest.status, "ok") << chest.message;
  const nlohmann::json& c = chest.metrics;
  EXPECT_NEAR(c["rms_error_z_m"].get<double>(), 0.41e-3, 0.005e-3) << c.dump();
  EXPECT_NEAR(c["r2_z"].get<double>(), 0.989, 0.0005);
  EXPECT_NEAR(c["ideal_plant_rms_error_z_m"].get<double>(), 1.0e-9, 0.05e-9);
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_GE(b[std::string("ideal_plant_r2_") + axis].get<double>(), 0.9995);
    EXPECT_GE(c[std::string("ideal_plant_r2_") + axis].get<double>(), 0.9995);
  }
}

// The README's figures for paper 001's hardware (`stewart simulate
// projects/organ_breathing.json --source breathing_model --set
// trajectories.0.duration=20 --plant-of breathing_on_the_servos`, and the
// servos alone with `--servo-loop 0,0,0`): the cascade tracks z to 42 um
// RMS, the worst crank to 0.13 deg; the servos alone 402 um and 1.05 deg.
TEST(SimulateJob, ServoCascadeOnPaper001sHardwareMatchesTheReadmeFigures) {
  test::TempDir dir;
  const Project p = organWithBreathing(20.0);
  const JobOutcome cascade = runJob(p, jobNamed(p, "breathing_on_the_servos"), dir.path());
  ASSERT_EQ(cascade.status, "ok") << cascade.message;
  const nlohmann::json& c = cascade.metrics;
  EXPECT_EQ(c["feedback"], "servo_cascade");
  EXPECT_FALSE(c.contains("ideal_plant_rms_error_z_m"));
  EXPECT_NEAR(c["rms_error_z_m"].get<double>(), 42e-6, 0.5e-6) << c.dump();
  EXPECT_NEAR(c["max_rms_error_rad"].get<double>() * 180.0 / std::numbers::pi, 0.13, 0.005);
  nlohmann::json doc = exampleDocument("organ_breathing.json");
  doc["trajectories"][0]["duration"] = 20.0;
  for (nlohmann::json& job : doc["jobs"])
    if (job["name"] == "breathing_on_the_servos")
      job["control"]["servo_loop"] = {{"kp", 0.0}, {"ki", 0.0}, {"kd", 0.0}};
  const Project alone_project =
      parseProject(doc, test::sourceDir() / "projects" / "organ_breathing.json", test::sourceDir() / "projects");
  const JobOutcome alone = runJob(alone_project, jobNamed(alone_project, "breathing_on_the_servos"), dir.path());
  ASSERT_EQ(alone.status, "ok") << alone.message;
  EXPECT_NEAR(alone.metrics["rms_error_z_m"].get<double>(), 402e-6, 0.5e-6) << alone.metrics.dump();
  EXPECT_NEAR(alone.metrics["max_rms_error_rad"].get<double>() * 180.0 / std::numbers::pi, 1.05, 0.005);
}

// The README's plant table for the hexapod and the lift (`stewart run
// projects/dlr_8dof.json --jobs heave_sine_on_the_machine`, `stewart run
// projects/stewart_lift.json --jobs heave_and_tilt_simulation`): realistic
// plant z 75 um and 4.1 mm RMS, the ideal plant beside 10 um and 2.0 um.
TEST(SimulateJob, RealisticPlantsOfTheHexapodAndTheLiftMatchTheReadmeTable) {
  test::TempDir dir;
  const Project dlr = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  const JobOutcome hexapod = runJob(dlr, jobNamed(dlr, "heave_sine_on_the_machine"), dir.path());
  ASSERT_EQ(hexapod.status, "ok") << hexapod.message;
  EXPECT_NEAR(hexapod.metrics["rms_error_z_m"].get<double>(), 75e-6, 0.5e-6);
  EXPECT_NEAR(hexapod.metrics["ideal_plant_rms_error_z_m"].get<double>(), 10e-6, 0.5e-6);
  EXPECT_LT(hexapod.metrics["max_saturated_fraction"].get<double>(), 0.01);  // the default gains do not limit-cycle
  const Project lift = loadProject(test::sourceDir() / "projects" / "stewart_lift.json");
  const JobOutcome rig = runJob(lift, jobNamed(lift, "heave_and_tilt_simulation"), dir.path());
  ASSERT_EQ(rig.status, "ok") << rig.message;
  EXPECT_NEAR(rig.metrics["rms_error_z_m"].get<double>(), 4.1e-3, 0.05e-3);
  EXPECT_NEAR(rig.metrics["ideal_plant_rms_error_z_m"].get<double>(), 2.0e-6, 0.05e-6);
}

TEST(SimulateJob, DivergenceFailsTheJobWithTheTime) {
  test::TempDir dir;
  nlohmann::json doc = exampleDocument("dlr_8dof.json");
  doc["jobs"] = nlohmann::json::parse(
      R"([{"name": "tight", "kind": "simulate", "trajectory": "heave_sine", "drift_tolerance": 1e-15}])");
  const Project p = parseProject(doc, "p.json", test::sourceDir() / "projects");
  const JobOutcome o = runJob(p, p.jobs[0], dir.path());
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.metrics["simulation_status"], "diverged");
  EXPECT_THAT(o.message, HasSubstr("diverged"));
  EXPECT_THAT(o.message, HasSubstr("t = "));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "tight_simulation.csv"));  // what ran is kept
}

TEST(LiftStudyJob, LaysOutTheIndicesLikeThePaperTables) {
  test::TempDir dir;
  nlohmann::json doc = exampleDocument("stewart_lift.json");
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "study", "kind": "lift_study",
      "trajectories": ["test1_unloaded_up_V1", "test1_unloaded_up_V3", "test3_loaded_up_V1", "test4_loaded_down_V1"]}])");
  const Project p = parseProject(doc, "p.json", test::sourceDir() / "projects");
  const JobOutcome o = runJob(p, p.jobs[0], dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  ASSERT_TRUE(o.tables.is_array());
  ASSERT_EQ(o.tables.size(), 3u);  // tests 1, 3 and 4 -> Tables 2, 4 and 5
  const nlohmann::json& t2 = o.tables[0];
  EXPECT_EQ(t2["table"], 2);
  EXPECT_EQ(t2["loaded"], false);
  EXPECT_EQ(t2["columns"], nlohmann::json({"V1", "V2", "V3"}));
  EXPECT_EQ(t2["rows"][0]["index"], "ISE");
  EXPECT_EQ(t2["rows"][1]["unit"], "N^2 m^2 s");
  EXPECT_TRUE(t2["rows"][1]["values"][1].is_null());  // V2 was not run
  const double moe_unloaded = t2["rows"][1]["values"][0].get<double>();
  const double moe_unloaded_fast = t2["rows"][1]["values"][2].get<double>();
  const double moe_loaded = o.tables[1]["rows"][1]["values"][0].get<double>();
  const double moe_loaded_down = o.tables[2]["rows"][1]["values"][0].get<double>();
  EXPECT_EQ(o.tables[1]["loaded"], true);
  // Paper 002's trends: the load raises the torque index; lowering needs less
  // than lifting; the faster run is shorter, so its torque index is smaller.
  EXPECT_GT(moe_loaded, 1.5 * moe_unloaded);
  EXPECT_LT(moe_loaded_down, moe_loaded);
  EXPECT_LT(moe_unloaded_fast, moe_unloaded);
  EXPECT_GT(t2["rows"][2]["values"][2].get<double>(),
            t2["rows"][2]["values"][0].get<double>());  // power rises with speed
  EXPECT_EQ(o.metrics["runs"], 4);
  EXPECT_DOUBLE_EQ(o.metrics["table2_V1_moe_torque_N2_m2_s"].get<double>(), moe_unloaded);

  const std::vector<std::string> lines = csvLines(dir.path() / "study_tables.csv");
  ASSERT_EQ(lines.size(), 1u + 3u * 3u);
  EXPECT_EQ(lines[0], "table,test,index,quantity,unit,V1,V2,V3");
  EXPECT_EQ(lines[2].rfind("2,1,MOE,motor torque,N^2 m^2 s,", 0), 0u);
  EXPECT_EQ(std::count(lines[2].begin(), lines[2].end(), ','), 7);
  EXPECT_THAT(lines[2], HasSubstr(",,"));  // the empty V2 cell
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "study_test3_loaded_up_V1.csv"));
  EXPECT_EQ(o.figures.size(), 9u);  // speed, torque and power for each of the three tests
}

// The README's figure for the lift's `paper002_study`: the load raises the
// torque index 2.67 times at V1 and 2.57 times at V3 (the loaded lift, test 3,
// against the unloaded one, test 1).
TEST(LiftStudyJob, Issue14Case12_TheLoadRaisesTheTorqueIndexAsTheReadmeSays) {
  test::TempDir dir;
  const Project p = loadProject(test::sourceDir() / "projects" / "stewart_lift.json");
  const JobOutcome o = runJob(p, jobNamed(p, "paper002_study"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  const auto ratio = [&](const std::string& speed) {
    return o.metrics["table4_" + speed + "_moe_torque_N2_m2_s"].get<double>() /
           o.metrics["table2_" + speed + "_moe_torque_N2_m2_s"].get<double>();
  };
  EXPECT_NEAR(ratio("V1"), 2.67, 0.005);
  EXPECT_NEAR(ratio("V3"), 2.57, 0.005);
}

TEST(TuneJob, ComparesTheStartingGainsWithTunedOnes) {
  test::TempDir dir;
  nlohmann::json doc = exampleDocument("organ_breathing.json");
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "tune", "kind": "tune", "trajectory": "breathing_model",
      "control": {"gains": {"kp": 500, "ki": 0.1, "kd": 50}}, "window": 1.0, "max_evaluations": 4,
      "compare": [{"name": "soft", "kp": 100, "ki": 0, "kd": 20}]}])");
  const Project p = parseProject(doc, "p.json", test::sourceDir() / "projects");
  const JobOutcome o = runJob(p, p.jobs[0], dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  ASSERT_TRUE(o.tables.is_array());
  std::vector<std::string> names;
  for (const nlohmann::json& row : o.tables) names.push_back(row["name"].get<std::string>());
  EXPECT_EQ(names.front(), "initial");
  EXPECT_EQ(names[1], "soft");
  EXPECT_EQ(names.back(), "optimised");
  EXPECT_EQ(o.tables[0]["kp"], 500.0);
  EXPECT_EQ(o.metrics["optimisation_evaluations"], 4);
  EXPECT_LE(o.metrics["optimisation_best_cost"].get<double>(), o.metrics["optimisation_initial_cost"].get<double>());
  EXPECT_LE(o.tables.back()["trajectory_ise"].get<double>(), o.tables[0]["trajectory_ise"].get<double>() * 1.001);
  const std::vector<std::string> lines = csvLines(dir.path() / "tune_gains.csv");
  ASSERT_EQ(lines.size(), 1u + o.tables.size());
  EXPECT_EQ(lines[0].rfind("name,kp,ki,kd,step_rise_time_s,", 0), 0u);
  EXPECT_EQ(lines[1].rfind("initial,500,0.1,50,", 0), 0u);
  EXPECT_GE(o.figures.size(), 3u);  // step response, frequency response, optimisation history
}

// The delivered motion against the project's motion limits: a hand-made run
// whose platform heaves 0.1 m at 1.5 Hz for 2 s (0.94 m/s and 8.9 m/s^2 at
// most) against the example's 0.6 m/s and 6 m/s^2 in z.
TEST(SimulationReport, TheDeliveredMotionIsCheckedAgainstTheMotionLimits) {
  const Model model = loadProject(test::exampleProject("dlr_8dof.json")).model;
  const auto metricsOf = [&](double amplitude) {
    SimulationResult run;
    for (int k = 0; k <= 2000; ++k) {
      run.time.push_back(k * 0.001);
      Pose p = model.home;
      p[kZ] += amplitude * std::sin(2 * std::numbers::pi * 1.5 * k * 0.001);
      run.actual_pose.push_back(p);
    }
    TrackingMetrics m;
    for (auto* v : {&m.position_error, &m.velocity_error, &m.motor_speed_error}) v->resize(6);
    for (auto* v : {&m.peak_effort, &m.peak_motor_torque, &m.peak_power, &m.moe_effort, &m.moe_motor_torque,
                    &m.moe_power, &m.saturated_fraction})
      v->resize(6);
    nlohmann::json metrics, units;
    simulationMetrics(model, run, m, metrics, units);
    return metrics;
  };
  const nlohmann::json fast = metricsOf(0.1);
  // Too fast around each of the 7 zero crossings (0 s, 1/3 s, ..., 2 s) and
  // too hard at each of the 6 extremes in between.
  EXPECT_EQ(fast["motion_limit_intervals"], 13);
  EXPECT_THAT(fast["motion_limit_first_violation"].get<std::string>(), ::testing::HasSubstr("z pose_velocity"));
  const nlohmann::json slow = metricsOf(0.05);  // 0.47 m/s, 4.4 m/s^2
  EXPECT_EQ(slow["motion_limit_intervals"], 0);
  EXPECT_FALSE(slow.contains("motion_limit_first_violation"));
}

}  // namespace
}  // namespace stewart
