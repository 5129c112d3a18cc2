// The "simulate" and "lift_study" job kinds: defaults, gains, payloads and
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

Project withJobs(const std::string& example, const char* jobs) {
  json doc = readJsonFile(test::sourceDir() / "projects" / example);
  doc["jobs"] = json::parse(jobs);
  return parseProject(doc, "p.json", "/base");
}

std::string errorFor(const std::string& example, const char* jobs) {
  return test::errorOf([&] { withJobs(example, jobs); });
}

TEST(SimulateJobParser, DefaultsAndExplicitSettings) {
  const Project p = withJobs("organ_breathing.json", R"([
    {"name": "a", "kind": "simulate", "trajectory": "breathing_model"},
    {"name": "b", "kind": "simulate", "trajectory": "breathing_model", "step": 0.0005, "drift_tolerance": 0.0002,
     "control": {"gains": {"kp": 500, "ki": 0.1, "kd": 50, "derivative_cutoff": 100}, "feedforward": false},
     "payload": {"mass": 0.2, "com": [0, 0, 0.01]}, "metrics_from": 1.5, "csv_rate": 0,
     "reference_r2": [0.69, 0.49, 0.14]}])");
  const auto& a = std::get<SimulateJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(a.trajectory, "breathing_model");
  EXPECT_DOUBLE_EQ(a.options.physics.step_s, 1e-3);
  EXPECT_TRUE(a.options.control.gains.empty());  // defaultGains at run time
  EXPECT_TRUE(a.options.control.feedforward);
  EXPECT_FALSE(a.payload.has_value());
  EXPECT_FALSE(a.reference_r_squared.has_value());
  const auto& b = std::get<SimulateJobSpec>(p.jobs[1].spec);
  EXPECT_DOUBLE_EQ(b.options.physics.step_s, 5e-4);
  EXPECT_DOUBLE_EQ(b.options.loop_drift_tolerance_m, 2e-4);
  ASSERT_EQ(b.options.control.gains.size(), 1u);
  EXPECT_DOUBLE_EQ(b.options.control.gains[0].kp, 500.0);
  EXPECT_DOUBLE_EQ(b.options.control.gains[0].ki, 0.1);
  EXPECT_DOUBLE_EQ(b.options.control.gains[0].kd, 50.0);
  EXPECT_DOUBLE_EQ(b.options.control.gains[0].derivative_cutoff_hz, 100.0);
  EXPECT_FALSE(b.options.control.feedforward);
  ASSERT_TRUE(b.payload.has_value());
  EXPECT_DOUBLE_EQ(b.payload->mass, 0.2);
  EXPECT_DOUBLE_EQ(b.payload->com.z(), 0.01);
  EXPECT_DOUBLE_EQ(b.metrics_from, 1.5);
  EXPECT_DOUBLE_EQ(b.csv_rate_hz, 0.0);
  ASSERT_TRUE(b.reference_r_squared.has_value());
  EXPECT_DOUBLE_EQ((*b.reference_r_squared)[2], 0.14);
}

TEST(SimulateJobParser, PlantSectionSetsWhatTheSimulatedMachineDoesDifferently) {
  const Project p = withJobs("organ_breathing.json", R"([
    {"name": "a", "kind": "simulate", "trajectory": "breathing_model"},
    {"name": "b", "kind": "simulate", "trajectory": "breathing_model", "compare_ideal": false,
     "plant": {"note": "a worn servo", "payload": {"mass": 0.3, "com": [0, 0.01, 0.02]},
               "friction": {"coulomb": 0.02, "viscous": 0.0001}, "backlash": 0.005, "dead_band": 0.01,
               "sensor": {"at": "drive", "resolution": 0.003, "noise": 0.0005, "velocity_filter": 80},
               "delay": 0.002, "seed": 7}}])");
  const auto& a = std::get<SimulateJobSpec>(p.jobs[0].spec);
  EXPECT_TRUE(a.options.plant.ideal());
  EXPECT_TRUE(a.compare_ideal);
  const auto& b = std::get<SimulateJobSpec>(p.jobs[1].spec);
  const Plant& plant = b.options.plant;
  EXPECT_FALSE(b.compare_ideal);
  EXPECT_EQ(plant.note, "a worn servo");
  EXPECT_DOUBLE_EQ(*plant.payload_mass, 0.3);
  EXPECT_DOUBLE_EQ(plant.payload_com->z(), 0.02);
  EXPECT_DOUBLE_EQ(plant.coulomb_friction, 0.02);
  EXPECT_DOUBLE_EQ(plant.viscous_friction, 0.0001);
  EXPECT_DOUBLE_EQ(plant.backlash, 0.005);
  EXPECT_DOUBLE_EQ(plant.dead_band, 0.01);
  EXPECT_EQ(plant.sensor.side, SensorSide::Drive);
  EXPECT_DOUBLE_EQ(plant.sensor.resolution, 0.003);
  EXPECT_DOUBLE_EQ(plant.sensor.noise_rms, 0.0005);
  EXPECT_DOUBLE_EQ(plant.sensor.velocity_filter_hz, 80.0);
  EXPECT_DOUBLE_EQ(plant.delay_s, 0.002);
  EXPECT_EQ(plant.seed, 7u);
}

