#include "engine/simulation/simulate.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>

#include "engine/core/error.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/project/project.hpp"
#include "engine/trajectory/trajectory_build.hpp"
#include "tests/engine/simulation/simulation_test_support.hpp"

namespace stewart {
namespace {

Project exampleProject(const std::string& name) {
  return test::loadExampleProject(name);
}
using test::projectTrajectory;

// A smooth motion in all six coordinates of the hexapod, at rest at t = 0:
// home + a_i (1 - cos w_i t), 1 kHz samples.
PoseTrajectory hexapodSumOfSines(const Model& model, double seconds) {
  const Vec6 amplitude = (Vec6() << 0.03, -0.025, 0.04, 0.03, -0.025, 0.04).finished();  // m, rad (~2 deg)
  const Vec6 omega = (Vec6() << 3.1, 3.7, 4.3, 2.9, 3.3, 4.1).finished();                // rad/s
  PoseTrajectory t;
  for (int k = 0; k <= static_cast<int>(std::lround(seconds * 1000.0)); ++k) {
    const double time = 1e-3 * k;
    Pose p = model.home;
    for (int c = 0; c < 6; ++c) p[c] += amplitude[c] * (1.0 - std::cos(omega[c] * time));
    t.times.push_back(time);
    t.poses.push_back(p);
  }
  return t;
}

struct CrossCheck {
  double worst_fraction = 0.0;  // largest |simulated - inverse dynamics| / peak |inverse dynamics|
  double peak_effort = 0.0;
  double worst_time = 0.0;  // s
  int compared = 0, skipped = 0;
};

// Delivered efforts of the run against inverseDynamicsSeries of the commanded
// samples (second-order differences on the trajectory's own grid: independent
// of the simulator's interpolation) at the recorded times that fall on a
// sample, from `from_s` on.
CrossCheck crossCheck(const Model& model, const PoseTrajectory& commanded, const SimulationResult& run, double from_s) {
  const InverseDynamicsSeries id = inverseDynamicsSeries(model, commanded.times, commanded.poses);
  EXPECT_TRUE(id.invalid_samples.empty());
  CrossCheck c;
  c.peak_effort = id.actuator_efforts.cwiseAbs().maxCoeff();
  std::size_t k = 0;
  for (int row = 0; row < run.samples(); ++row) {
    const double t = run.time[row];
    while (k + 1 < commanded.times.size() && commanded.times[k] < t - 1e-9) ++k;
    if (t < from_s || std::abs(commanded.times[k] - t) > 1e-9) continue;
    // Where the command's acceleration steps (the lift test's trapezoid
    // profile), the effort steps within a sample and the simulator's
    // interpolated acceleration and the centred difference here disagree by
    // up to half the step: such samples (a jump of 1 % of the peak between
    // neighbours) say nothing about the simulation and are skipped.
    if (k > 0 && k + 1 < commanded.times.size() &&
        (id.actuator_efforts.row(k + 1) - id.actuator_efforts.row(k - 1)).cwiseAbs().maxCoeff() >
            0.01 * c.peak_effort) {
      ++c.skipped;
      continue;
    }
    const double diff = (run.effort.row(row) - id.actuator_efforts.row(k)).cwiseAbs().maxCoeff();
    if (diff / c.peak_effort > c.worst_fraction) {
      c.worst_fraction = diff / c.peak_effort;
      c.worst_time = t;
    }
    ++c.compared;
  }
  return c;
}

// RMS over the run after `from_s` of the position (m) and orientation (rad)
// error of the platform.
std::pair<double, double> rmsPoseError(const SimulationResult& run, double from_s) {
  double position = 0.0, orientation = 0.0;
  int n = 0;
  for (int row = 0; row < run.samples(); ++row) {
    if (run.time[row] < from_s) continue;
    const Pose e = run.actual_pose[row] - run.commanded_pose[row];
    position += e.head<3>().squaredNorm();
    Vec3 angles = e.tail<3>();
    for (int c = 0; c < 3; ++c) angles[c] = wrapAngle(angles[c]);
    orientation += angles.squaredNorm();
    ++n;
  }
  return {std::sqrt(position / n), std::sqrt(orientation / n)};
}

void expectComplete(const SimulationResult& run, const PoseTrajectory& commanded) {
  ASSERT_TRUE(run.completed()) << run.message;
  EXPECT_NEAR(run.stop_time_s, commanded.times.back(), 1e-9);
  EXPECT_GT(run.real_time_factor, 0.0);
  EXPECT_EQ(run.samples(), static_cast<int>(run.commanded_pose.size()));
  EXPECT_EQ(run.effort.rows(), run.samples());
}

TEST(Simulate, HexapodHeaveDeliversTheInverseDynamicsEfforts) {
  const Project project = exampleProject("dlr_8dof");
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 2.0);
  const SimulationResult run = simulateTrajectory(project.model, heave);
  expectComplete(run, heave);
  const CrossCheck c = crossCheck(project.model, heave, run, 0.2);
  EXPECT_GT(c.compared, 1700);
  // The issue's criterion: within 2 % of the peak effort.
  EXPECT_LT(c.worst_fraction, 0.02) << "peak " << c.peak_effort << " N";
  const auto [position, orientation] = rmsPoseError(run, 0.2);
  // Tracking of +-150 mm at 0.5 Hz: well below a millimetre and a milliradian.
  EXPECT_LT(position, 1e-3);
  EXPECT_LT(orientation, 1e-3);
  RecordProperty("worst_fraction", std::to_string(c.worst_fraction));
  RecordProperty("rms_position_error_m", std::to_string(position));
  RecordProperty("rms_orientation_error_rad", std::to_string(orientation));
}

TEST(Simulate, HexapodSixAxisSinesDeliverTheInverseDynamicsEfforts) {
  const Project project = exampleProject("dlr_8dof");
  const PoseTrajectory sines = hexapodSumOfSines(project.model, 2.0);
  const SimulationResult run = simulateTrajectory(project.model, sines);
  expectComplete(run, sines);
  const CrossCheck c = crossCheck(project.model, sines, run, 0.2);
  EXPECT_LT(c.worst_fraction, 0.02) << "peak " << c.peak_effort << " N";
  const auto [position, orientation] = rmsPoseError(run, 0.2);
  EXPECT_LT(position, 1e-3);
  EXPECT_LT(orientation, 1e-3);
  // The serial axes are held at 0.
  EXPECT_LT(run.axis_actual.cwiseAbs().maxCoeff(), 1e-3);
  RecordProperty("worst_fraction", std::to_string(c.worst_fraction));
  RecordProperty("rms_position_error_m", std::to_string(position));
  RecordProperty("rms_orientation_error_rad", std::to_string(orientation));
}

TEST(Simulate, OrganBreathingDeliversTheInverseDynamicsEfforts) {
  const Project project = exampleProject("organ_breathing");
  const PoseTrajectory breathing = projectTrajectory(project, "breathing_model", 10.0);
  SimulationOptions options;
  options.record_every = 10;  // 100 Hz samples, 1 kHz steps: records on the samples
  const SimulationResult run = simulateTrajectory(project.model, breathing, options);
  expectComplete(run, breathing);
  const CrossCheck c = crossCheck(project.model, breathing, run, 0.2);
  EXPECT_GT(c.compared, 900);
  EXPECT_LT(c.worst_fraction, 0.02) << "peak " << c.peak_effort << " N m";
  const auto [position, orientation] = rmsPoseError(run, 0.2);
  EXPECT_LT(position, 1e-4);  // breathing is 10 mm peak to peak
  EXPECT_LT(orientation, 1e-3);
  RecordProperty("worst_fraction", std::to_string(c.worst_fraction));
  RecordProperty("rms_position_error_m", std::to_string(position));
  RecordProperty("rms_orientation_error_rad", std::to_string(orientation));
}

TEST(Simulate, LiftTestDeliversTheInverseDynamicsEfforts) {
  const Project project = exampleProject("stewart_lift");
  const PoseTrajectory lift =
      buildTrajectory(project.model, findTrajectory(project, "test1_unloaded_up_V3")).trajectory;
  const SimulationResult run = simulateTrajectory(project.model, lift);
  expectComplete(run, lift);
  const CrossCheck c = crossCheck(project.model, lift, run, 0.2);
  EXPECT_LT(c.worst_fraction, 0.02) << "peak " << c.peak_effort << " N m";
  const auto [position, orientation] = rmsPoseError(run, 0.2);
  EXPECT_LT(position, 1e-3);
  EXPECT_LT(orientation, 1e-3);
  // The trapezoid has 4 acceleration steps per move, each moving the centred
  // difference at up to 3 samples around it: 12 at most.
  EXPECT_LE(c.skipped, 12);
  RecordProperty("worst_fraction", std::to_string(c.worst_fraction));
  RecordProperty("rms_position_error_m", std::to_string(position));
  RecordProperty("rms_orientation_error_rad", std::to_string(orientation));
}

TEST(Simulate, ExcessiveLoopDriftIsReportedAsDivergence) {
  const Project project = exampleProject("dlr_8dof");
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 0.5);
  SimulationOptions options;
  options.loop_drift_tolerance_m = 1e-12;  // far below what any iterative solver closes
  const SimulationResult run = simulateTrajectory(project.model, heave, options);
  EXPECT_EQ(run.status, SimulationStatus::Diverged);
  EXPECT_STREQ(simulationStatusName(run.status), "diverged");
  EXPECT_NE(run.message.find("loop drift"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("t = "), std::string::npos) << run.message;
  EXPECT_LT(run.stop_time_s, 0.5);
  EXPECT_EQ(run.samples(), static_cast<int>(run.actual_pose.size()));
}

TEST(Simulate, AbsurdGainsDivergeWithAStatusNotACrash) {
  const Project project = exampleProject("dlr_8dof");
  Model model = project.model;
  for (ActuatorLimits& l : model.actuator_limits) l.max_force = 0.0;  // nothing saturates
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 1.0);
  SimulationOptions options;
  PidGains absurd;
  absurd.kp = 1e12;
  absurd.kd = 1e10;
  options.control.gains = {absurd};
  // The explicit PID (the stable PD stays stable for any gains): Kd dt is
  // ten million times the legs' inertia.
  options.control.discretisation = FeedbackDiscretisation::Explicit;
  const SimulationResult run = simulateTrajectory(model, heave, options);
  EXPECT_EQ(run.status, SimulationStatus::Diverged) << run.message;
  EXPECT_NE(run.message.find("t = "), std::string::npos) << run.message;
  EXPECT_LT(run.stop_time_s, 1.0);
}

