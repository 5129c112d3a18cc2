// `stewart workspace PROJECT`: reachable positions at a fixed orientation, or
// reachable orientations at a fixed position, on an automatic grid.

#include <fmt/format.h>

#include <chrono>
#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/workspace.hpp"

namespace stewart::cli {
namespace {

struct WorkspaceOptions {
  std::string project;
  std::string mode = "position";
  std::string orientation;
  std::string position;
  int samples = WorkspaceJobSpec{}.samples_per_axis;
  bool degrees = false;
  std::string out;
  std::vector<std::string> overrides;
};

// The coordinates held fixed: the orientation (position mode) or the position
// (orientation mode); default those of the home pose.
Vec3 fixedCoordinates(const Model& model, const WorkspaceOptions& o, bool position_mode) {
  if (position_mode && !o.position.empty())
    throw InputError("--position applies to --mode orientation; use --orientation with --mode position");
  if (!position_mode && !o.orientation.empty())
    throw InputError("--orientation applies to --mode position; use --position with --mode orientation");
  if (position_mode) {
    if (o.orientation.empty()) return model.home.tail<3>();
    const auto v =
        parseNumbers(o.orientation, "--orientation", 3, o.degrees ? "roll pitch yaw [deg]" : "roll pitch yaw [rad]");
    Vec3 rpy(v[0], v[1], v[2]);
    return o.degrees ? Vec3(rpy * degToRad(1.0)) : rpy;
  }
  if (o.position.empty()) return model.home.head<3>();
  const auto v = parseNumbers(o.position, "--position", 3, "x y z [m]");
  return Vec3(v[0], v[1], v[2]);
}

int runWorkspace(const WorkspaceOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  const Model& model = project.model;
  const bool position_mode = o.mode == "position";
  const auto mode = position_mode ? WorkspaceResult::Mode::Position : WorkspaceResult::Mode::Orientation;
  requireWorkspaceWithinLimit(
      automaticGridPoints(model, mode, o.samples), "--samples",
      fmt::format("{} samples per axis of the {} platform", o.samples, familyName(model.family)));
  const Vec3 fixed = fixedCoordinates(model, o, position_mode);
  if (!o.out.empty()) checkOutputPath(project, o.out, "--out");  // before the work, which may take a while

  const auto start = std::chrono::steady_clock::now();
  const WorkspaceGrid grid = position_mode ? automaticPositionGrid(model, fixed, o.samples)
                                           : automaticOrientationGrid(model, fixed, o.samples);
  ProgressLine line("workspace");
  const WorkspaceProgress progress = [&line](double f) { line.update(f); };
  const WorkspaceResult result = position_mode ? positionWorkspace(model, fixed, grid, progress)
                                               : orientationWorkspace(model, fixed, grid, progress);
  line.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json metrics = nlohmann::json::object(), units = nlohmann::json::object();
  workspaceMetrics(result, metrics, units);
  nlohmann::json out = {{"project", project.name}, {"grid", workspaceGridToJson(result)}};
  out.update(metrics);
  out["units"] = units;
  out["wall_time_s"] = wall;
  if (!o.out.empty()) {
    writeWorkspaceCsv(result, o.out);
    out["csv"] = o.out;
  }
  printJson(out);
  return kExitOk;
}

}  // namespace

Command addWorkspaceCommand(CLI::App& root) {
  auto options = std::make_shared<WorkspaceOptions>();
  CLI::App* app = root.add_subcommand("workspace", "Map the reachable workspace on an automatic grid (JSON summary)");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_option("--mode", options->mode, "position: vary x y z; orientation: vary roll pitch yaw")
      ->check(CLI::IsMember({"position", "orientation"}))
      ->capture_default_str();
  app->add_option("--orientation", options->orientation,
                  "Fixed \"roll pitch yaw\" for --mode position (rad, deg with --degrees); default: home")
      ->type_name("\"R P Y\"");
  app->add_option("--position", options->position, "Fixed \"x y z\" [m] for --mode orientation; default: home")
      ->type_name("\"X Y Z\"");
  app->add_option("--samples", options->samples, "Grid samples per varied axis (at most 1e7 grid points in all)")
      ->check(wholeIn(2, 1001))
      ->capture_default_str();
  app->add_flag("--degrees", options->degrees, "Angles of --orientation are in degrees");
  app->add_option("--out", options->out, "Write the reachable grid points to this CSV file")->type_name("FILE.csv");
  addOverrideOption(*app, options->overrides);
  app->footer("Exit codes: 0 map computed (even if empty), 2 bad input. Progress on stderr only on a terminal.");
  return {app, [options] { return runWorkspace(*options); }};
}

}  // namespace stewart::cli