TEST(SimulateJobParser, PlantDrivesAreCataloguePartsWithSingleValuesChanged) {
  const Project organ = withJobs("organ_breathing.json", R"([{"name": "a", "kind": "simulate",
    "trajectory": "breathing_model", "plant": {"servo": {"model": "mg995", "dead_band_us": 4}}}])");
  const Plant& servos = std::get<SimulateJobSpec>(organ.jobs[0].spec).options.plant;
  ASSERT_TRUE(servos.servo);
  EXPECT_DOUBLE_EQ(servos.servo->dead_band_us, 4.0);
  EXPECT_DOUBLE_EQ(servos.servo->stall_torque_nm, mg995ServoParams().stall_torque_nm);
  const Project dlr = withJobs("dlr_8dof.json", R"([{"name": "a", "kind": "simulate", "trajectory": "heave_sine",
    "plant": {"cylinder": {"model": "rexroth_emc100", "max_current": 40}}}])");
  const Plant& cylinders = std::get<SimulateJobSpec>(dlr.jobs[0].spec).options.plant;
  ASSERT_TRUE(cylinders.cylinder);
  EXPECT_DOUBLE_EQ(cylinders.cylinder->max_current_a, 40.0);
  EXPECT_DOUBLE_EQ(cylinders.cylinder->lead_m, 0.02);
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"cylinder": {"model": "rexroth_emc100"}}}])"),
              HasSubstr("/jobs/0/plant: plant.cylinder: an electric cylinder drives the legs of a hexapod"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"servo": {"model": "sg90"}}}])"),
              HasSubstr("/jobs/0/plant/servo/model: "));
}

// Paper 001's cascaded scheme: an outer loop over the servos, closed on
// crank encoders, which only that loop reads.
TEST(SimulateJobParser, ServoLoopSitsOverServosAndReadsTheCrankSensors) {
  const Project organ = withJobs("organ_breathing.json", R"([{"name": "a", "kind": "simulate",
    "trajectory": "breathing_model", "control": {"servo_loop": {"kp": 1, "ki": 20, "kd": 0.01}},
    "plant": {"servo": {"model": "mg995"}, "sensor": {"resolution": 0.0015}}}])");
  const SimulationOptions& options = std::get<SimulateJobSpec>(organ.jobs[0].spec).options;
  ASSERT_TRUE(options.control.servo_loop);
  EXPECT_DOUBLE_EQ(options.control.servo_loop->ki, 20.0);
  EXPECT_DOUBLE_EQ(options.control.servo_loop->kd, 0.01);
  EXPECT_DOUBLE_EQ(options.plant.sensor.resolution, 0.0015);
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "control": {"servo_loop": {"kp": 1}}}])"),
              HasSubstr("p.json: /jobs/0/control/servo_loop: an outer loop over hobby servos without servos"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"servo": {"model": "mg995"}, "sensor": {"resolution": 0.0015}}}])"),
              HasSubstr("/jobs/0/plant: plant.sensor: a hobby servo closes its own loop on its potentiometer; "
                        "without an outer loop (control.servo_loop)"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "control": {"servo_loop": {"kp": 1, "ki": -2}}, "plant": {"servo": {"model": "mg995"}}}])"),
              HasSubstr("/jobs/0/control/servo_loop/ki: "));
  EXPECT_THAT(errorFor("dlr_8dof.json", R"([{"name": "a", "kind": "simulate", "trajectory": "heave_sine",
    "control": {"servo_loop": {"kp": 1}}}])"),
              HasSubstr("/jobs/0/control/servo_loop: an outer loop over hobby servos, which drive 6-RSS cranks only"));
}

TEST(SimulateJobParser, PlantMistakesNameTheirField) {
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"friction": {"coulomb": -1}}}])"),
              HasSubstr("p.json: /jobs/0/plant/friction/coulomb: "));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"sensor": {"at": "motor"}}}])"),
              HasSubstr("/jobs/0/plant/sensor/at: "));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"delay": 0.0015}}])"),
              HasSubstr("p.json: /jobs/0/plant: plant.delay is 0.0015 s, expected a whole number of 0.001 s steps"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "plant": {"backlash": 0.01, "friction": {"dry": 1}}}])"),
              HasSubstr("/jobs/0/plant/friction/dry: unknown key"));
}

