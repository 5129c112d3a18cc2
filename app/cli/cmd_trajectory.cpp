// `stewart trajectory PROJECT [--source NAME] [--out FILE.csv]`: builds one of
// the project's trajectories (source, conditioning, joint plan), checks it
// against the platform's limits and prints a JSON summary; --out writes the
// poses and actuator values. A report: limit violations do not change the exit
// code unless --fail-on-violation is given.

#include <fmt/format.h>

#include <memory>
#include <system_error>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report.hpp"
#include "engine/jobs/trajectory_report.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart::cli {
namespace {

struct TrajectoryOptions {
  std::string project;
  std::string source;
  std::string out;
  bool list = false;
  bool fail_on_violation = false;
  bool json = false;
  int max_reports = 8;
  std::vector<std::string> overrides;
};

nlohmann::json listing(const Project& project) {
  nlohmann::json list = nlohmann::json::array();
  for (const TrajectorySpec& t : project.trajectories) {
    nlohmann::json entry = {{"name", t.name}, {"type", t.type}};
    const std::filesystem::path& file = trajectorySourceFile(t);
    if (!file.empty()) {
      std::error_code ec;
      entry["file"] = file.string();
      entry["file_present"] = std::filesystem::exists(file, ec);
    }
    list.push_back(entry);
  }
  return {{"project", project.name}, {"trajectories", list}};
}

// A value in SI shown as in the tables: m -> mm, rad -> deg (also in rates).
std::pair<double, std::string> displayUnit(double value, const std::string& unit) {
  if (unit.rfind("rad", 0) == 0) return {value * 180.0 / 3.14159265358979323846, "deg" + unit.substr(3)};
  if (unit.rfind("m", 0) == 0) return {value * 1000.0, "mm" + unit.substr(1)};
  return {value, unit};
}

// Human-readable summary drawn from the same JSON the --json option prints.
std::string textSummary(const nlohmann::json& s, const Model& model) {
  std::string text = fmt::format("trajectory '{}' ({}) on '{}'\n", s["trajectory"].get<std::string>(),
                                 s["type"].get<std::string>(), s["project"].get<std::string>());
  text += fmt::format("  origin     {}\n", s["origin"].get<std::string>());
  text += fmt::format("  samples    {} over {:.6g} s from t = {:.6g} s, {:.6g} Hz{}\n", s["samples"].get<int>(),
                      s["duration_s"].get<double>(), s["start_s"].get<double>(), s["rate_hz"].get<double>(),
                      s["uniform_sampling"].get<bool>() ? "" : " on average (non-uniform)");
  for (const auto& note : s["notes"]) text += fmt::format("  note       {}\n", note.get<std::string>());
  text += "  range      axis       min        max       span\n";
  for (const char* axis : {"x", "y", "z", "roll", "pitch", "yaw"}) {
    const bool angle = std::string(axis) == "roll" || std::string(axis) == "pitch" || std::string(axis) == "yaw";
    const auto& r = s["range"][std::string(axis) + (angle ? "_deg" : "_m")];
    const double scale = angle ? 1.0 : 1000.0;
    text += fmt::format("             {:<5} {:>10.4f} {:>10.4f} {:>10.4f} {}\n", axis, r["min"].get<double>() * scale,
                        r["max"].get<double>() * scale, r["span"].get<double>() * scale, angle ? "deg" : "mm");
  }
  const bool rotary = model.isRotary();
  const double q_scale = rotary ? 180.0 / 3.14159265358979323846 : 1000.0;
  const std::string unit = rotary ? "deg" : "mm";
  text += fmt::format("  actuators  #     min [{0}]    max [{0}]  |v| [{0}/s]  |a| [{0}/s^2]\n", unit);
  const std::string suffix = model.actuatorUnit();
  for (const auto& a : s["actuators"]) {
    const auto value = [&](const std::string& key) {
      return a[key].is_number() ? fmt::format("{:>10.3f}", a[key].get<double>() * q_scale) : fmt::format("{:>10}", "-");
    };
    text += fmt::format("             {:<3} {} {} {} {}\n", a["actuator"].get<int>(), value("min_" + suffix),
                        value("max_" + suffix), value("peak_velocity_" + suffix + "_per_s"),
                        value("peak_acceleration_" + suffix + "_per_s2"));
  }
  const auto& limits = s["limits"];
  text += fmt::format("  limits     {}\n", limits["within_limits"].get<bool>() ? "within every limit" : "VIOLATED");
  for (const auto& [kind, entry] : limits["kinds"].items()) {
    if (kind == "unreachable" && entry["violating_samples"].get<int>() > 0)
      text += fmt::format("             {:<13} {} samples where a leg cannot close\n", kind,
                          entry["violating_samples"].get<int>());
    for (const auto& [key, value] : entry.items()) {
      if (key.rfind("worst_margin_", 0) != 0 || !value.is_number()) continue;
      const auto [margin, margin_unit] = displayUnit(value.get<double>(), unitFromSuffix(key.substr(13)));
      text +=
          fmt::format("             {:<13} worst margin {:.6g} {} (actuator {}, t = {:.6g} s), {} violating samples\n",
                      kind, margin, margin_unit, entry["actuator"].get<int>(), entry["at_time_s"].get<double>(),
                      entry["violating_samples"].get<int>());
    }
  }
  for (const auto& [key, entry] : limits["motion_limits"].items()) {
    if (!entry["worst_margin"].is_number()) continue;
    const std::string entry_unit = entry["unit"].get<std::string>();
    const auto [margin, margin_unit] = entry_unit == "1"
                                           ? std::pair<double, std::string>{entry["worst_margin"].get<double>(), ""}
                                           : displayUnit(entry["worst_margin"].get<double>(), entry_unit);
    text += fmt::format("             {:<18} worst margin {:.6g}{} (t = {:.6g} s), {} violating samples\n", key, margin,
                        margin_unit.empty() ? "" : " " + margin_unit, entry["at_time_s"].get<double>(),
                        entry["violating_samples"].get<int>());
  }
  // The JSON keeps every reported interval; the text shows the first few in time.
  constexpr std::size_t kShown = 10;
  const auto& violations = limits["reported_violations"];
  for (std::size_t k = 0; k < std::min(kShown, violations.size()); ++k)
    text += fmt::format("  violation  {}\n", violations[k].get<std::string>());
  if (violations.size() > kShown)
    text += fmt::format("  violation  ... {} more reported intervals (--json lists them all)\n",
                        violations.size() - kShown);
  if (s.contains("out")) text += fmt::format("  wrote      {}\n", s["out"].get<std::string>());
  return text;
}

const TrajectorySpec& chooseSource(const Project& project, const std::string& name) {
  if (!name.empty()) return findTrajectory(project, name);
  if (project.trajectories.size() == 1) return project.trajectories.front();
  std::string names;
  for (const TrajectorySpec& t : project.trajectories) names += (names.empty() ? "" : ", ") + t.name;
  throw InputError(fmt::format("{}: {} trajectories; choose one with --source NAME: {}", project.path.string(),
                               project.trajectories.size(), names.empty() ? "(none)" : names));
}

int runTrajectory(const TrajectoryOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  if (o.list) {
    printJson(listing(project));
    return kExitOk;
  }
  const TrajectorySpec& spec = chooseSource(project, o.source);
  if (!o.out.empty()) checkOutputPath(project, o.out, "--out");
  if (const auto missing = missingOptionalSource(spec))
    throw InputError(fmt::format("trajectory '{}': {}", spec.name, *missing));
  ProgressLine line("trajectory '" + spec.name + "'");
  const BuiltTrajectory built = buildTrajectory(project.model, spec);
  line.update(0.5);
  const TrajectoryAnalysis analysis = analyzeTrajectory(project.model, built, o.max_reports);
  line.finish();
  nlohmann::json summary = {{"project", project.name}, {"family", familyName(project.model.family)}};
  summary.update(trajectorySummaryJson(project.model, spec, built, analysis));
  if (!o.out.empty()) {
    writeTrajectoryCsv(project.model, built, analysis, o.out);
    summary["out"] = o.out;
  }
  if (o.json)
    printJson(summary);
  else
    fmt::print("{}", textSummary(summary, project.model));
  return o.fail_on_violation && !analysis.summary.withinLimits() ? kExitFailed : kExitOk;
}

}  // namespace

