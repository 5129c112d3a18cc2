#include "engine/project/trajectory_parser.hpp"

#include <array>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <string>

#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/trajectory/trace_columns.hpp"

namespace stewart::project_detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::size_t kUnbounded = std::numeric_limits<std::size_t>::max();

struct TrajectoryContext {
  const Model& model;
  const std::filesystem::path& base_dir;
};

// Runs an engine-side validation and puts the JSON location in front of its message.
void checkedAt(const Location& at, const std::function<void()>& check) {
  try {
    check();
  } catch (const InputError& e) {
    throw InputError(at.place() + ": " + e.what());
  }
}

// The plan of a lift profile, its errors placed at `at`, checked against the sample limit at `rate_hz`.
void checkLiftPlan(const Location& at, const LiftProfile& profile, double rate_hz) {
  std::optional<LiftPlan> plan;
  checkedAt(at, [&] { plan.emplace(profile); });
  requireLiftSamplesWithinLimit(*plan, rate_hz, at.place());
}

std::filesystem::path filePath(ObjectReader& r, const TrajectoryContext& context) {
  const std::string file = r.string("file");
  if (file.empty()) fail(r.at("file"), "empty", file, "a path to the source file (relative to the project file)");
  return context.base_dir / file;
}

double rate(ObjectReader& r, double fallback) {
  return r.number("rate", fallback, halfOpenRange(0.0, 1e6, "Hz"));
}

// A value of one pose coordinate or actuator: `key` in m for translations and
// prismatic actuators, `key_deg` in degrees for rotations and rotary actuators.
double coordinateValue(ObjectReader& r, const std::string& key, bool rotational, double fallback) {
  const std::string deg_key = key + "_deg";
  const std::string& wrong = rotational ? key : deg_key;
  if (r.has(wrong))
    fail(r.at(wrong), rotational ? "a rotational coordinate takes degrees" : "a translational coordinate takes metres",
         *r.optional(wrong), "\"" + (rotational ? deg_key : key) + "\"");
  return rotational ? r.angleDeg(deg_key, fallback / kDeg, anyNumber("deg")) : r.number(key, fallback, anyNumber("m"));
}

// A generated source of `duration` [s] sampled at `rate_hz` stays within trajectorySamples().
void requireSampledWithinLimit(ObjectReader& r, double duration, double rate_hz) {
  const Location at = r.at("duration");
  requireWithinLimit(trajectorySamples(), duration * rate_hz, at.place(),
                     formatNumber(duration) + " s at " + formatNumber(rate_hz) + " Hz",
                     "; a shorter duration or a lower rate gives fewer samples");
}

int poseAxis(ObjectReader& r, const std::string& key, const std::string& fallback) {
  static constexpr std::array<std::string_view, 6> kAxes{"x", "y", "z", "roll", "pitch", "yaw"};
  const std::string name = r.choice(key, fallback, kAxes);
  for (int k = 0; k < 6; ++k)
    if (kAxes[k] == name) return k;
  return kZ;
}

// --- Sources -----------------------------------------------------------------------

TrajectorySource parseBreathing(ObjectReader& r, const TrajectoryContext&) {
  BreathingSourceSpec s;
  BreathingModelOptions& o = s.options;
  o.amplitude = r.number("amplitude", o.amplitude, nonNegative("m"));
  o.period = r.number("period", o.period, positive("s"));
  o.exponent = r.number("exponent", o.exponent, closedRange(1.0, 50.0));
  o.phase = r.angleDeg("phase_deg", 0.0, closedRange(-360, 360, "deg"));
  o.direction = r.vec3("direction", o.direction, anyNumber());
  if (o.direction.norm() < 1e-12)
    fail(r.at("direction"), "zero vector", json::array({0, 0, 0}), "a non-zero direction");
  o.tilt_amplitude = r.angleDeg("tilt_amplitude_deg", 0.0, closedRange(-90, 90, "deg"));
  o.duration = r.number("duration", o.duration, closedRange(0.0, 1e6, "s"));
  o.rate_hz = rate(r, o.rate_hz);
  o.amplitude_variation = r.number("amplitude_variation", 0.0, NumberRule{0.0, 1.0, false, true, ""});
  o.period_variation = r.number("period_variation", 0.0, NumberRule{0.0, 1.0, false, true, ""});
  o.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<int>::max()));
  requireSampledWithinLimit(r, o.duration, o.rate_hz);
  // A breath shorter than a few samples is not sampled at all (and 1e-9 s breaths would take forever to count).
  const double shortest = o.period * (1.0 - o.period_variation);
  if (shortest * o.rate_hz < kMinSamplesPerBreath)
    fail(r.at("period"),
         "the shortest breath (" + formatNumber(shortest) + " s) spans " + formatNumber(shortest * o.rate_hz) +
             " samples at " + formatNumber(o.rate_hz) + " Hz",
         o.period,
         "a period of at least " + formatNumber(kMinSamplesPerBreath / (o.rate_hz * (1.0 - o.period_variation))) +
             " s (" + formatNumber(kMinSamplesPerBreath) + " samples per breath, period_variation included)");
  return s;
}