TEST(SimulateJobParser, PerActuatorGainsNeedOnePerActuator) {
  const Project p =
      withJobs("stewart_lift.json", R"([{"name": "a", "kind": "simulate", "trajectory": "test1_unloaded_up_V1",
    "control": {"gains": [{"kp": 1}, {"kp": 2}, {"kp": 3}]}}])");
  const auto& a = std::get<SimulateJobSpec>(p.jobs[0].spec);
  ASSERT_EQ(a.options.control.gains.size(), 3u);
  EXPECT_DOUBLE_EQ(a.options.control.gains[2].kp, 3.0);
  EXPECT_THAT(errorFor("stewart_lift.json", R"([{"name": "a", "kind": "simulate", "trajectory": "test1_unloaded_up_V1",
    "control": {"gains": [{"kp": 1}, {"kp": 2}]}}])"),
              HasSubstr("p.json: /jobs/0/control/gains: "));
  EXPECT_THAT(errorFor("stewart_lift.json", R"([{"name": "a", "kind": "simulate", "trajectory": "test1_unloaded_up_V1",
    "control": {"gains": [{"kp": 1}, {"kp": 2}, {"kp": -3}]}}])"),
              HasSubstr("/jobs/0/control/gains/2/kp: "));
}

TEST(SimulateJobParser, MistakesNameTheirField) {
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "nope"}])"),
              HasSubstr("/jobs/0/trajectory: no trajectory of that name"));
  EXPECT_THAT(errorFor("organ_breathing.json",
                       R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model", "step": 0.1}])"),
              HasSubstr("/jobs/0/step: "));
  EXPECT_THAT(
      errorFor("organ_breathing.json",
               R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model", "control": {"gain": {}}}])"),
      HasSubstr("/jobs/0/control/gain: unknown key"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "control": {"axis_gains": {"kp": 1}}}])"),
              HasSubstr("/jobs/0/control/axis_gains: the platform has no serial axes"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "reference_r2": [0.69, 0.49]}])"),
              HasSubstr("/jobs/0/reference_r2: "));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "reference_r2": [0.69, 0.49, 1.5]}])"),
              HasSubstr("/jobs/0/reference_r2/2: "));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "a", "kind": "simulate", "trajectory": "breathing_model",
    "payload": {"mass": -1}}])"),
              HasSubstr("/jobs/0/payload/mass: "));
}

TEST(LiftStudyJobParser, TakesEveryLiftTestByDefaultAndChecksNames) {
  const Project p = withJobs("stewart_lift.json", R"([{"name": "study", "kind": "lift_study"}])");
  const auto& study = std::get<LiftStudyJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(study.trajectories.size(), 18u);  // 6 tests x 3 speeds, not the heave_and_tilt profile
  EXPECT_DOUBLE_EQ(study.test_payload.mass, 40.3);
  EXPECT_TRUE(study.test_payload.com.isApprox(p.model.payload.com));
  const auto& source = std::get<LiftProfileSourceSpec>(findTrajectory(p, "test5_tilted_up_V2").source);
  EXPECT_EQ(source.paper002_test, 5);
  EXPECT_EQ(source.paper002_speed_index, 2);
  EXPECT_DOUBLE_EQ(source.paper002_speed, 0.10);

  const Project two = withJobs("stewart_lift.json", R"([{"name": "s", "kind": "lift_study",
    "trajectories": ["test1_unloaded_up_V1", "test3_loaded_up_V1"], "test_payload": {"mass": 20}}])");
  EXPECT_EQ(std::get<LiftStudyJobSpec>(two.jobs[0].spec).trajectories.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<LiftStudyJobSpec>(two.jobs[0].spec).test_payload.mass, 20.0);

  EXPECT_THAT(
      errorFor("stewart_lift.json", R"([{"name": "s", "kind": "lift_study", "trajectories": ["heave_and_tilt"]}])"),
      HasSubstr("/jobs/0/trajectories/0: not a lift_test trajectory"));
  EXPECT_THAT(errorFor("stewart_lift.json", R"([{"name": "s", "kind": "lift_study", "trajectories": ["x"]}])"),
              HasSubstr("/jobs/0/trajectories/0: no trajectory of that name"));
  EXPECT_THAT(errorFor("organ_breathing.json", R"([{"name": "s", "kind": "lift_study"}])"),
              HasSubstr("/jobs/0/kind: paper 002's study runs on the 3-RSS lift only"));
}

}  // namespace
}  // namespace stewart
