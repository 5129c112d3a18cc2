// The "trajectories" section of project files: every source type compiles to
// the engine options it names, and every mistake is named by its JSON pointer.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

json exampleDocument(const std::string& name) {
  return readJsonFile(test::sourceDir() / "projects" / name);
}

// The organ example with `trajectories` replaced and no jobs.
Project withTrajectories(const json& trajectories, const std::string& example = "organ_breathing.json") {
  json doc = exampleDocument(example);
  doc["trajectories"] = trajectories;
  doc["jobs"] = json::array();
  return parseProject(doc, "p.json", "/base");
}

std::string errorFor(const json& trajectories, const std::string& example = "organ_breathing.json") {
  return test::errorOf([&] { withTrajectories(trajectories, example); });
}

TEST(TrajectoryParser, ExampleProjectsCompile) {
  const Project organ = loadProject(test::sourceDir() / "projects" / "organ_breathing.json");
  ASSERT_EQ(organ.trajectories.size(), 2u);
  EXPECT_EQ(organ.trajectories[0].type, "breathing_model");
  const auto& chest = std::get<MarkerSourceSpec>(organ.trajectories[1].source);
  EXPECT_TRUE(organ.trajectories[1].skip_if_missing);
  EXPECT_EQ(chest.pose.markers, (std::vector<std::string>{"M02", "M29", "M03", "M30"}));
  EXPECT_EQ(chest.file.filename(), "ChestVolume_sample_data.csv");
  EXPECT_EQ(organ.trajectories[1].conditioning.size(), 3u);
  ASSERT_TRUE(organ.trajectories[1].joint_plan.has_value());
  EXPECT_DOUBLE_EQ(organ.trajectories[1].joint_plan->rate_hz, 1000.0);

  const Project lift = loadProject(test::sourceDir() / "projects" / "stewart_lift.json");
  int tests = 0;
  for (const TrajectorySpec& t : lift.trajectories) tests += t.type == "lift_test" ? 1 : 0;
  EXPECT_EQ(tests, 18);  // paper 002: six tests at three speeds
  const auto& loaded = std::get<LiftProfileSourceSpec>(findTrajectory(lift, "test3_loaded_up_V3").source);
  EXPECT_TRUE(loaded.loaded);
  EXPECT_EQ(loaded.profile.name, "test3_loaded_up_V3");

  const Project dlr = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  EXPECT_EQ(dlr.trajectories.size(), 3u);
}

TEST(TrajectoryParser, BreathingModelKeysMapToTheModelOptions) {
  const Project p = withTrajectories(json::parse(R"([{"name": "b", "type": "breathing_model", "amplitude": 0.02,
      "period": 5, "exponent": 3, "phase_deg": 90, "direction": [0, 0, 2], "tilt_amplitude_deg": 4,
      "duration": 30, "rate": 50, "amplitude_variation": 0.2, "period_variation": 0.1, "seed": 7}])"));
  const BreathingModelOptions& o = std::get<BreathingSourceSpec>(p.trajectories[0].source).options;
  EXPECT_DOUBLE_EQ(o.amplitude, 0.02);
  EXPECT_DOUBLE_EQ(o.period, 5);
  EXPECT_DOUBLE_EQ(o.exponent, 3);
  EXPECT_NEAR(o.phase, 90 * kDeg, 1e-15);
  EXPECT_EQ(o.direction, Vec3(0, 0, 2));
  EXPECT_NEAR(o.tilt_amplitude, 4 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(o.duration, 30);
  EXPECT_DOUBLE_EQ(o.rate_hz, 50);
  EXPECT_DOUBLE_EQ(o.amplitude_variation, 0.2);
  EXPECT_EQ(o.seed, 7u);
}