TEST(Simulate, CancellingStopsTheRun) {
  const Project project = exampleProject("dlr_8dof");
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 1.0);
  std::atomic<bool> cancel{false};
  double last_fraction = 0.0;
  int calls = 0;
  const SimulationResult run = simulateTrajectory(
      project.model, heave, {},
      [&](double fraction) {
        last_fraction = fraction;
        ++calls;
        if (fraction >= 0.25) cancel = true;
      },
      &cancel);
  EXPECT_EQ(run.status, SimulationStatus::Cancelled);
  EXPECT_NE(run.message.find("cancelled"), std::string::npos);
  // Progress comes every 1 %: the flag is seen on the step after 25 %.
  EXPECT_NEAR(run.stop_time_s, 0.25, 0.002);
  EXPECT_NEAR(last_fraction, 0.25, 1e-9);
  EXPECT_GE(calls, 26);
}

TEST(Simulate, PassiveLiftFallsUnderGravity) {
  const Project project = exampleProject("stewart_lift");
  PoseTrajectory hold;
  hold.times = {0.0, 0.3};
  hold.poses = {project.model.home, project.model.home};
  SimulationOptions options;
  options.actuated = false;
  const SimulationResult run = simulateTrajectory(project.model, hold, options);
  ASSERT_TRUE(run.completed()) << run.message;
  // Free fall would drop 0.44 m in 0.3 s; the arms' inertia slows it, but a
  // centimetre is a safe floor.
  const double drop = run.actual_pose.front()[kZ] - run.actual_pose.back()[kZ];
  EXPECT_GT(drop, 0.01);
  EXPECT_EQ(run.effort.cwiseAbs().maxCoeff(), 0.0);
}

