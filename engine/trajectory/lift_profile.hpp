#pragma once
// Heave profiles for the 3-RSS lift (paper 002): moves between heights at a
// speed with acceleration (and optionally jerk) limits, holds, and the return.
//
// A profile is a start state and a list of segments:
//   move_to {height, speed, acceleration, jerk, roll, pitch}: rest to rest to `height`;
//     jerk = 0: trapezoid velocity (acceleration steps between +-a, 0); reaches `speed`
//       only if the distance allows (d >= v^2 / a), else a triangle with peak sqrt(d a);
//     jerk > 0: 7-phase S-curve (jerk +-j, 0): acceleration continuous and bounded by
//       `acceleration`, velocity bounded by `speed`; shorter moves lower the peak
//       acceleration and/or velocity.
//     Roll and pitch ramp with the move: angle = start + (target - start) * progress, where
//     progress in [0, 1] is the fraction of the height change covered (so they share the
//     heave's velocity shape and all three arrive together). A move with no height change
//     has zero duration and SETS roll/pitch (a step): put a tilt change on a real move, or
//     start the profile tilted (start_roll/start_pitch) for runs tilted throughout.
//   hold {duration}: stays put.
// Heights are RELATIVE to a base height given when sampling (the lift's lowest
// operating height): paper 002's "10 mm" and "250 mm" are encoder readings above the
// lowest position, so z = base_height + height. x = y = yaw = 0 (the lift's guidance).
// The continuous profile is exact at segment ends; samples are uniform at the rate, plus
// the final end time, whose sample is the final target exactly.

#include <string>
#include <variant>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

struct LiftMove {
  double height = 0.0;        // m above the base height
  double speed = 0.1;         // m/s, > 0
  double acceleration = 0.5;  // m/s^2, > 0
  double jerk = 0.0;          // m/s^3, 0 = trapezoid
  double roll = 0.0;          // rad at the end of the move
  double pitch = 0.0;         // rad at the end of the move
};

struct LiftHold {
  double duration = 0.0;  // s, >= 0
};

using LiftSegment = std::variant<LiftMove, LiftHold>;

struct LiftProfile {
  std::string name;
  double start_height = 0.0;  // m above the base height
  double start_roll = 0.0;    // rad
  double start_pitch = 0.0;   // rad
  std::vector<LiftSegment> segments;
};

// Heave state of a profile at one instant (z relative to the base height).
struct LiftState {
  double height = 0.0, velocity = 0.0, acceleration = 0.0, jerk = 0.0;
  double roll = 0.0, pitch = 0.0;
};

// A profile turned into timed phases of constant jerk (S-curve) or constant
// acceleration (trapezoid). InputError (naming the profile and segment) for bad limits.
class LiftPlan {
 public:
  explicit LiftPlan(const LiftProfile& profile);

  double duration() const { return end_time_; }
  // Times at which segments end (one per segment).
  const std::vector<double>& segmentEndTimes() const { return segment_ends_; }
  // State at time t (clamped to [0, duration]).
  LiftState evaluate(double t) const;

 private:
  struct Phase {
    double start = 0.0, duration = 0.0;            // s
    double h0 = 0.0, v0 = 0.0, a0 = 0.0, j = 0.0;  // state at the start, jerk
    double move_start = 0.0, move_end = 0.0;       // heights bounding the owning move (progress)
    double roll0 = 0.0, pitch0 = 0.0, roll1 = 0.0, pitch1 = 0.0;
  };
  void addMove(const LiftMove& move, const std::string& where);
  void addHold(const LiftHold& hold, const std::string& where);
  void push(Phase phase);
  static LiftState stateIn(const Phase& phase, double dt);

  std::vector<Phase> phases_;
  std::vector<double> segment_ends_;
  double end_time_ = 0.0;
  LiftState current_;  // state at end_time_ (while building, then the final state)
};

// Refuses (InputError naming `where`) a plan that sampled at `rate` [Hz] would
// exceed trajectorySamples() (engine/core/resource_limits.hpp); the message
// names the longest segment, the usual culprit (a tiny jerk or speed).
void requireLiftSamplesWithinLimit(const LiftPlan& plan, double rate, const std::string& where);

// Samples the profile at `rate` [Hz]: z = base_height + height, roll, pitch; x = y = yaw = 0.
PoseTrajectory sampleLiftProfile(const LiftProfile& profile, double rate, double base_height = 0.0);

// Paper 002's experiment: tests 1..6 at speeds V1 < V2 < V3.
struct Paper002Options {
  double low = 0.010;            // m above the base height (encoder "10 mm")
  double high = 0.250;           // m above the base height (encoder "250 mm")
  double acceleration = 0.5;     // m/s^2 (not given in the paper: an assumption)
  double jerk = 0.0;             // m/s^3, 0 = trapezoid
  double tilt_roll = -0.043633;  // phi of tests 5 and 6 [rad]
  double tilt_pitch = 0.043633;  // theta of tests 5 and 6 [rad]
  double hold_before = 0.5;      // s at rest before the move
  double hold_after = 0.5;       // s at rest after the move
};

struct Paper002Test {
  int test = 1;         // 1..6: unloaded up, unloaded down, loaded up, loaded down, tilted up, tilted down
  int speed_index = 1;  // 1..3 for V1..V3
  bool loaded = false;  // tests 3..6 carry the paper's 40.3 kg payload (put on by project overrides)
  bool up = true;
  LiftProfile profile;  // name "test<n>_<unloaded|loaded|tilted>_<up|down>_V<k>"
};

// One run: test 1..6 at speed index 1..3 (V1..V3, used in the name) with `speed` [m/s].
Paper002Test paper002Test(int test, int speed_index, double speed, const Paper002Options& options = {});

// The 18 runs, ordered test-major (test1 V1, V2, V3, test2 V1, ...). The tilted tests
// hold phi/theta for the whole run (the paper's controlled variables), i.e. start tilted.
std::vector<Paper002Test> paper002Tests(double v1, double v2, double v3, const Paper002Options& options = {});

}  // namespace stewart