TEST(TrajectoryParser, FileSourcesResolveAgainstTheProjectFolder) {
  const Project p = withTrajectories(json::parse(R"([
      {"name": "m", "type": "markers", "file": "rec/walk.c3d", "markers": ["A", "B", "C"], "rotation_deg": [0, 0, 90],
       "offset": [0, 0, 0.1], "scale": 0.5, "centre_on_home": false},
      {"name": "t", "type": "pose_trace", "file": "trace.txt", "length_unit": "mm", "angle_unit": "deg",
       "source_axes": ["LR", "AP", "SI"], "axis_mapping": "x=LR,y=-AP,z=SI"},
      {"name": "s", "type": "surrogate", "file": "belt.csv", "axis": "pitch", "gain_deg": 2, "offset_deg": 1,
       "time_unit": "ms"}])"));
  const auto& m = std::get<MarkerSourceSpec>(p.trajectories[0].source);
  EXPECT_EQ(m.file, std::filesystem::path("/base/rec/walk.c3d"));
  EXPECT_NEAR(m.pose.rotation_rpy[2], 90 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(m.pose.scale, 0.5);
  EXPECT_FALSE(m.pose.centre_on);
  const auto& t = std::get<PoseTraceSourceSpec>(p.trajectories[1].source);
  EXPECT_EQ(t.file, std::filesystem::path("/base/trace.txt"));
  EXPECT_EQ(t.options.length_unit, "mm");
  EXPECT_EQ(t.options.axis_mapping, "x=LR,y=-AP,z=SI");
  const auto& s = std::get<SurrogateSourceSpec>(p.trajectories[2].source);
  EXPECT_EQ(s.options.axis, kPitch);
  EXPECT_NEAR(s.options.gain, 2 * kDeg, 1e-15);
  EXPECT_NEAR(s.options.offset, 1 * kDeg, 1e-15);
  EXPECT_EQ(s.options.time_unit, "ms");
}

TEST(TrajectoryParser, ConditioningStepsAndJointPlan) {
  const Project p = withTrajectories(json::parse(R"([{"name": "b", "type": "breathing_model",
      "conditioning": [{"step": "resample", "rate": 200}, {"step": "low_pass", "cutoff": 2, "order": 4},
                       {"step": "remove_mean"}, {"step": "remove_trend"},
                       {"step": "crop", "begin": 1, "end": 9, "rebase_time": false}, {"step": "scale_to_fit"}],
      "joint_plan": {"knot_interval": 0.05}}])"));
  const auto& steps = p.trajectories[0].conditioning;
  ASSERT_EQ(steps.size(), 6u);
  EXPECT_DOUBLE_EQ(std::get<ResampleStep>(steps[0]).rate_hz, 200);
  EXPECT_EQ(std::get<LowPassStep>(steps[1]).order, 4);
  EXPECT_TRUE(std::holds_alternative<RemoveMeanStep>(steps[2]));
  EXPECT_TRUE(std::holds_alternative<RemoveTrendStep>(steps[3]));
  EXPECT_FALSE(std::get<CropStep>(steps[4]).rebase_time);
  EXPECT_DOUBLE_EQ(std::get<ScaleToFitStep>(steps[5]).margin, 0.05);
  EXPECT_DOUBLE_EQ(p.trajectories[0].joint_plan->knot_interval, 0.05);
  EXPECT_DOUBLE_EQ(p.trajectories[0].joint_plan->rate_hz, 1000);
  EXPECT_EQ(describeConditioningStep(steps[1]), "low_pass 2 Hz order 4");
}

TEST(TrajectoryParser, LiftProfileSegmentsCarryTheirAnglesForward) {
  const Project p = withTrajectories(json::parse(R"([{"name": "l", "type": "lift_profile", "start_height": 0.01,
      "start_roll_deg": 1, "segments": [{"move_to": 0.2, "speed": 0.1, "pitch_deg": 2}, {"hold": 1},
                                         {"move_to": 0.0, "speed": 0.05, "jerk": 3}]}])"),
                                     "stewart_lift.json");
  const LiftProfile& profile = std::get<LiftProfileSourceSpec>(p.trajectories[0].source).profile;
  ASSERT_EQ(profile.segments.size(), 3u);
  const auto& up = std::get<LiftMove>(profile.segments[0]);
  EXPECT_NEAR(up.roll, 1 * kDeg, 1e-15);  // carried from start_roll_deg
  EXPECT_NEAR(up.pitch, 2 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(std::get<LiftHold>(profile.segments[1]).duration, 1.0);
  const auto& down = std::get<LiftMove>(profile.segments[2]);
  EXPECT_NEAR(down.pitch, 2 * kDeg, 1e-15);  // carried from the first move
  EXPECT_DOUBLE_EQ(down.jerk, 3);
  EXPECT_DOUBLE_EQ(down.acceleration, 0.5);
}

