// `stewart envelope PROJECT [--json] [--mechanical]`: the platform's motion envelope about
// home per degree of freedom, as motion-system vendors tabulate it:
// excursion each way, velocity and acceleration at home, and what limits each
// (engine/kinematics/envelope.hpp).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "app/cli/cli_common.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/envelope.hpp"
#include "engine/optimization/combined_envelope.hpp"

namespace stewart::cli {
namespace {

struct EnvelopeOptions {
  std::string project;
  bool json = false;
  bool mechanical = false;
  std::vector<std::string> overrides;
};

std::string envelopeText(const Project& project, const MotionEnvelope& e, bool mechanical) {
  std::string text = fmt::format(
      "{} envelope of '{}' about home (one degree of freedom at a time, the others at home;\n"
      "velocity and acceleration at home from the actuators' limits{})\n",
      mechanical ? "mechanical motion" : "motion", project.name,
      mechanical || !project.model.motion_limits.any() ? "" : " and the motion limits");
  std::size_t width = 10;  // of the "limited by" column
  for (const DofEnvelope& d : e.dofs) width = std::max(width, d.min_limit.size() + 3 + d.max_limit.size());
  text += fmt::format("  {:<6} {:<4} {:>9} {:>9}   {:<{}}   {:>9} {:<18} {:>12} {}\n", "dof", "unit", "min", "max",
                      "limited by (min / max)", width, "velocity", "limited by", "acceleration", "limited by");
  for (const DofEnvelope& d : e.dofs) {
    const bool angle = d.coordinate >= 3;
    const double scale = angle ? 180.0 / std::numbers::pi : 1000.0;
    const std::string unit = angle ? "deg" : "mm";
    text += fmt::format("  {:<6} {:<4} {:>9.4g} {:>9.4g}   {:<{}}   {:>9.4g} {:<18} {:>12.4g} {}\n",
                        poseCoordinateName(d.coordinate), unit, d.min * scale, d.max * scale,
                        d.min_limit + " / " + d.max_limit, width, d.max_velocity * scale, d.velocity_limit,
                        d.max_acceleration * scale, d.acceleration_limit);
  }
  text += fmt::format(
      "  (velocity in mm/s or deg/s, acceleration in mm/s^2 or deg/s^2; Jacobian condition number at "
      "home {:.3g})\n",
      e.condition_number);
  if (!e.combined_available) return text + fmt::format("combined excursions: none ({})\n", e.combined_reason);
  text += "combined excursions (the other coordinates free, each way; what ends each):\n";
  text += fmt::format("  {:<6} {:<4} {:>9} {:>9}   {}\n", "dof", "unit", "min", "max", "limited by (min / max)");
  for (const DofEnvelope& d : e.dofs) {
    const bool angle = d.coordinate >= 3;
    const double scale = angle ? 180.0 / std::numbers::pi : 1000.0;
    text += fmt::format("  {:<6} {:<4} {:>9.4g} {:>9.4g}   {} / {}\n", poseCoordinateName(d.coordinate),
                        angle ? "deg" : "mm", d.combined_min * scale, d.combined_max * scale, d.combined_min_limit,
                        d.combined_max_limit);
  }
  return text;
}

int runEnvelope(const EnvelopeOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  MotionEnvelope envelope = motionEnvelope(project.model, 1e-7, o.mechanical);
  addCombinedExcursions(project.model, o.mechanical, envelope);
  if (o.json)
    printJson({{"project", project.name},
               {"about", "home, one degree of freedom at a time, the others at home"},
               {"mechanical", o.mechanical},
               {"condition_number_at_home", envelope.condition_number},
               {"combined_available", envelope.combined_available},
               {"combined_reason", envelope.combined_reason},
               {"dofs", envelopeDofsJson(envelope)}});
  else
    fmt::print("{}", envelopeText(project, envelope, o.mechanical));
  return kExitOk;
}

}  // namespace

Command addEnvelopeCommand(CLI::App& root) {
  auto options = std::make_shared<EnvelopeOptions>();
  CLI::App* app = root.add_subcommand(
      "envelope", "The motion envelope about home per degree of freedom: excursion, velocity, acceleration");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_flag("--json", options->json, "Print JSON (SI units: m, rad, per s, per s^2) instead of the table");
  app->add_flag("--mechanical", options->mechanical,
                "The mechanism's own envelope: the project's motion limits (platform.motion_limits) set aside");
  addOverrideOption(*app, options->overrides);
  app->footer(
      "Excursions are found by marching out from home and bisecting to 1e-7 m or rad, within every limit that "
      "`stewart ik` checks (the motion limits' ranges and condition bound included); velocities and accelerations "
      "are the largest rates of one coordinate at home that keep every actuator, and the motion limits, within "
      "their limits. Combined excursions (6-UPS hexapods) let the other five coordinates take any values within "
      "the limits: each is solved by Ipopt from 16 starts and verified by the inverse kinematics.\nExit codes: 0 "
      "computed, 2 bad input (or a home pose outside the limits).");
  return {app, [options] { return runEnvelope(*options); }};
}

}  // namespace stewart::cli
