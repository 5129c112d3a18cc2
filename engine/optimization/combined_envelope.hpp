#pragma once
// Combined excursions of the motion envelope (a motion-system vendor's
// "combined" column beside the single-DOF one of engine/kinematics/envelope.hpp):
// the largest move of one pose coordinate from home, each way, with the other
// five free to take whatever values help, within every limit that
// inverseKinematics checks for a 6-UPS hexapod: the leg strokes, the joint
// cones, and (unless mechanical) the motion limits' pose ranges and condition
// bound.
//
// Each is a small nonlinear program, max s (p_c - home_c) over the six pose
// coordinates p subject to those limits, solved by Ipopt with exact
// derivatives (pose_derivatives.hpp) from several starts: home, and feasible
// poses of a random scan, the ones that reach furthest and random others.
// The workspace is not convex, so a local solver needs the starts; the best
// feasible end is then pulled back towards its start until the independent
// inverseKinematics check finds every limit held, and that is what is
// reported.

#include <cstdint>

#include "engine/kinematics/envelope.hpp"
#include "engine/model/model.hpp"

namespace stewart {

struct CombinedEnvelopeOptions {
  int starts = 16;          // per coordinate and direction (home among them)
  int scan_samples = 4000;  // random poses tried for the starts
  std::uint64_t seed = 1;
};

// Fills DofEnvelope::combined_* of `envelope` (from motionEnvelope with the
// same `mechanical`). A model other than a 6-leg hexapod with six free
// coordinates gets combined_available = false and the reason.
void addCombinedExcursions(const Model& model, bool mechanical, MotionEnvelope& envelope,
                           const CombinedEnvelopeOptions& options = {});

}  // namespace stewart