TEST(TrajectoryParser, TestSignalsTakeMetresOrDegreesByTarget) {
  const Project p = withTrajectories(json::parse(R"([
      {"name": "a", "type": "test_signal", "signal": "sine", "axis": "x", "amplitude": 0.01, "duration": 2},
      {"name": "b", "type": "test_signal", "signal": "chirp", "axis": "yaw", "amplitude_deg": 3, "sweep_time": 2,
       "duration": 2, "rate": 500},
      {"name": "c", "type": "test_signal", "signal": "step", "actuator": 6, "height_deg": 10, "duration": 1}])"));
  const auto& a = std::get<TestSignalSourceSpec>(p.trajectories[0].source);
  EXPECT_EQ(a.index, kX);
  EXPECT_DOUBLE_EQ(std::get<SineSignal>(a.signal).amplitude, 0.01);
  const auto& b = std::get<TestSignalSourceSpec>(p.trajectories[1].source);
  EXPECT_NEAR(std::get<ChirpSignal>(b.signal).amplitude, 3 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(b.sampling.rate, 500);
  const auto& c = std::get<TestSignalSourceSpec>(p.trajectories[2].source);
  EXPECT_EQ(c.target, TestSignalSourceSpec::Target::Actuator);
  EXPECT_EQ(c.index, 5);                                                 // 0-based
  EXPECT_NEAR(std::get<StepSignal>(c.signal).height, 10 * kDeg, 1e-15);  // rss6 cranks are rotary
}

TEST(TrajectoryParser, MistakesAreNamedByPointerValueAndExpectation) {
  struct Case {
    const char* what;
    const char* trajectories;
    const char* expected;
  };
  const Case cases[] = {
      {"unknown type", R"([{"name": "a", "type": "wave"}])",
       "p.json: /trajectories/0/type: unknown trajectory type: got \"wave\", expected one of \"breathing_model\""},
      {"duplicate name", R"([{"name": "a", "type": "breathing_model"}, {"name": "a", "type": "breathing_model"}])",
       "/trajectories/1/name: duplicate trajectory name (also at /trajectories/0)"},
      {"unknown key", R"([{"name": "a", "type": "breathing_model", "amplitud": 1}])",
       "/trajectories/0/amplitud: unknown key \"amplitud\""},
      {"negative period", R"([{"name": "a", "type": "breathing_model", "period": -1}])", "/trajectories/0/period: "},
      {"two markers", R"([{"name": "a", "type": "markers", "file": "x.csv", "markers": ["A", "B"]}])",
       "/trajectories/0/markers: "},
      {"marker twice", R"([{"name": "a", "type": "markers", "file": "x.csv", "markers": ["A", "B", "A"]}])",
       "/trajectories/0/markers/2: marker named twice: got \"A\""},
      {"unknown length unit", R"([{"name": "a", "type": "markers", "file": "x.csv", "markers": ["A", "B", "C"],
          "length_unit": "inch"}])",
       "/trajectories/0/length_unit: "},
      {"bad axis mapping", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "axis_mapping": "x=q"}])",
       "p.json: /trajectories/0/axis_mapping: "},
      {"metres on a rotation", R"([{"name": "a", "type": "surrogate", "file": "b.csv", "axis": "roll", "gain": 2}])",
       "/trajectories/0/gain: a rotational coordinate takes degrees: got 2, expected \"gain_deg\""},
      {"degrees on a translation", R"([{"name": "a", "type": "test_signal", "signal": "sine", "axis": "z",
          "amplitude_deg": 2, "duration": 1}])",
       "/trajectories/0/amplitude_deg: a translational coordinate takes metres"},
      {"no target", R"([{"name": "a", "type": "test_signal", "signal": "sine", "duration": 1}])",
       "/trajectories/0/axis: missing target"},
      {"actuator out of range", R"([{"name": "a", "type": "test_signal", "signal": "sine", "actuator": 7,
          "duration": 1}])",
       "/trajectories/0/actuator: "},
      {"chirp without sweep", R"([{"name": "a", "type": "test_signal", "signal": "chirp", "axis": "z",
          "duration": 1}])",
       "/trajectories/0/sweep_time: missing required key"},
      {"lift profile on rss6", R"([{"name": "a", "type": "lift_profile", "segments": [{"hold": 1}]}])",
       "/trajectories/0/type: lift profiles drive the 3-RSS lift only"},
      {"odd filter order", R"([{"name": "a", "type": "breathing_model",
          "conditioning": [{"step": "low_pass", "cutoff": 1, "order": 3}]}])",
       "/trajectories/0/conditioning/0/order: odd filter order: got 3"},
      {"unknown step", R"([{"name": "a", "type": "breathing_model", "conditioning": [{"step": "smooth"}]}])",
       "/trajectories/0/conditioning/0/step: "},
      {"crop backwards", R"([{"name": "a", "type": "breathing_model",
          "conditioning": [{"step": "crop", "begin": 5, "end": 2}]}])",
       "/trajectories/0/conditioning/0/end: must exceed begin (5 s): got 2"},
      {"if_missing on a generated source", R"([{"name": "a", "type": "breathing_model", "if_missing": "skip"}])",
       "/trajectories/0/if_missing: only file sources can be missing"},
      {"offset cancelled by centring", R"([{"name": "a", "type": "markers", "file": "x.csv",
          "markers": ["A", "B", "C"], "offset": [0, 0, 0.1]}])",
       "/trajectories/0/offset: has no effect while centre_on_home is true"},
      {"bad joint plan", R"([{"name": "a", "type": "breathing_model", "joint_plan": {"knot_interval": 0}}])",
       "/trajectories/0/joint_plan/knot_interval: "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    EXPECT_THAT(errorFor(json::parse(c.trajectories)), HasSubstr(c.expected));
  }
  // Lift-only checks run against the lift.
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_profile", "segments": [{"hold": 1, "move_to": 1,
      "speed": 1}]}])"),
                       "stewart_lift.json"),
              HasSubstr("/trajectories/0/segments/0: a segment is a move or a hold"));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_test", "test": 7, "speed_index": 1,
      "speed": 0.1}])"),
                       "stewart_lift.json"),
              HasSubstr("/trajectories/0/test: "));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_profile",
      "segments": [{"move_to": 1e12, "speed": 1}]}])"),
                       "stewart_lift.json"),
              HasSubstr("/trajectories/0/segments: 1e+12 s of profile (segment 1: 1e+12 s) at 1000 Hz is 1e15 "
                        "samples"));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_test", "test": 1, "speed_index": 1,
      "speed": 0.1, "tilt_roll_deg": 2}])"),
                       "stewart_lift.json"),
              HasSubstr("/trajectories/0/tilt_roll_deg: only the tilted tests 5 and 6 are tilted: got 2"));
}

