// buildTrajectory / analyzeTrajectory: each source type through the project
// pipeline, checked against the engine functions it composes and against
// independent computations (IK of the FK poses, the paper 002 profile, the
// chest recording's breathing period).

#include "engine/trajectory/trajectory_build.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/project/project.hpp"
#include "engine/trajectory/conditioning.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

Project example(const std::string& name) {
  return loadProject(test::sourceDir() / "projects" / name);
}

TrajectorySpec breathingSpec(double amplitude = 0.01, double duration = 20.0) {
  BreathingSourceSpec source;
  source.options.amplitude = amplitude;
  source.options.period = 4.0;
  source.options.duration = duration;
  source.options.rate_hz = 100.0;
  return TrajectorySpec{"breathing", "breathing_model", source, {}, std::nullopt, false};
}

TEST(TrajectoryBuild, BreathingSourceIsTheModelCentredOnHome) {
  const Project p = example("organ_breathing.json");
  const TrajectorySpec spec = breathingSpec();
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  BreathingModelOptions options = std::get<BreathingSourceSpec>(spec.source).options;
  options.centre = p.model.home;
  const PoseTrajectory expected = breathingTrajectory(options);
  ASSERT_EQ(built.trajectory.sampleCount(), expected.sampleCount());
  EXPECT_EQ(built.trajectory.sampleCount(), 2001);
  for (int k = 0; k < expected.sampleCount(); ++k)
    ASSERT_TRUE(built.trajectory.poses[k].isApprox(expected.poses[k], 1e-15)) << k;
  EXPECT_FALSE(built.planned.has_value());
  EXPECT_FALSE(built.fit_scale.has_value());
}

TEST(TrajectoryBuild, ConditioningStepsApplyInOrder) {
  const Project p = example("organ_breathing.json");
  TrajectorySpec spec = breathingSpec();
  spec.conditioning = {CropStep{5.0, 15.0, true}, ResampleStep{50.0}, RemoveMeanStep{}};
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  const PoseTrajectory raw = buildTrajectory(p.model, breathingSpec()).trajectory;
  const PoseTrajectory expected = removeMean(resample(crop(raw, 5.0, 15.0, true), 50.0), p.model.home);
  ASSERT_EQ(built.trajectory.sampleCount(), 501);  // 0 .. 10 s at 50 Hz
  EXPECT_DOUBLE_EQ(built.trajectory.times.back(), 10.0);
  for (int k = 0; k < expected.sampleCount(); ++k)
    ASSERT_TRUE(built.trajectory.poses[k].isApprox(expected.poses[k], 1e-14)) << k;
  Pose mean = Pose::Zero();
  for (const Pose& pose : built.trajectory.poses) mean += pose / built.trajectory.sampleCount();
  EXPECT_NEAR((mean - p.model.home).norm(), 0.0, 1e-12);
}

TEST(TrajectoryBuild, ScaleToFitShrinksAMotionTooLargeAndSaysWhy) {
  const Project p = example("organ_breathing.json");
  TrajectorySpec spec = breathingSpec(0.2);  // 200 mm on a platform with a few cm of travel
  spec.conditioning = {ScaleToFitStep{0.1}};
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  ASSERT_TRUE(built.fit_scale.has_value());
  EXPECT_GT(*built.fit_scale, 0.01);
  EXPECT_LT(*built.fit_scale, 0.5);
  ASSERT_FALSE(built.notes.empty());
  EXPECT_THAT(built.notes.back(), HasSubstr("limited by leg"));
  const TrajectoryAnalysis a = analyzeTrajectory(p.model, built);
  EXPECT_TRUE(a.summary.withinLimits());
  // Without the step the same motion is out of reach and the analysis says so.
  const TrajectoryAnalysis raw = analyzeTrajectory(p.model, buildTrajectory(p.model, breathingSpec(0.2)));
  EXPECT_FALSE(raw.summary.withinLimits());
  EXPECT_FALSE(raw.violations.empty());
}

