// `stewart envelope PROJECT [--json]`: the platform's motion envelope about
// home per degree of freedom, as motion-system vendors tabulate it:
// excursion each way, velocity and acceleration at home, and what limits each
// (engine/kinematics/envelope.hpp).

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "app/cli/cli_common.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/envelope.hpp"

namespace stewart::cli {
namespace {

struct EnvelopeOptions {
  std::string project;
  bool json = false;
  std::vector<std::string> overrides;
};

std::string envelopeText(const Project& project, const MotionEnvelope& e) {
  std::string text = fmt::format(
      "motion envelope of '{}' about home (one degree of freedom at a time, the others at home;\n"
      "velocity and acceleration at home from the actuators' limits)\n",
      project.name);
  text +=
      "  dof      unit   excursion min        max   limited by (min / max)                     velocity  "
      "acceleration\n";
  for (const DofEnvelope& d : e.dofs) {
    const bool angle = d.coordinate >= 3;
    const double scale = angle ? 180.0 / std::numbers::pi : 1000.0;
    const std::string unit = angle ? "deg" : "mm";
    text += fmt::format("  {:<8} {:<6} {:>13.4g} {:>10.4g}   {:<42} {:>8.4g} {:>13.4g}\n",
                        poseCoordinateName(d.coordinate), unit, d.min * scale, d.max * scale,
                        d.min_limit + " / " + d.max_limit, d.max_velocity * scale, d.max_acceleration * scale);
  }
  text += fmt::format(
      "  (velocity in mm/s or deg/s, acceleration in mm/s^2 or deg/s^2; Jacobian condition number at "
      "home {:.3g})\n",
      e.condition_number);
  return text;
}

int runEnvelope(const EnvelopeOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  const MotionEnvelope envelope = motionEnvelope(project.model);
  if (o.json)
    printJson({{"project", project.name},
               {"about", "home, one degree of freedom at a time, the others at home"},
               {"condition_number_at_home", envelope.condition_number},
               {"dofs", envelopeDofsJson(project.model, envelope)}});
  else
    fmt::print("{}", envelopeText(project, envelope));
  return kExitOk;
}

}  // namespace

Command addEnvelopeCommand(CLI::App& root) {
  auto options = std::make_shared<EnvelopeOptions>();
  CLI::App* app = root.add_subcommand(
      "envelope", "The motion envelope about home per degree of freedom: excursion, velocity, acceleration");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_flag("--json", options->json, "Print JSON (SI units: m, rad, per s, per s^2) instead of the table");
  addOverrideOption(*app, options->overrides);
  app->footer(
      "Excursions are found by marching out from home and bisecting to 1e-7 m or rad, within every limit that "
      "`stewart ik` checks; velocities and accelerations are the largest rates of one coordinate at home that keep "
      "every actuator within its limits.\nExit codes: 0 computed, 2 bad input (or a home pose outside the limits).");
  return {app, [options] { return runEnvelope(*options); }};
}

}  // namespace stewart::cli
