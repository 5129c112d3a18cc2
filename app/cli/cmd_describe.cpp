// `stewart describe PROJECT`: the compiled model as JSON, with the derived
// quantities at the home pose (joint positions, leg directions, cones, Jacobian).

#include <memory>
#include <numbers>

#include "app/cli/cli_common.hpp"
#include "engine/jobs/report.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart::cli {
namespace {

using nlohmann::json;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr const char* kCoordinateNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

struct DescribeOptions {
  std::string project;
  std::vector<std::string> overrides;
};

json bodyJson(const RigidBodyInertia& body) {
  return {{"mass_kg", body.mass}, {"com_m", vec3ToJson(body.com)}, {"inertia_kg_m2", mat3ToJson(body.inertia)}};
}

// An angle in rad and deg under "<name>_rad" / "<name>_deg".
void putAngle(json& j, const std::string& name, double radians) {
  j[name + "_rad"] = radians;
  j[name + "_deg"] = radians * kDegPerRad;
}

json limitsJson(const Model& model, const ActuatorLimits& l) {
  const std::string u = model.actuatorUnit();
  json j;
  j["min_" + u] = l.min;
  j["max_" + u] = l.max;
  if (model.isRotary()) {
    j["min_deg"] = l.min * kDegPerRad;
    j["max_deg"] = l.max * kDegPerRad;
  }
  j["max_velocity_" + u + "_per_s"] = l.max_velocity;
  j["max_acceleration_" + u + "_per_s2"] = l.max_acceleration;
  j[model.isRotary() ? "max_torque_N_m" : "max_force_N"] = l.max_force;
  return j;
}

json legInertiaJson(const LegInertia& li) {
  return {{"lower_mass_kg", li.lower_mass},
          {"lower_com_distance_m", li.lower_com_distance},
          {"lower_inertia_kg_m2", li.lower_inertia},
          {"upper_mass_kg", li.upper_mass},
          {"upper_com_distance_m", li.upper_com_distance},
          {"upper_inertia_kg_m2", li.upper_inertia}};
}

// Geometry of one leg at the home pose. q is the home actuator value (NaN if it cannot close).
json legJson(const Model& model, int i, double q, double lower_cone, double upper_cone) {
  const Leg& leg = model.legs[i];
  const Vec3 platform_joint = transformOf(model.home) * leg.platform;
  json j;
  j["leg"] = i + 1;
  j[model.isRotary() ? "crank_pivot_base_frame_m" : "base_joint_base_frame_m"] = vec3ToJson(leg.base);
  j["platform_joint_platform_frame_m"] = vec3ToJson(leg.platform);
  j["platform_joint_home_base_frame_m"] = vec3ToJson(platform_joint);
  if (model.isRotary()) {
    const Vec3 tip = crankTip(leg, q);
    j["crank_axis"] = vec3ToJson(leg.crank_u.cross(leg.crank_v));
    j["crank_u"] = vec3ToJson(leg.crank_u);
    j["crank_v"] = vec3ToJson(leg.crank_v);
    j["crank_length_m"] = leg.crank_length;
    j["rod_length_m"] = leg.rod_length;
    j["crank_branch"] = leg.crank_branch;
    j["crank_tip_home_base_frame_m"] = vec3ToJson(tip);
    j["rod_direction_home"] = vec3ToJson((platform_joint - tip).normalized());
    j["lower_joint_axis_crank_frame"] = vec3ToJson(leg.lower_joint_axis);
  } else {
    j["leg_direction_home"] = vec3ToJson((platform_joint - leg.base).normalized());
    j["lower_joint_axis_base_frame"] = vec3ToJson(leg.lower_joint_axis);
  }
  j["upper_joint_axis_platform_frame"] = vec3ToJson(leg.upper_joint_axis);
  j["actuator_limits"] = limitsJson(model, model.actuator_limits[i]);
  if (model.isRotary()) {
    putAngle(j, "home_crank_angle", q);
  } else {
    j["home_leg_length_m"] = q;
  }
  putAngle(j, "lower_cone_home", lower_cone);
  putAngle(j, "upper_cone_home", upper_cone);
  j["inertia"] = legInertiaJson(model.leg_inertia[i]);
  return j;
}

json serialAxisJson(const Model& model, std::size_t k) {
  const SerialAxis& a = model.serial_axes[k];
  json frame = {{"translation_m", vec3ToJson(a.frame_on_parent.translation())},
                {"rotation", mat3ToJson(a.frame_on_parent.rotation())}};
  const Vec3 rpy = rpyFromRotation(a.frame_on_parent.rotation());
  frame["rpy_rad"] = vec3ToJson(rpy);
  frame["rpy_deg"] = vec3ToJson(rpy * kDegPerRad);
  json j = {{"axis", model.legCount() + static_cast<int>(k) + 1},
            {"name", a.name},
            {"parent", k == 0 ? std::string("platform") : model.serial_axes[k - 1].name},
            {"frame_on_parent", frame},
            {"moving", bodyJson(a.moving)},
            {"motor_inertia_kg_m2", a.motor_inertia},
            {"gear_inertia_kg_m2", a.gear_inertia},
            {"gear_ratio", a.gear_ratio},
            {"reflected_inertia_kg_m2", a.reflectedInertia()},
            {"endless", a.endless},
            {"max_torque_N_m", a.max_torque}};
  if (!a.endless) {
    putAngle(j, "min", a.min);
    putAngle(j, "max", a.max);
  }
  j["max_velocity_rad_per_s"] = a.max_velocity;
  j["max_velocity_deg_per_s"] = a.max_velocity * kDegPerRad;
  j["max_acceleration_rad_per_s2"] = a.max_acceleration;
  j["max_acceleration_deg_per_s2"] = a.max_acceleration * kDegPerRad;
  return j;
}

json liftDriveJson(const LiftDrive& d) {
  return {{"gear_ratio", d.gear_ratio},
          {"efficiency", d.efficiency},
          {"motor_viscous_N_m_s_per_rad", d.motor_viscous},
          {"arm_viscous_N_m_s_per_rad", d.arm_viscous},
          {"breakaway_torque_N_m", d.breakaway_torque},
          {"breakaway_decay_time_s", d.breakaway_decay_time},
          {"motor_max_speed_rad_per_s", d.motor_max_speed},
          {"motor_max_torque_N_m", d.motor_max_torque}};
}

json jacobianJson(const Model& model) {
  const JacobianReport report = analyzeJacobian(model, model.home);
  json rows = json::array();
  for (int r = 0; r < report.jacobian.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < 6; ++c) row.push_back(report.jacobian(r, c));
    rows.push_back(row);
  }
  return {{"condition_number", report.condition_number},
          {"parallel_proximity", report.parallel_proximity},
          {"serial_proximity", report.serial_proximity},
          {"jacobian", rows},
          {"jacobian_layout", "rows: actuators 1..n; columns: twist vx vy vz [m/s] wx wy wz [rad/s], base frame"}};
}