TEST(TrajectoryBuild, JointPlanPassesThroughTheKnotsAtRestAtBothEnds) {
  const Project p = example("organ_breathing.json");
  TrajectorySpec spec = breathingSpec(0.01, 8.0);
  spec.joint_plan = JointPlanSpec{0.25, 1000.0};
  const BuiltTrajectory source = buildTrajectory(p.model, breathingSpec(0.01, 8.0));
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  ASSERT_TRUE(built.planned.has_value());
  const ActuatorTrajectory& q = *built.planned;
  ASSERT_EQ(built.trajectory.sampleCount(), 8001);
  ASSERT_EQ(q.position.rows(), 8001);
  // Knots every 0.25 s: the planned values there are the IK of the source poses.
  for (int knot = 0; knot <= 32; ++knot) {
    const int source_index = knot * 25, planned_index = knot * 250;
    const IkResult ik = inverseKinematics(p.model, source.trajectory.poses[source_index]);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(q.position(planned_index, i), ik.actuators[i], 1e-12) << knot << " " << i;
  }
  // At rest at both ends; velocity continuous (no step larger than a_max dt).
  double largest_step = 0.0, largest_acceleration = 0.0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(q.velocity(0, i), 0.0, 1e-12);
    EXPECT_NEAR(q.velocity(q.velocity.rows() - 1, i), 0.0, 1e-12);
    for (Eigen::Index k = 1; k < q.velocity.rows(); ++k) {
      largest_step = std::max(largest_step, std::abs(q.velocity(k, i) - q.velocity(k - 1, i)));
      largest_acceleration = std::max(largest_acceleration, std::abs(q.acceleration(k, i)));
    }
  }
  EXPECT_LE(largest_step, largest_acceleration * 1e-3 * 1.0001);
  // The poses are FK of the planned values: IK gives them back.
  for (int k = 0; k < built.trajectory.sampleCount(); k += 97) {
    VecN back;
    ASSERT_TRUE(actuatorCoordinates(p.model, built.trajectory.poses[k], back));
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(back[i], q.position(k, i), 1e-10) << k;
  }
  // And the analysis uses the exact planned rates.
  const TrajectoryAnalysis a = analyzeTrajectory(p.model, built);
  EXPECT_EQ(a.actuators.velocity, q.velocity);
  EXPECT_DOUBLE_EQ(a.mean_rate_hz, 1000.0);
  EXPECT_TRUE(a.uniform);
}

TEST(TrajectoryBuild, ActuatorStepPosesReproduceTheCommandedLegLengths) {
  const Project p = example("dlr_8dof.json");
  TestSignalSourceSpec source;
  source.signal = StepSignal{0.5, 0.04, 0.3};
  source.sampling = {2.0, 200.0};
  source.target = TestSignalSourceSpec::Target::Actuator;
  source.index = 2;
  const TrajectorySpec spec{"step", "test_signal", source, {}, std::nullopt, false};
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  VecN home;
  ASSERT_TRUE(actuatorCoordinates(p.model, p.model.home, home));
  ASSERT_EQ(built.trajectory.sampleCount(), 401);
  for (int k = 0; k < built.trajectory.sampleCount(); ++k) {
    VecN q;
    ASSERT_TRUE(actuatorCoordinates(p.model, built.trajectory.poses[k], q));
    const double commanded = evaluateTestSignal(source.signal, built.trajectory.times[k]);
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(q[i], home[i] + (i == 2 ? commanded : 0.0), 1e-10) << k << " " << i;
  }
  EXPECT_THAT(built.trajectory.origin, HasSubstr("step test signal on actuator 3"));
}

TEST(TrajectoryBuild, ActuatorValuesThatCannotAssembleNameTheTrajectoryAndTime) {
  const Project p = example("dlr_8dof.json");
  TestSignalSourceSpec source;
  // Leg 1 at 2.1 m +- 3 m while the other five hold their home lengths: no platform
  // pose closes all six once leg 1 exceeds the others by more than the joint spread.
  source.signal = SineSignal{3.0, 0.5, 0.0, 0.0};
  source.sampling = {2.0, 100.0};
  source.target = TestSignalSourceSpec::Target::Actuator;
  source.index = 0;
  const std::string e = errorOf([&] { buildTrajectory(p.model, {"wild", "test_signal", source, {}, {}, false}); });
  EXPECT_THAT(e, HasSubstr("trajectory 'wild': sine test signal on actuator 1: the actuator values at t = "));
  EXPECT_THAT(e, HasSubstr("do not assemble"));
}