// Values inside the documented ranges that would never finish or exhaust the
// memory are refused at validation, with what they would cost.
TEST(TrajectoryParser, Issue14Case08_SourcesThatWouldNeverFinishAreRefused) {
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "breathing_model", "period": 1e-9, "rate": 100,
      "period_variation": 0.1}])")),
              HasSubstr("p.json: /trajectories/0/period: the shortest breath (9e-10 s) spans 9e-08 samples at 100 Hz: "
                        "got 1e-09, expected a period of at least 0.0444444444444 s"));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "breathing_model", "period": 1, "rate": 100,
      "period_variation": 0.999}])")),
              HasSubstr("p.json: /trajectories/0/period: the shortest breath"));
  EXPECT_THAT(
      errorFor(json::parse(R"([{"name": "a", "type": "test_signal", "signal": "sine", "axis": "z",
      "duration": 1e6, "rate": 100}])")),
      HasSubstr("p.json: /trajectories/0/duration: 1000000 s at 100 Hz is 1e8 samples (about 30 GB of poses "
                "and actuator states); expected at most 1e7 samples (about 3 GB of poses and actuator states)"));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "breathing_model", "duration": 1e6, "rate": 100,
      "period": 4}])")),
              HasSubstr("p.json: /trajectories/0/duration: 1000000 s at 100 Hz is 1e8 samples"));
  // A jerk of 1e-12 m/s^3 stretches a 0.24 m move over hours (3.9 GB of samples at 1 kHz).
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_profile", "segments": [{"move_to": 0.24,
      "speed": 0.1, "acceleration": 0.5, "jerk": 1e-12}]}])"),
                       "stewart_lift.json"),
              HasSubstr("p.json: /trajectories/0/segments: "));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_profile", "segments": [{"move_to": 0.24,
      "speed": 0.1, "acceleration": 0.5, "jerk": 1e-12}]}])"),
                       "stewart_lift.json"),
              HasSubstr("s of profile (segment 1: "));
  EXPECT_THAT(errorFor(json::parse(R"([{"name": "a", "type": "lift_test", "test": 1, "speed_index": 1,
      "speed": 0.1, "jerk": 1e-12}])"),
                       "stewart_lift.json"),
              HasSubstr("p.json: /trajectories/0: "));
}