TrajectorySource parseMarkers(ObjectReader& r, const TrajectoryContext& context) {
  MarkerSourceSpec s;
  s.file = filePath(r, context);
  static constexpr std::array<std::string_view, 3> kFormats{"auto", "csv", "c3d"};
  const std::string format = r.choice("format", "auto", kFormats);
  s.format = format == "csv"   ? MarkerSourceSpec::Format::Csv
             : format == "c3d" ? MarkerSourceSpec::Format::C3d
                               : MarkerSourceSpec::Format::Auto;
  const json& names = requireArray(r.required("markers", "3 or 4 marker names"), r.at("markers"), 3, 4,
                                   "marker names (m1, m2, m3, or four with the last two averaged)");
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string name = readString(names[k], r.at("markers").child(k));
    for (const std::string& earlier : s.pose.markers)
      if (earlier == name) fail(r.at("markers").child(k), "marker named twice", name, "distinct marker names");
    s.pose.markers.push_back(name);
  }
  s.rate_hz = r.number("rate", 0.0, halfOpenRange(0.0, kMaxMarkerRateHz, "Hz"));
  s.csv.rate_hz = s.rate_hz;
  static constexpr std::array<std::string_view, 3> kUnits{"mm", "cm", "m"};
  s.csv.length_unit = r.choice("length_unit", "mm", kUnits);
  s.pose.max_gap_frames = r.integer("max_gap_frames", s.pose.max_gap_frames, 0, 1000000);
  s.pose.scale = r.number("scale", 1.0, positive());
  s.pose.rotation_rpy = r.vec3("rotation_deg", Vec3::Zero(), closedRange(-360, 360, "deg")) * kDeg;
  s.pose.centre_on = r.boolean("centre_on_home", true);
  if (s.pose.centre_on && r.has("offset"))
    fail(r.at("offset"), "has no effect while centre_on_home is true (centring moves the mean onto home)",
         *r.optional("offset"), "\"centre_on_home\": false with an offset, or no offset");
  s.pose.offset = r.vec3("offset", Vec3::Zero(), anyNumber("m"));
  return s;
}

// --- Columns of text traces (engine/trajectory/trace_columns.hpp) ---------------------------

// Column numbers start at 1, as a spreadsheet user counts them; the bound only keeps them an int.
constexpr int kMaxColumn = 1000000;

int columnNumber(const json& value, const Location& at) {
  return readInteger(value, at, 1, kMaxColumn);
}

// `header_rows` (absent: auto-detect) and `delimiter`, shared by pose_trace and surrogate.
void parseTraceTable(ObjectReader& r, TraceColumns& columns) {
  if (r.has("header_rows")) columns.header_rows = r.integer("header_rows", 0, kMaxColumn);
  static constexpr std::array<std::string_view, 5> kDelimiters{"auto", "comma", "semicolon", "tab", "whitespace"};
  columns.delimiter = trace_text::delimiterFromName(r.choice("delimiter", "auto", kDelimiters));
}