TEST(TrajectoryBuild, PoseAxisSignalSpansTheAmplitudeAndTheAnalysisFindsTheVelocityLimit) {
  const Project p = example("dlr_8dof.json");
  TestSignalSourceSpec source;
  source.signal = SineSignal{0.15, 0.5, 0.0, 0.0};
  source.sampling = {4.0, 1000.0};
  source.index = kZ;
  TrajectorySpec spec{"heave", "test_signal", source, {}, std::nullopt, false};
  TrajectoryAnalysis a = analyzeTrajectory(p.model, buildTrajectory(p.model, spec));
  EXPECT_NEAR(a.minimum[kZ], p.model.home[kZ] - 0.15, 1e-12);
  EXPECT_NEAR(a.maximum[kZ], p.model.home[kZ] + 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(a.maximum[kX] - a.minimum[kX], 0.0);
  EXPECT_TRUE(a.summary.withinLimits());
  // At 1 Hz the heave speed doubles (0.94 m/s peak) and every leg exceeds 0.6 m/s.
  std::get<SineSignal>(std::get<TestSignalSourceSpec>(spec.source).signal).frequency = 1.0;
  a = analyzeTrajectory(p.model, buildTrajectory(p.model, spec));
  EXPECT_FALSE(a.summary.withinLimits());
  EXPECT_LT(a.summary.worstMargin(TrajectoryViolation::Kind::Velocity), 0.0);
  ASSERT_FALSE(a.violations.empty());
  // The first velocity violation starts at t = 0 (cosine peak) and the leg speed there is
  // dq/dt = (dq/dz) * 2 pi f A, which bounds it from above by 2 pi f A = 0.94 m/s.
  bool found = false;
  for (const TrajectoryViolation& v : a.violations) {
    if (v.kind != TrajectoryViolation::Kind::Velocity) continue;
    found = true;
    EXPECT_LE(std::abs(v.value), 2 * std::numbers::pi * 0.15 + 1e-6);
    EXPECT_GT(std::abs(v.value), 0.6);
  }
  EXPECT_TRUE(found);
}

TEST(TrajectoryBuild, LiftTestIsThePaper002ProfileAboveHome) {
  const Project p = example("stewart_lift.json");
  const TrajectorySpec& spec = findTrajectory(p, "test5_tilted_up_V2");
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  const Paper002Test expected = paper002Test(5, 2, 0.10);
  const LiftPlan plan(expected.profile);
  ASSERT_NEAR(built.trajectory.duration(), plan.duration(), 1e-12);
  for (int k = 0; k < built.trajectory.sampleCount(); k += 50) {
    const LiftState s = plan.evaluate(built.trajectory.times[k]);
    const Pose& pose = built.trajectory.poses[k];
    ASSERT_NEAR(pose[kZ], p.model.home[kZ] + s.height, 1e-12) << k;
    ASSERT_NEAR(pose[kRoll], -2.5 * kDeg, 1e-5);
    ASSERT_NEAR(pose[kPitch], 2.5 * kDeg, 1e-5);
  }
  EXPECT_NEAR(built.trajectory.poses.front()[kZ], p.model.home[kZ] + 0.010, 1e-12);
  EXPECT_NEAR(built.trajectory.poses.back()[kZ], p.model.home[kZ] + 0.250, 1e-12);
  EXPECT_TRUE(analyzeTrajectory(p.model, built).summary.withinLimits());
}

TEST(TrajectoryBuild, AllEighteenPaper002RunsOfTheLiftProjectAreWithinLimits) {
  const Project p = example("stewart_lift.json");
  int runs = 0;
  for (const TrajectorySpec& spec : p.trajectories) {
    if (spec.type != "lift_test") continue;
    ++runs;
    const TrajectoryAnalysis a = analyzeTrajectory(p.model, buildTrajectory(p.model, spec));
    EXPECT_TRUE(a.summary.withinLimits())
        << spec.name << ": " << (a.violations.empty() ? "" : a.violations.front().describe());
  }
  EXPECT_EQ(runs, 18);
}

TEST(TrajectoryBuild, MissingOptionalSourceIsReportedInsteadOfRead) {
  MarkerSourceSpec source;
  source.file = "/nonexistent/chest.csv";
  source.pose.markers = {"M01", "M02", "M03"};
  TrajectorySpec spec{"chest", "markers", source, {}, std::nullopt, true};
  const auto missing = missingOptionalSource(spec);
  ASSERT_TRUE(missing.has_value());
  EXPECT_EQ(*missing, "/nonexistent/chest.csv: not found (if_missing: skip)");
  spec.skip_if_missing = false;
  EXPECT_FALSE(missingOptionalSource(spec).has_value());
  const Project p = example("organ_breathing.json");
  EXPECT_THAT(errorOf([&] { buildTrajectory(p.model, spec); }),
              HasSubstr("trajectory 'chest': /nonexistent/chest.csv: cannot open the marker CSV file"));
  EXPECT_FALSE(missingOptionalSource(breathingSpec()).has_value());  // generated: never missing
}

// The organ project with one trajectory: a pose trace read from `trace`
// (rows "t x y z rx ry rz") followed by `conditioning`.
Project projectWithTrace(const test::TempDir& dir, const std::string& trace, const nlohmann::json& conditioning,
                         const nlohmann::json& joint_plan = nullptr) {
  nlohmann::json doc = readJsonFile(test::sourceDir() / "projects" / "organ_breathing.json");
  dir.write("trace.txt", trace);
  nlohmann::json trajectory = {
      {"name", "traced"}, {"type", "pose_trace"}, {"file", "trace.txt"}, {"conditioning", conditioning}};
  if (!joint_plan.is_null()) trajectory["joint_plan"] = joint_plan;
  doc["trajectories"] = nlohmann::json::array({trajectory});
  doc["jobs"] = nlohmann::json::array();
  return parseProject(doc, "projects/p.json", dir.path());
}

// Rows of a still trace at 0, step, 2 step, ... (count rows).
std::string stillTrace(double step, int count) {
  std::string rows;
  for (int k = 0; k < count; ++k) rows += std::to_string(k * step) + " 0 0 0 0 0 0\n";
  return rows;
}

// Errors found only while a trajectory is built name the project file, the
// step's JSON pointer and the field; before, six of them named neither
// ("lowPassZeroPhase: cutoff_hz 1 must be below the Nyquist frequency 5e-301 Hz").
TEST(TrajectoryBuild, Issue14Case10_ConditioningErrorsNameTheFileAndTheField) {
  using nlohmann::json;
  const std::string huge_steps = "0 0 0 0 0 0 0\n1e300 0 0 0 0 0 0\n2e300 0 0 0 0 0 0\n";
  struct Case {
    const char* description;
    std::string trace;
    json conditioning;
    const char* message;  // the start of the error after "projects/p.json: /trajectories/0/"
  };
  const std::vector<Case> cases = {
      {"cutoff above the Nyquist frequency", huge_steps, json::array({{{"step", "low_pass"}, {"cutoff", 1.0}}}),
       "conditioning/0/cutoff: 1 Hz must be below the Nyquist frequency 5e-301 Hz of its input (sample step 1e+300 s)"},
      {"resampling to too many samples", huge_steps, json::array({{{"step", "resample"}, {"rate", 1.0}}}),
       "conditioning/0/rate: 1 Hz over 2e+300 s is 2e300 samples"},
      {"filtering an uneven trace", "0 0 0 0 0 0 0\n0.1 0 0 0 0 0 0\n0.3 0 0 0 0 0 0\n0.4 0 0 0 0 0 0\n",
       json::array({{{"step", "low_pass"}, {"cutoff", 1.0}}}), "conditioning/0: "},
      {"cropping outside the data", stillTrace(0.1, 21),
       json::array({{{"step", "crop"}, {"begin", 100.0}, {"end", 200.0}}}),
       "conditioning/0: window [100, 200] s lies outside the data [0, 2] s"},
      {"filtering what a crop left", stillTrace(0.1, 21),
       json::array({{{"step", "crop"}, {"begin", 0.0}, {"end", 0.05}}, {{"step", "low_pass"}, {"cutoff", 1.0}}}),
       "conditioning/1: "},
      {"resampling a single sample", stillTrace(0.1, 21),
       json::array({{{"step", "crop"}, {"begin", 0.0}, {"end", 0.05}}, {{"step", "resample"}, {"rate", 10.0}}}),
       "conditioning/1: "},
  };
  test::TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const Project p = projectWithTrace(dir, c.trace, c.conditioning);
    const std::string message = errorOf([&] { buildTrajectory(p.model, p.trajectories.front()); });
    EXPECT_THAT(message, ::testing::StartsWith(std::string("projects/p.json: /trajectories/0/") + c.message));
  }
}

