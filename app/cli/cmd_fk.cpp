// `stewart fk PROJECT --actuators "a1 ... an"`: forward kinematics by Newton's
// method from a guess, or every assembly mode with --all.

#include <fmt/format.h>

#include <limits>
#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart::cli {
namespace {

struct FkOptionsCli {
  std::string project;
  std::string actuators;
  std::string guess;
  bool all = false;
  bool degrees = false;
  int seeds = AssemblyModeOptions{}.seeds;
  std::vector<std::string> overrides;
};

VecN actuatorsFromOptions(const Model& model, const FkOptionsCli& options) {
  if (options.actuators.empty()) throw InputError("fk: --actuators \"a1 ... an\" is required");
  const int n = model.legCount();
  std::string meaning;
  for (int i = 1; i <= n; ++i) meaning += fmt::format("{}q{}", i > 1 ? " " : "", i);
  meaning += model.isRotary() ? (options.degrees ? " crank angles [deg]" : " crank angles [rad]") : " leg lengths [m]";
  const std::vector<double> values = parseNumbers(options.actuators, "--actuators", n, meaning);
  VecN q(n);
  for (int i = 0; i < n; ++i) q[i] = model.isRotary() && options.degrees ? degToRad(values[i]) : values[i];
  return q;
}

Pose guessFromOptions(const Model& model, const FkOptionsCli& options) {
  if (options.guess.empty()) return model.home;
  const std::vector<double> v =
      parseNumbers(options.guess, "--guess", 6,
                   options.degrees ? "x y z [m] roll pitch yaw [deg]" : "x y z [m] roll pitch yaw [rad]");
  Pose guess = makePose(v[0], v[1], v[2], v[3], v[4], v[5]);
  if (options.degrees)
    for (int c = kRoll; c <= kYaw; ++c) guess[c] = degToRad(guess[c]);
  return guess;
}

int runFk(const FkOptionsCli& options) {
  if (options.all) requireWithinLimit(assemblySeeds(), options.seeds, "--seeds", "");
  const Project project = loadProjectChecked(options.project, options.overrides);
  const Model& model = project.model;
  const VecN q = actuatorsFromOptions(model, options);
  const Pose guess = guessFromOptions(model, options);

  const FkResult fk = forwardKinematics(model, q, guess);
  const bool converged = fk.status == FkStatus::Converged;
  nlohmann::json out = {{"project", project.name},     {"guess", poseToJson(guess)},
                        {"pose", poseToJson(fk.pose)}, {"status", fkStatusName(fk.status)},
                        {"converged", converged},      {"iterations", fk.iterations},
                        {"residual_m", fk.residual}};
  if (converged) out["within_limits"] = inverseKinematics(model, fk.pose).withinLimits();
  bool any_pose = converged;
  if (options.all) {
    AssemblyModeOptions mode_options;
    mode_options.seeds = options.seeds;
    const std::vector<AssemblyMode> modes = allAssemblyModes(model, q, mode_options);
    nlohmann::json list = nlohmann::json::array();
    for (const AssemblyMode& m : modes)
      list.push_back({{"pose", poseToJson(m.pose)}, {"residual_m", m.residual}, {"within_limits", m.within_limits}});
    out["assembly_modes"] = list;
    out["count"] = modes.size();
    any_pose = any_pose || !modes.empty();
  }
  printJson(out);
  return any_pose ? kExitOk : kExitFailed;
}

}  // namespace

Command addFkCommand(CLI::App& root) {
  auto options = std::make_shared<FkOptionsCli>();
  CLI::App* app = root.add_subcommand("fk", "Forward kinematics: the pose for given actuator values (JSON)");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_option("--actuators", options->actuators,
                  "Actuator values \"a1 ... an\": leg lengths [m] or crank angles [rad] (deg with --degrees)")
      ->required()
      ->type_name("\"A1 ... AN\"");
  app->add_option("--guess", options->guess, "Start pose \"x y z roll pitch yaw\" (default: the home pose)")
      ->type_name("\"X Y Z R P Y\"");
  app->add_flag("--all", options->all, "Also list every assembly mode found (seeded Newton solves)");
  app->add_option("--seeds", options->seeds, "Number of seeded solves for --all (at most 1e6)")
      ->check(wholeIn(1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  app->add_flag("--degrees", options->degrees, "Crank angles and guess angles are in degrees");
  addOverrideOption(*app, options->overrides);
  app->footer("Exit codes: 0 a pose was found, 1 no converged pose, 2 bad input.");
  return {app, [options] { return runFk(*options); }};
}

}  // namespace stewart::cli