// The documented default of a leg part's transverse inertia (docs/PROJECT_FORMAT.md)
// must simulate: with zero the 8-DOF example diverged after 2 ms.
TEST(Simulate, Issue14Case09_LegPartsWithTheDefaultInertiaSimulate) {
  const std::filesystem::path file = std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "dlr_8dof.json";
  nlohmann::json doc = readJsonFile(file);
  for (const char* part : {"cylinder", "piston"}) doc["platform"]["masses"][part].erase("inertia");
  const Project project = parseProject(doc, file.string(), file.parent_path());
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 0.5);
  const SimulationResult run = simulateTrajectory(project.model, heave, {});
  EXPECT_TRUE(run.completed()) << run.message;
  EXPECT_LT(run.max_loop_drift_m, 1e-4);
}

// A NaN tolerance made every drift comparison false: the guard was off.
TEST(Simulate, Issue14Case09_NanOrHugeDriftToleranceIsRefused) {
  const Project project = exampleProject("dlr_8dof");
  const PoseTrajectory heave = projectTrajectory(project, "heave_sine", 0.1);
  for (const double tolerance : {std::nan(""), 1e300, 0.0}) {
    SimulationOptions options;
    options.loop_drift_tolerance_m = tolerance;
    EXPECT_THROW(simulateTrajectory(project.model, heave, options), InputError) << tolerance;
  }
}