TEST(TrajectoryBuild, JointPlanErrorsNameTheFileAndTheField) {
  test::TempDir dir;
  // 20 s planned at 1 MHz would be 2e7 samples.
  const Project p =
      projectWithTrace(dir, stillTrace(1.0, 21), nlohmann::json::array(), {{"knot_interval", 1.0}, {"rate", 1e6}});
  EXPECT_THAT(errorOf([&] { buildTrajectory(p.model, p.trajectories.front()); }),
              ::testing::StartsWith("projects/p.json: /trajectories/0/joint_plan/rate: 1e+06 Hz over 20 s is 2e7 "
                                    "samples (about 6 GB of poses and actuator states); expected at most 1e7"));
}

TEST(TrajectoryBuild, TooFewSamplesForALimitCheckIsAnError) {
  const Project p = example("organ_breathing.json");
  const BuiltTrajectory built = buildTrajectory(p.model, breathingSpec(0.01, 0.01));  // 2 samples
  EXPECT_THAT(errorOf([&] { analyzeTrajectory(p.model, built); }), HasSubstr("2 samples; a limit check needs"));
}

TEST(TrajectoryBuild, ChestRecordingOfTheOrganProjectBreathesWithTheRecordedPeriod) {
  STEWART_REQUIRE_SHARED_DATA();
  const Project p = example("organ_breathing.json");
  const TrajectorySpec& spec = findTrajectory(p, "chest_recording");
  ASSERT_FALSE(missingOptionalSource(spec).has_value());
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  // 2309 frames at the assumed 100 Hz, planned at 1 kHz.
  EXPECT_EQ(built.trajectory.sampleCount(), 23081);
  EXPECT_NEAR(built.trajectory.duration(), 23.08, 1e-9);
  ASSERT_TRUE(built.fit_scale.has_value());
  const TrajectoryAnalysis a = analyzeTrajectory(p.model, built);
  EXPECT_TRUE(a.summary.withinLimits()) << (a.violations.empty() ? "" : a.violations.front().describe());
  // The breathing period of the raw recording is 698-709 frames (marker_pose_test);
  // after low-pass, detrending, scaling and planning z keeps it: 6.98-7.09 s.
  std::vector<double> z;
  for (const Pose& pose : built.trajectory.poses) z.push_back(pose[kZ]);
  const int period = test::dominantPeriod(z, 12000);
  EXPECT_GE(period, 6800);
  EXPECT_LE(period, 7300);
}

