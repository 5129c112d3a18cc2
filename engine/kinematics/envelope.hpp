#pragma once
// The platform's motion envelope about home, as motion-system vendors state
// it per degree of freedom, singly (the other coordinates at home):
//   excursion     the largest move of one pose coordinate from home, each way,
//                 within every limit inverseKinematics checks (stroke or
//                 actuator angle, joint cones, reachability), found by marching
//                 out from home and bisecting the first step that fails;
//   velocity      the largest rate of that coordinate at home that keeps every
//                 actuator within its velocity limit: min_i v_i / |J_ic|, J the
//                 Jacobian of actuator coordinates by pose coordinates;
//   acceleration  the same with the acceleration limits, from rest (at zero
//                 velocity the actuators' accelerations are J times the pose's).
// The model's motion limits (MotionLimits) count as limits too: a pose range
// or the condition bound can end an excursion, and a Cartesian rate limit
// below the actuators' caps the rate.
// Units: m, m/s, m/s^2 for x y z; rad, rad/s, rad/s^2 for roll pitch yaw
// (Euler-angle rates; at home they are the angular velocity's components).

#include <limits>
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace stewart {

struct DofEnvelope {
  int coordinate = 0;                // 0..5: x y z roll pitch yaw
  double min = 0.0, max = 0.0;       // excursion from home (min <= 0 <= max)
  std::string min_limit, max_limit;  // what ends it, e.g. "leg 3 stroke max"; "search bound" if nothing did
  double max_velocity = 0.0;         // at home; infinity if nothing limits it
  int velocity_actuator = -1;        // 0-based, the actuator that limits it (-1: none, or the motion limit)
  std::string velocity_limit;        // what limits it: "leg 3", "yaw motion limit" or "none"
  double max_acceleration = 0.0;     // at home, from rest
  int acceleration_actuator = -1;
  std::string acceleration_limit;
  // Combined (engine/optimization/combined_envelope.hpp): the excursion with
  // the other coordinates free, each way, the pose there and what ends it
  // (the limits active there, e.g. "leg 2 stroke max, leg 5 upper joint
  // cone"). NaN until computed.
  double combined_min = std::numeric_limits<double>::quiet_NaN();
  double combined_max = std::numeric_limits<double>::quiet_NaN();
  Pose combined_min_pose = Pose::Zero(), combined_max_pose = Pose::Zero();
  std::string combined_min_limit, combined_max_limit;
};

struct MotionEnvelope {
  std::vector<DofEnvelope> dofs;    // the model's free coordinates, in order
  double condition_number = 0.0;    // of the homogenised Jacobian at home
  bool combined_available = false;  // DofEnvelope::combined_* computed
  std::string combined_reason;      // why not, when not
};

// Throws InputError if the home pose is not within the limits (there is no
// envelope to speak of). `tolerance` is the bisection's width (m and rad).
// mechanical = true: the envelope of the mechanism alone, the model's motion
// limits set aside (what the actuators and joints allow).
MotionEnvelope motionEnvelope(const Model& model, double tolerance = 1e-7, bool mechanical = false);

}  // namespace stewart