// 1e7 steps (100000 s at 10 ms) would record about 7 GB; refused before the
// first step, with the cost in the message.
TEST(Simulate, Issue14Case08_StepsBeyondTheLimitAreRefusedBeforeRunning) {
  const Project project = exampleProject("dlr_8dof");
  PoseTrajectory hold;
  hold.times = {0.0, 1e5};
  hold.poses = {project.model.home, project.model.home};
  SimulationOptions options;
  options.physics.step_s = 0.01;
  try {
    simulateTrajectory(project.model, hold, options);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("100000 s at a 0.01 s step is 1e7 steps (about 7 GB"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("expected at most 5e6 steps"), std::string::npos) << e.what();
  }
}

TEST(Simulate, TooShortTrajectoryIsAnInputError) {
  const Project project = exampleProject("dlr_8dof");
  PoseTrajectory one;
  one.times = {0.0};
  one.poses = {project.model.home};
  EXPECT_THROW(simulateTrajectory(project.model, one), InputError);
}

TEST(Simulate, DefaultGainsPlaceTheHexapodLoopAtFifteenHertz) {
  const Project project = exampleProject("dlr_8dof");
  const std::vector<PidGains> gains = defaultGains(project.model);
  ASSERT_EQ(gains.size(), 6u);
  for (const PidGains& g : gains) {
    // kp = m wn^2, kd = 2 zeta wn m: wn = 2 zeta kp / kd, zeta = 0.9.
    const double wn = 2.0 * 0.9 * g.kp / g.kd;
    EXPECT_NEAR(wn / (2.0 * M_PI), 15.0, 1e-9);
    EXPECT_GT(g.kp, 0.0);
  }
  const std::vector<PidGains> organ = defaultGains(exampleProject("organ_breathing").model);
  EXPECT_EQ(organ[0].kp, 500.0);
  EXPECT_EQ(organ[0].ki, 0.1);
  EXPECT_EQ(organ[0].kd, 50.0);
}

}  // namespace
}  // namespace stewart