// The README's figures for `stewart trajectory projects/organ_breathing.json
// --source chest_recording` (section Trajectories), each to the precision it
// is printed with: scale 0.564, limited by leg 1's 40 degree lower joint cone
// at t = 12.26 s, 17.3 mm of heave and 2.4 degrees of roll (peak to peak).
TEST(TrajectoryBuild, Issue14Case12_ChestRecordingMatchesTheReadmeFiguresToTheirPrintedPrecision) {
  STEWART_REQUIRE_SHARED_DATA();
  const Project p = example("organ_breathing.json");
  const BuiltTrajectory built = buildTrajectory(p.model, findTrajectory(p, "chest_recording"));
  ASSERT_TRUE(built.fit_scale.has_value());
  EXPECT_NEAR(*built.fit_scale, 0.564, 0.0005);
  // The note the CLI prints names the binding limit and its time.
  const auto note = std::find_if(built.notes.begin(), built.notes.end(),
                                 [](const std::string& n) { return n.rfind("scaled to fit", 0) == 0; });
  ASSERT_NE(note, built.notes.end());
  EXPECT_THAT(*note, HasSubstr("limited by leg 1 lower joint cone angle"));
  EXPECT_THAT(*note, HasSubstr("above max 0.6981 rad (40.000 deg)"));
  EXPECT_THAT(*note, HasSubstr("at t = 12.26 s")) << *note;
  const TrajectoryAnalysis a = analyzeTrajectory(p.model, built);
  EXPECT_NEAR(a.maximum[kZ] - a.minimum[kZ], 17.3e-3, 0.05e-3);
  EXPECT_NEAR((a.maximum[kRoll] - a.minimum[kRoll]) / kDeg, 2.4, 0.05);
}

}  // namespace
}  // namespace stewart