Command addTrajectoryCommand(CLI::App& root) {
  auto options = std::make_shared<TrajectoryOptions>();
  CLI::App* app = root.add_subcommand(
      "trajectory", "Build a project trajectory, check it against the limits, print a summary (JSON), write CSV");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_option("--source", options->source,
                  "Name of the trajectory in the project's \"trajectories\" (default: the only one)")
      ->type_name("NAME");
  app->add_option("--out", options->out,
                  "Write t, pose (m, rad) and actuator position/velocity/acceleration per sample to this CSV")
      ->type_name("FILE.csv");
  app->add_flag("--list", options->list, "List the project's trajectories and whether their files are present");
  app->add_option("--max-reports", options->max_reports,
                  "Violation intervals listed per limit kind and actuator (all are counted)")
      ->check(wholeIn(1, 100000))
      ->type_name("N");
  app->add_flag("--json", options->json,
                "Print the summary as JSON (the fields of the trajectory job's metrics and more)");
  app->add_flag("--fail-on-violation", options->fail_on_violation, "Exit 1 if any sample violates a limit");
  addOverrideOption(*app, options->overrides);
  app->footer(
      "Exit codes: 0 summary printed (even with limit violations, unless --fail-on-violation), 1 limits violated "
      "with --fail-on-violation, 2 bad input (malformed source file, unknown name, missing file).");
  return {app, [options] { return runTrajectory(*options); }};
}

}  // namespace stewart::cli