TEST(TrajectoryParser, TraceColumnsUnitsAndHeaderRowsMapToTheReaderOptions) {
  const Project p = withTrajectories(json::parse(R"([
      {"name": "s", "type": "surrogate", "file": "belt.csv", "axis": "z", "time_column": 3, "value_column": 1,
       "value_unit": "cm", "gain": -1, "time_unit": "ms", "header_rows": 0, "delimiter": "comma"},
      {"name": "r", "type": "surrogate", "file": "belt.csv", "axis": "roll", "value_unit": "deg", "offset_deg": 2},
      {"name": "t", "type": "pose_trace", "file": "trace.txt", "time_column": 2, "columns": [5, 4, 1],
       "length_unit": "cm", "delimiter": "semicolon"},
      {"name": "d", "type": "surrogate", "file": "belt.csv"},
      {"name": "e", "type": "pose_trace", "file": "trace.txt"}])"));
  const SurrogateOptions& s = std::get<SurrogateSourceSpec>(p.trajectories[0].source).options;
  EXPECT_EQ(s.columns.time, 3);
  EXPECT_EQ(s.columns.values, std::vector<int>{1});
  EXPECT_EQ(s.columns.row_width, 0);
  EXPECT_EQ(s.columns.header_rows, 0);
  EXPECT_EQ(s.columns.delimiter, TraceDelimiter::Comma);
  EXPECT_EQ(s.value_unit, "cm");
  EXPECT_DOUBLE_EQ(s.gain, -1.0);  // a plain factor beside a declared unit
  const SurrogateOptions& r = std::get<SurrogateSourceSpec>(p.trajectories[1].source).options;
  EXPECT_EQ(r.value_unit, "deg");
  EXPECT_DOUBLE_EQ(r.gain, 1.0);
  EXPECT_NEAR(r.offset, 2 * kDeg, 1e-15);
  const PoseTraceOptions& t = std::get<PoseTraceSourceSpec>(p.trajectories[2].source).options;
  EXPECT_EQ(t.columns.time, 2);
  EXPECT_EQ(t.columns.values, (std::vector<int>{5, 4, 1}));
  EXPECT_EQ(t.columns.row_width, 0);
  EXPECT_FALSE(t.columns.header_rows.has_value());
  EXPECT_EQ(t.columns.delimiter, TraceDelimiter::Semicolon);
  // Without the new keys the classic layouts, exactly as before.
  const SurrogateOptions& d = std::get<SurrogateSourceSpec>(p.trajectories[3].source).options;
  EXPECT_EQ(d.columns.time, 1);
  EXPECT_EQ(d.columns.values, std::vector<int>{2});
  EXPECT_EQ(d.columns.row_width, 2);
  EXPECT_FALSE(d.columns.header_rows.has_value());
  EXPECT_EQ(d.columns.delimiter, TraceDelimiter::Auto);
  EXPECT_EQ(d.value_unit, "");
  const PoseTraceOptions& e = std::get<PoseTraceSourceSpec>(p.trajectories[4].source).options;
  EXPECT_EQ(e.columns.values, (std::vector<int>{2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(e.columns.row_width, 7);
}

TEST(TrajectoryParser, TraceColumnMistakesAreNamedByPointerValueAndExpectation) {
  struct Case {
    const char* what;
    const char* trajectories;
    const char* expected;
  };
  const Case cases[] = {
      {"value column is the time column",
       R"([{"name": "a", "type": "surrogate", "file": "b.csv", "time_column": 3, "value_column": 3}])",
       "p.json: /trajectories/0/value_column: is also the time column: got 3, expected different columns for time "
       "and value"},
      {"time column on the default value column", R"([{"name": "a", "type": "surrogate", "file": "b.csv",
          "time_column": 2}])",
       "p.json: /trajectories/0/time_column: is also the value column (value_column defaults to 2): got 2"},
      {"column zero", R"([{"name": "a", "type": "surrogate", "file": "b.csv", "value_column": 0}])",
       "p.json: /trajectories/0/value_column: out of range: got 0, expected an integer in [1, 1000000]"},
      {"column chosen twice", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "columns": [2, 3, 2]}])",
       "p.json: /trajectories/0/columns/2: column chosen twice (also at /trajectories/0/columns/0): got 2"},
      {"time column among the values", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "time_column": 4,
          "columns": [2, 3, 4]}])",
       "p.json: /trajectories/0/columns/2: is the time column: got 4, expected a column other than time_column 4"},
      {"time column among the default values", R"([{"name": "a", "type": "pose_trace", "file": "t.txt",
          "time_column": 5}])",
       "p.json: /trajectories/0/time_column: is also a value column"},
      {"four columns", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "columns": [2, 3, 4, 5]}])",
       "p.json: /trajectories/0/columns: wrong number of columns: got [2,3,4,5], expected 3 column numbers"},
      {"a fractional column", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "columns": [2, 3.5, 4]}])",
       "p.json: /trajectories/0/columns/1: wrong type"},
      {"angles of a translation-only trace", R"([{"name": "a", "type": "pose_trace", "file": "t.txt",
          "columns": [2, 3, 4], "angle_unit": "deg"}])",
       "p.json: /trajectories/0/angle_unit: has no effect: three columns are x y z"},
      {"negative header rows", R"([{"name": "a", "type": "surrogate", "file": "b.csv", "header_rows": -1}])",
       "p.json: /trajectories/0/header_rows: out of range: got -1"},
      {"unknown delimiter", R"([{"name": "a", "type": "pose_trace", "file": "t.txt", "delimiter": "|"}])",
       "p.json: /trajectories/0/delimiter: "},
      {"angle unit on a translation", R"([{"name": "a", "type": "surrogate", "file": "b.csv", "axis": "z",
          "value_unit": "deg"}])",
       "p.json: /trajectories/0/value_unit: a translational axis takes a length unit: got \"deg\", expected one of "
       "\"m\", \"cm\", \"mm\""},
      {"length unit on a rotation", R"([{"name": "a", "type": "surrogate", "file": "b.csv", "axis": "yaw",
          "value_unit": "mm"}])",
       "p.json: /trajectories/0/value_unit: a rotational axis takes an angle unit: got \"mm\""},
      {"degree gain beside a declared unit", R"([{"name": "a", "type": "surrogate", "file": "b.csv",
          "axis": "roll", "value_unit": "deg", "gain_deg": 2}])",
       "p.json: /trajectories/0/gain_deg: with value_unit the gain is a plain factor: got 2, expected \"gain\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    EXPECT_THAT(errorFor(json::parse(c.trajectories)), HasSubstr(c.expected));
  }
}