json describeModel(const Project& project) {
  const Model& model = project.model;
  const IkResult home_ik = inverseKinematics(model, model.home);
  VecN lower, upper;
  jointConeAngles(model, model.home, home_ik.actuators, lower, upper);
  json free = json::array();
  for (int c : model.freeCoordinateIndices()) free.push_back(kCoordinateNames[c]);
  json legs = json::array();
  for (int i = 0; i < model.legCount(); ++i)
    legs.push_back(legJson(model, i, home_ik.actuators[i], lower[i], upper[i]));
  json axes = json::array();
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k) axes.push_back(serialAxisJson(model, k));
  json joint_limits;
  putAngle(joint_limits, "lower_cone_max", model.joint_limits.lower_cone_max);
  putAngle(joint_limits, "upper_cone_max", model.joint_limits.upper_cone_max);
  json jobs = json::array();
  for (const JobSpec& job : project.jobs) jobs.push_back({{"name", job.name}, {"kind", job.kind}});

  json d;
  d["name"] = project.name;
  d["description"] = project.description;
  d["project_file"] = project.path.string();
  d["family"] = familyName(model.family);
  d["actuator"] = {{"kind", model.isRotary() ? "rotary" : "prismatic"}, {"unit", model.actuatorUnit()}};
  d["leg_count"] = model.legCount();
  d["dof"] = model.dof();
  d["free_coordinates"] = free;
  d["home"] = poseToJson(model.home);
  d["home_ik"] = ikResultToJson(model, model.home, home_ik);
  d["characteristic_length_m"] = model.characteristic_length;
  d["legs"] = legs;
  d["joint_limits"] = joint_limits;
  d["joint_limits"]["note"] = "0 = not limited";
  d["platform"] = bodyJson(model.platform);
  d["payload"] = bodyJson(model.payload);
  d["serial_axes"] = axes;
  if (!model.serial_axes.empty()) d["cabin"] = bodyJson(model.cabin);
  if (model.lift_drive) d["lift_drive"] = liftDriveJson(*model.lift_drive);
  d["home_jacobian"] = jacobianJson(model);
  d["jobs"] = jobs;
  return d;
}

}  // namespace

Command addDescribeCommand(CLI::App& root) {
  auto options = std::make_shared<DescribeOptions>();
  CLI::App* app =
      root.add_subcommand("describe", "Print the compiled platform model and its home-pose geometry as JSON");
  app->add_option("project", options->project, "Project file (.json)")->required()->type_name("PROJECT");
  addOverrideOption(*app, options->overrides);
  app->footer("Output: JSON on stdout; lengths in m, angles in rad (and *_deg), masses in kg, inertias in kg m^2.");
  return {app, [options] {
            printJson(describeModel(loadProjectChecked(options->project, options->overrides)));
            return kExitOk;
          }};
}

}  // namespace stewart::cli
