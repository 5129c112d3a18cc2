#pragma once
// Leg layouts generated from a few design parameters (internal to
// engine/project). Pure geometry: the project parser validates the inputs and
// turns failures into messages that name the JSON field.

#include <optional>
#include <vector>

#include "engine/model/model.hpp"

namespace stewart::project_detail {

// 6-UPS hexapod with joints in three pairs on each ring. Angles in radians.
// Base pair j is centred at 120j deg, platform pair j at 120j + 60 deg; leg 2j
// joins base angle 120j - a_b/2 to platform angle 120j - 60 + a_p/2, leg 2j+1
// joins 120j + a_b/2 to 120j + 60 - a_p/2 (plus the rotation offsets).
struct HexapodLayout {
  double base_radius = 0.0;
  double platform_radius = 0.0;
  double base_pair_angle = 0.0;        // a_b, spacing within a base joint pair
  double platform_pair_angle = 0.0;    // a_p
  double base_joint_height = 0.0;      // z of the base joints in the base frame
  double platform_joint_height = 0.0;  // z of the platform joints in the platform frame
  double base_rotation = 0.0;
  double platform_rotation = 0.0;
};
std::vector<Leg> hexapodLegs(const HexapodLayout& layout);

// 6-RSS in the style of paper 001, Table I. Servo pivots in pairs centred at
// 120j deg, platform joints in pairs centred at 120j deg + platform_rotation;
// the two cranks of a pair point away from each other (crank_u tangential,
// crank_v = +z). The servo shaft height is derived so that every crank sits at
// home_crank_angle when the platform is at (0, 0, home_height, 0, 0, 0).
struct Rss6Layout {
  double base_radius = 0.0;
  double platform_radius = 0.0;
  double base_side_length = 0.0;      // distance between the two pivots of a pair
  double platform_side_length = 0.0;  // distance between the two platform joints of a pair
  double platform_rotation = 0.0;
  double crank_length = 0.0;
  double rod_length = 0.0;
  double home_height = 0.0;
  double home_crank_angle = 0.0;
};
struct Rss6Geometry {
  std::vector<Leg> legs;      // crank_branch chosen to reproduce the home crank angle
  double servo_height = 0.0;  // z of every pivot in the base frame
  // Horizontal distance from a crank tip at the home angle to its platform
  // joint at home: the rod must be at least this long.
  double horizontal_reach = 0.0;
  bool rod_reaches = true;  // false: servo_height and crank_branch are meaningless
};
Rss6Geometry rss6Legs(const Rss6Layout& layout);

// 3-RSS lift of paper 002: arm pivots at 0/120/240 deg, each arm turning in the
// vertical plane through its pivot (axis tangential, so pivot 1 turns about y),
// platform joints at the same angles on an equilateral triangle.
struct LiftLayout {
  double pivot_radius = 0.0;
  double pivot_height = 0.0;
  double arm_length = 0.0;
  double rod_length = 0.0;
  double platform_radius = 0.0;        // circumradius of the platform joint triangle
  double platform_joint_height = 0.0;  // z of the platform joints in the platform frame
  bool arms_inward = true;             // crank_u points towards the centre (else outwards)
};
std::vector<Leg> liftLegs(const LiftLayout& layout);  // crank_branch left at +1

// Crank angle [rad, wrapped to (-pi, pi]] at which rotary leg `leg` reaches the
// base-frame point P on the given branch; nullopt if the rod cannot close.
std::optional<double> crankAngle(const Leg& leg, const Vec3& P, int branch);

// Sets the joint neutral axes of a leg to the leg (prismatic) or rod (rotary)
// direction at the home pose, lower joint to upper joint: the lower axis in
// the base frame (prismatic) or the crank frame turned to q_home (rotary), the
// upper axis in the platform frame.
void setNeutralJointAxes(Leg& leg, bool rotary, const Pose& home, double q_home);

// Actuator coordinate of a leg at a pose: leg length (prismatic) or crank
// angle on the leg's branch (rotary); nullopt if a rotary leg cannot close.
std::optional<double> actuatorAt(const Leg& leg, bool rotary, const Pose& pose);

}  // namespace stewart::project_detail