// `time_column` and `columns` (x y z, or x y z rx ry rz); absent: the classic seven-field rows.
void parsePoseTraceColumns(ObjectReader& r, TraceColumns& columns) {
  if (!r.has("time_column") && !r.has("columns")) return;
  columns.time = r.integer("time_column", 1, 1, kMaxColumn);
  columns.row_width = 0;
  if (const json* chosen = r.optional("columns")) {
    const Location at = r.at("columns");
    requireArray(*chosen, at, 3, 6, "3 column numbers (x y z) or 6 (x y z rx ry rz), counted from 1");
    if (chosen->size() != 3 && chosen->size() != 6)
      fail(at, "wrong number of columns", *chosen, "3 column numbers (x y z) or 6 (x y z rx ry rz), counted from 1");
    columns.values.clear();
    for (std::size_t k = 0; k < chosen->size(); ++k) {
      const int column = columnNumber((*chosen)[k], at.child(k));
      if (column == columns.time)
        fail(at.child(k), "is the time column", column,
             "a column other than time_column " + std::to_string(columns.time));
      for (std::size_t j = 0; j < k; ++j)
        if (columns.values[j] == column)
          fail(at.child(k), "column chosen twice (also at " + at.child(j).pointer + ")", column,
               "a different column for each value");
      columns.values.push_back(column);
    }
  }
  for (const int column : columns.values)
    if (column == columns.time)
      fail(r.at("time_column"), "is also a value column (\"columns\" defaults to [2, 3, 4, 5, 6, 7])", column,
           "a time column outside \"columns\"");
}

// `time_column` and `value_column`; absent: the classic two-field rows.
void parseSurrogateColumns(ObjectReader& r, TraceColumns& columns) {
  if (!r.has("time_column") && !r.has("value_column")) return;
  columns.time = r.integer("time_column", 1, 1, kMaxColumn);
  const int value = r.integer("value_column", 2, 1, kMaxColumn);
  if (value == columns.time) {
    const bool value_given = r.has("value_column");
    fail(r.at(value_given ? "value_column" : "time_column"),
         value_given ? "is also the time column" : "is also the value column (value_column defaults to 2)", value,
         "different columns for time and value");
  }
  columns.values = {value};
  columns.row_width = 0;
}

// --- Sources (continued) -----------------------------------------------------------

TrajectorySource parsePoseTrace(ObjectReader& r, const TrajectoryContext& context) {
  PoseTraceSourceSpec s;
  s.file = filePath(r, context);
  static constexpr std::array<std::string_view, 3> kLength{"m", "cm", "mm"};
  static constexpr std::array<std::string_view, 2> kAngle{"rad", "deg"};
  static constexpr std::array<std::string_view, 2> kTime{"s", "ms"};
  parsePoseTraceColumns(r, s.options.columns);
  parseTraceTable(r, s.options.columns);
  s.options.length_unit = r.choice("length_unit", "m", kLength);
  if (s.options.columns.values.size() == 3 && r.has("angle_unit"))
    fail(r.at("angle_unit"), "has no effect: three columns are x y z, a trace without rotation",
         *r.optional("angle_unit"), "no angle_unit, or six columns");
  s.options.angle_unit = r.choice("angle_unit", "rad", kAngle);
  s.options.time_unit = r.choice("time_unit", "s", kTime);
  if (const json* axes = r.optional("source_axes")) {
    requireArray(*axes, r.at("source_axes"), 3, 3, "names of the trace's three axes, e.g. [\"LR\", \"AP\", \"SI\"]");
    s.options.source_axes.clear();
    for (std::size_t k = 0; k < 3; ++k)
      s.options.source_axes.push_back(readString((*axes)[k], r.at("source_axes").child(k)));
  }
  s.options.axis_mapping = r.string("axis_mapping", "");
  checkedAt(r.at("axis_mapping"),
            [&] { parseAxisMapping(s.options.axis_mapping, s.options.source_axes, "axis_mapping"); });
  return s;
}

// The signal's declared unit, which must suit the axis; "" when not declared.
std::string surrogateValueUnit(ObjectReader& r, bool rotational) {
  const json* unit = r.optional("value_unit");
  if (!unit) return "";
  const std::string name = readString(*unit, r.at("value_unit"));
  static constexpr std::array<std::string_view, 3> kLength{"m", "cm", "mm"};
  static constexpr std::array<std::string_view, 2> kAngle{"rad", "deg"};
  const std::span<const std::string_view> accepted =
      rotational ? std::span<const std::string_view>(kAngle) : std::span<const std::string_view>(kLength);
  for (const std::string_view known : accepted)
    if (name == known) return name;
  fail(r.at("value_unit"),
       rotational ? "a rotational axis takes an angle unit" : "a translational axis takes a length unit", name,
       rotational ? "one of \"rad\", \"deg\"" : "one of \"m\", \"cm\", \"mm\"");
}

