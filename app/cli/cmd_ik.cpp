// `stewart ik PROJECT (--pose "x y z roll pitch yaw" | --poses FILE)`: actuator
// values and the limit report of each pose. A report: limit violations do not
// change the exit code.

#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/project/pose_table.hpp"

namespace stewart::cli {
namespace {

struct IkOptions {
  std::string project;
  std::string pose;
  std::string poses_file;
  std::string axes;
  bool degrees = false;
  std::vector<std::string> overrides;
};

PoseTable posesFromOptions(const IkOptions& options) {
  if (options.pose.empty() == options.poses_file.empty())
    throw InputError("ik: give exactly one of --pose \"x y z roll pitch yaw\" and --poses FILE.csv");
  if (!options.poses_file.empty()) {
    if (!std::filesystem::exists(options.poses_file))
      throw InputError(options.poses_file + ": pose table not found (--poses)");
    return readPoseTable(options.poses_file);
  }
  const std::string meaning = options.degrees ? "x y z [m] roll pitch yaw [deg]" : "x y z [m] roll pitch yaw [rad]";
  const std::vector<double> v = parseNumbers(options.pose, "--pose", 6, meaning);
  Pose pose = makePose(v[0], v[1], v[2], v[3], v[4], v[5]);
  if (options.degrees)
    for (int c = kRoll; c <= kYaw; ++c) pose[c] = degToRad(pose[c]);
  return PoseTable{{}, {pose}};
}

int runIk(const IkOptions& options) {
  const Project project = loadProjectChecked(options.project, options.overrides);
  const Model& model = project.model;
  const PoseTable table = posesFromOptions(options);
  const std::vector<double> axes = parseAxisAngles(model, options.axes, options.degrees);
  nlohmann::json results = nlohmann::json::array();
  int within = 0;
  for (std::size_t k = 0; k < table.poses.size(); ++k) {
    const IkResult r = inverseKinematics(model, table.poses[k], axes);
    within += r.withinLimits() ? 1 : 0;
    nlohmann::json entry = {{"index", k}};
    if (!table.times.empty()) entry["t_s"] = table.times[k];
    entry.update(ikResultToJson(model, table.poses[k], r));
    results.push_back(entry);
  }
  printJson({{"project", project.name},
             {"family", familyName(model.family)},
             {"unit", model.actuatorUnit()},
             {"pose_count", table.poses.size()},
             {"within_limits_count", within},
             {"results", results}});
  return kExitOk;
}

}  // namespace

Command addIkCommand(CLI::App& root) {
  auto options = std::make_shared<IkOptions>();
  CLI::App* app = root.add_subcommand("ik", "Inverse kinematics: actuator values and limit report of poses (JSON)");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  auto* pose = app->add_option("--pose", options->pose,
                               "One pose \"x y z roll pitch yaw\": m and rad (deg with --degrees); spaces or commas")
                   ->type_name("\"X Y Z R P Y\"");
  auto* poses = app->add_option("--poses", options->poses_file,
                                "Pose table (CSV, header from t,x,y,z,roll,pitch,yaw with unit suffixes _s _m _mm "
                                "_rad _deg)")
                    ->type_name("FILE");
  pose->excludes(poses);
  app->add_option("--axes", options->axes, "Serial axis angles \"q7 q8\" (rad, deg with --degrees); default 0")
      ->type_name("\"Q7 Q8\"");
  app->add_flag("--degrees", options->degrees, "Angles of --pose and --axes are in degrees");
  addOverrideOption(*app, options->overrides);
  app->footer("Exit codes: 0 report printed (even if limits are violated), 2 bad input.");
  return {app, [options] { return runIk(*options); }};
}

}  // namespace stewart::cli