TEST(TrajectoryParser, TrajectoryJobsMustNameAnExistingTrajectory) {
  json doc = exampleDocument("organ_breathing.json");
  doc["jobs"] = json::parse(R"([{"name": "j", "kind": "trajectory", "trajectory": "breathin"}])");
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", "/base"); }),
              HasSubstr("p.json: /jobs/0/trajectory: no trajectory of that name: got \"breathin\", expected one of "
                        "\"breathing_model\", \"chest_recording\""));
  doc["jobs"][0]["trajectory"] = "breathing_model";
  doc["jobs"][0]["max_reports"] = 0;
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", "/base"); }), HasSubstr("/jobs/0/max_reports: "));
  doc["jobs"][0]["max_reports"] = 3;
  const Project p = parseProject(doc, "p.json", "/base");
  EXPECT_EQ(std::get<TrajectoryJobSpec>(p.jobs[0].spec).max_reports, 3);
  EXPECT_THAT(test::errorOf([&] { findTrajectory(p, "nope"); }),
              HasSubstr("no trajectory 'nope'; its trajectories are: breathing_model, chest_recording"));
}

}  // namespace
}  // namespace stewart

namespace stewart {
namespace {

TEST(RenderJobParser, DefaultsChecksAndProjectCameras) {
  nlohmann::json doc = readJsonFile(test::sourceDir() / "projects" / "dlr_8dof.json");
  doc["jobs"] = nlohmann::json::parse(R"([{"name": "my video/1", "kind": "render", "trajectory": "heave_sine"}])");
  Project p = parseProject(doc, "p.json", "/base");
  const auto& spec = std::get<RenderJobSpec>(p.jobs[0].spec);
  EXPECT_EQ(spec.file, "my_video_1.mp4");  // the job name made a safe file name
  EXPECT_EQ(spec.width, 1280);
  EXPECT_EQ(spec.camera, "isometric");
  EXPECT_EQ(findCamera(p, "operator").name, "operator");
  EXPECT_NEAR(findCamera(p, "operator").fov_y, 40.0 * std::numbers::pi / 180.0, 1e-15);
  const auto error = [&](const char* job) {
    nlohmann::json d = doc;
    d["jobs"] = nlohmann::json::array({nlohmann::json::parse(job)});
    return test::errorOf([&] { parseProject(d, "p.json", "/base"); });
  };
  EXPECT_THAT(error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "size": [321, 180]})"),
              HasSubstr("p.json: /jobs/0/size: odd size for an H.264 video"));
  EXPECT_THAT(
      error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "file": "V.MP4", "size": [322, 181]})"),
      HasSubstr("/jobs/0/size: odd size for an H.264 video"));  // the extension in any case
  EXPECT_THAT(error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "size": [8, 180]})"),
              HasSubstr("/jobs/0/size/0: "));
  EXPECT_THAT(error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "camera": "drone"})"),
              HasSubstr("/jobs/0/camera: unknown camera: got \"drone\", expected one of \"front\""));
  EXPECT_THAT(error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "file": "../x.mp4"})"),
              HasSubstr("/jobs/0/file: not a plain file name"));
  EXPECT_THAT(error(R"({"name": "v", "kind": "render", "trajectory": "heave_sine", "from": 5, "to": 2})"),
              HasSubstr("/jobs/0/to: must not be before from (5 s)"));
  doc["cameras"][0]["name"] = "top";
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", "/base"); }),
              HasSubstr("p.json: /cameras/0/name: is a preset's name"));
  doc["cameras"][0]["name"] = "operator";
  doc["cameras"][0]["target"] = doc["cameras"][0]["eye"];
  EXPECT_THAT(test::errorOf([&] { parseProject(doc, "p.json", "/base"); }),
              HasSubstr("/cameras/0/target: equals the eye position"));
}

}  // namespace
}  // namespace stewart