TrajectorySource parseSurrogate(ObjectReader& r, const TrajectoryContext& context) {
  SurrogateSourceSpec s;
  s.file = filePath(r, context);
  s.options.axis = poseAxis(r, "axis", "z");
  const bool rotational = s.options.axis >= kRoll;
  s.options.value_unit = surrogateValueUnit(r, rotational);
  if (s.options.value_unit.empty()) {
    s.options.gain = coordinateValue(r, "gain", rotational, rotational ? kDeg : 1.0);
  } else {
    // The unit converts the signal; the gain is left a plain factor (calibration, sign).
    if (r.has("gain_deg"))
      fail(r.at("gain_deg"), "with value_unit the gain is a plain factor", *r.optional("gain_deg"), "\"gain\"");
    s.options.gain = r.number("gain", 1.0, anyNumber());
  }
  s.options.offset = coordinateValue(r, "offset", rotational, 0.0);
  static constexpr std::array<std::string_view, 2> kTime{"s", "ms"};
  s.options.time_unit = r.choice("time_unit", "s", kTime);
  parseSurrogateColumns(r, s.options.columns);
  parseTraceTable(r, s.options.columns);
  return s;
}

LiftSegment parseLiftSegment(ObjectReader g, double& roll, double& pitch) {
  if (g.has("hold") == g.has("move_to"))
    failWithout(g.location(), "a segment is a move or a hold", "exactly one of \"move_to\" and \"hold\"");
  if (g.has("hold")) {
    LiftHold hold{g.number("hold", closedRange(0.0, 1e6, "s"))};
    g.finish();
    return hold;
  }
  LiftMove move;
  move.height = g.number("move_to", anyNumber("m"));
  move.speed = g.number("speed", positive("m/s"));
  move.acceleration = g.number("acceleration", move.acceleration, positive("m/s^2"));
  move.jerk = g.number("jerk", 0.0, nonNegative("m/s^3"));
  // Angles carry over from the previous segment unless the move changes them.
  move.roll = roll = g.angleDeg("roll_deg", roll / kDeg, closedRange(-90, 90, "deg"));
  move.pitch = pitch = g.angleDeg("pitch_deg", pitch / kDeg, closedRange(-90, 90, "deg"));
  g.finish();
  return move;
}

TrajectorySource parseLiftProfile(ObjectReader& r, const TrajectoryContext& context) {
  if (context.model.family != Family::Rss3Lift)
    failWithout(r.at("type"),
                "lift profiles drive the 3-RSS lift only, this platform is \"" +
                    std::string(familyName(context.model.family)) + "\"",
                "a platform of family \"rss3_lift\"");
  LiftProfileSourceSpec s;
  s.profile.start_height = r.number("start_height", 0.0, anyNumber("m"));
  s.profile.start_roll = r.angleDeg("start_roll_deg", 0.0, closedRange(-90, 90, "deg"));
  s.profile.start_pitch = r.angleDeg("start_pitch_deg", 0.0, closedRange(-90, 90, "deg"));
  const json& segments = requireArray(r.required("segments", "an array of segments"), r.at("segments"), 1, kUnbounded,
                                      "segments {\"move_to\", \"speed\", ...} or {\"hold\"}");
  double roll = s.profile.start_roll, pitch = s.profile.start_pitch;
  for (std::size_t k = 0; k < segments.size(); ++k)
    s.profile.segments.push_back(parseLiftSegment(ObjectReader(segments[k], r.at("segments").child(k)), roll, pitch));
  s.rate_hz = rate(r, 1000.0);
  checkLiftPlan(r.at("segments"), s.profile, s.rate_hz);
  return s;
}

TrajectorySource parseLiftTest(ObjectReader& r, const TrajectoryContext& context) {
  if (context.model.family != Family::Rss3Lift)
    failWithout(r.at("type"), "the paper 002 tests drive the 3-RSS lift only", "a platform of family \"rss3_lift\"");
  Paper002Options o;
  const int test = r.integer("test", 1, 6);
  const int speed_index = r.integer("speed_index", 1, 3);
  const double speed = r.number("speed", positive("m/s"));
  o.low = r.number("low", o.low, anyNumber("m"));
  o.high = r.number("high", o.high, anyNumber("m"));
  if (!(o.high > o.low))
    fail(r.at("high"), "must exceed low (" + formatNumber(o.low) + " m)", o.high, "a larger height");
  o.acceleration = r.number("acceleration", o.acceleration, positive("m/s^2"));
  o.jerk = r.number("jerk", 0.0, nonNegative("m/s^3"));
  for (const char* key : {"tilt_roll_deg", "tilt_pitch_deg"})
    if (test < 5 && r.has(key))
      fail(r.at(key), "only the tilted tests 5 and 6 are tilted", *r.optional(key),
           "no tilt for test " + std::to_string(test));
  o.tilt_roll = r.angleDeg("tilt_roll_deg", o.tilt_roll / kDeg, closedRange(-90, 90, "deg"));
  o.tilt_pitch = r.angleDeg("tilt_pitch_deg", o.tilt_pitch / kDeg, closedRange(-90, 90, "deg"));
  o.hold_before = r.number("hold_before", o.hold_before, closedRange(0.0, 1e6, "s"));
  o.hold_after = r.number("hold_after", o.hold_after, closedRange(0.0, 1e6, "s"));
  LiftProfileSourceSpec s;
  s.rate_hz = rate(r, 1000.0);
  checkedAt(r.location(), [&] {
    const Paper002Test run = paper002Test(test, speed_index, speed, o);
    s.profile = run.profile;
    s.loaded = run.loaded;
  });
  checkLiftPlan(r.location(), s.profile, s.rate_hz);
  s.paper002_test = test;
  s.paper002_speed_index = speed_index;
  s.paper002_speed = speed;
  return s;
}

TestSignal parseSignal(ObjectReader& r, bool rotational) {
  static constexpr std::array<std::string_view, 3> kSignals{"sine", "chirp", "step"};
  const std::string kind = r.choice("signal", kSignals);
  if (kind == "sine") {
    SineSignal s;
    s.amplitude = coordinateValue(r, "amplitude", rotational, 0.0);
    s.frequency = r.number("frequency", 1.0, nonNegative("Hz"));
    s.phase = r.angleDeg("phase_deg", 0.0, closedRange(-360, 360, "deg"));
    s.offset = coordinateValue(r, "offset", rotational, 0.0);
    return s;
  }
  if (kind == "chirp") {
    ChirpSignal s;
    s.amplitude = coordinateValue(r, "amplitude", rotational, 0.0);
    s.f0 = r.number("f0", 0.1, nonNegative("Hz"));
    s.f1 = r.number("f1", 1.0, nonNegative("Hz"));
    s.sweep_time = r.number("sweep_time", positive("s"));
    s.phase = r.angleDeg("phase_deg", 0.0, closedRange(-360, 360, "deg"));
    s.offset = coordinateValue(r, "offset", rotational, 0.0);
    return s;
  }
  StepSignal s;
  s.time = r.number("time", 0.0, nonNegative("s"));
  s.height = coordinateValue(r, "height", rotational, 0.0);
  s.ramp_time = r.number("ramp_time", 0.0, nonNegative("s"));
  return s;
}

TrajectorySource parseTestSignal(ObjectReader& r, const TrajectoryContext& context) {
  TestSignalSourceSpec s;
  if (r.has("axis") == r.has("actuator"))
    failWithout(r.at("axis"), r.has("axis") ? "axis and actuator are alternatives" : "missing target",
                "exactly one of \"axis\" (x, y, z, roll, pitch, yaw) and \"actuator\" (1.." +
                    std::to_string(context.model.legCount()) + ")");
  bool rotational = false;
  if (r.has("axis")) {
    s.target = TestSignalSourceSpec::Target::PoseAxis;
    s.index = poseAxis(r, "axis", "z");
    rotational = s.index >= kRoll;
  } else {
    s.target = TestSignalSourceSpec::Target::Actuator;
    s.index = r.integer("actuator", 1, context.model.legCount()) - 1;
    rotational = context.model.isRotary();
  }
  s.signal = parseSignal(r, rotational);
  s.sampling.duration = r.number("duration", closedRange(0.0, 1e6, "s"));
  s.sampling.rate = rate(r, 1000.0);
  requireSampledWithinLimit(r, s.sampling.duration, s.sampling.rate);
  checkedAt(r.location(), [&] { validateTestSignal(s.signal); });
  return s;
}

using SourceParser = TrajectorySource (*)(ObjectReader&, const TrajectoryContext&);

const std::map<std::string, SourceParser>& sourceTypes() {
  static const std::map<std::string, SourceParser> types{
      {"breathing_model", parseBreathing}, {"markers", parseMarkers},          {"pose_trace", parsePoseTrace},
      {"surrogate", parseSurrogate},       {"lift_profile", parseLiftProfile}, {"lift_test", parseLiftTest},
      {"test_signal", parseTestSignal}};
  return types;
}

// --- Conditioning and plan -------------------------------------------------------------

ConditioningStep parseStep(ObjectReader s) {
  static constexpr std::array<std::string_view, 6> kSteps{"resample",     "low_pass", "remove_mean",
                                                          "remove_trend", "crop",     "scale_to_fit"};
  const std::string kind = s.choice("step", kSteps);
  ConditioningStep step;
  if (kind == "resample") {
    step = ResampleStep{s.number("rate", halfOpenRange(0.0, 1e6, "Hz"))};
  } else if (kind == "low_pass") {
    LowPassStep p;
    p.cutoff_hz = s.number("cutoff", positive("Hz"));
    p.order = s.integer("order", 2, 2, 8);
    if (p.order % 2 != 0) fail(s.at("order"), "odd filter order", p.order, "an even order 2, 4, 6 or 8");
    step = p;
  } else if (kind == "remove_mean") {
    step = RemoveMeanStep{};
  } else if (kind == "remove_trend") {
    step = RemoveTrendStep{};
  } else if (kind == "crop") {
    CropStep c;
    c.begin = s.number("begin", anyNumber("s"));
    c.end = s.number("end", anyNumber("s"));
    if (!(c.end > c.begin))
      fail(s.at("end"), "must exceed begin (" + formatNumber(c.begin) + " s)", c.end, "a later time");
    c.rebase_time = s.boolean("rebase_time", true);
    step = c;
  } else {
    step = ScaleToFitStep{s.number("margin", 0.05, closedRange(0.0, 10.0))};
  }
  s.finish();
  return step;
}

JointPlanSpec parseJointPlan(ObjectReader p) {
  JointPlanSpec plan;
  plan.knot_interval = p.number("knot_interval", plan.knot_interval, positive("s"));
  plan.rate_hz = p.number("rate", plan.rate_hz, halfOpenRange(0.0, 1e6, "Hz"));
  p.finish();
  return plan;
}

}  // namespace

std::vector<TrajectorySpec> parseTrajectories(const json& trajectories, const Location& at, const Model& model,
                                              const std::filesystem::path& base_dir) {
  requireArray(trajectories, at, 0, kUnbounded, "trajectory objects {\"name\", \"type\", ...}");
  const TrajectoryContext context{model, base_dir};
  std::vector<TrajectorySpec> specs;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    ObjectReader r(trajectories[i], at.child(i));
    TrajectorySpec spec;
    spec.defined_in = at.source;
    spec.pointer = at.child(i).pointer;
    spec.name = readUniqueName(r, at, i, names, "trajectory");
    spec.type = r.string("type");
    const auto parser = sourceTypes().find(spec.type);
    if (parser == sourceTypes().end())
      fail(r.at("type"), "unknown trajectory type", spec.type, oneOfKeys(sourceTypes()));
    spec.source = parser->second(r, context);
    if (auto* lift = std::get_if<LiftProfileSourceSpec>(&spec.source); lift && lift->profile.name.empty())
      lift->profile.name = spec.name;
    if (const json* steps = r.optional("conditioning")) {
      requireArray(*steps, r.at("conditioning"), 0, kUnbounded, "steps {\"step\": \"resample\", ...}");
      for (std::size_t k = 0; k < steps->size(); ++k)
        spec.conditioning.push_back(parseStep(ObjectReader((*steps)[k], r.at("conditioning").child(k))));
    }
    if (auto plan = r.optionalObject("joint_plan")) spec.joint_plan = parseJointPlan(*plan);
    static constexpr std::array<std::string_view, 2> kMissing{"error", "skip"};
    const bool has_file = !trajectorySourceFile(spec).empty();
    if (r.has("if_missing") && !has_file)
      fail(r.at("if_missing"), "only file sources can be missing", *r.optional("if_missing"),
           "no \"if_missing\" for type \"" + spec.type + "\"");
    spec.skip_if_missing = r.choice("if_missing", "error", kMissing) == "skip";
    r.finish();
    specs.push_back(std::move(spec));
  }
  return specs;
}

}  // namespace stewart::project_detail
