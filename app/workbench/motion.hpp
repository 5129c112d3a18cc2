#pragma once
// A motion the viewport can play: the poses of a built trajectory, of a
// simulation (actual, with the commanded pose as a ghost) or of a worst-case
// optimisation, with the serial-axis angles and actuator values over time.
// The timeline plays, pauses and scrubs the selected motion.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart::workbench {

struct Motion {
  std::string name;  // "trajectory heave_sine", "simulation heave_sine", ...
  std::vector<double> times;
  std::vector<Pose> poses;
  std::vector<std::vector<double>> axis_angles;          // per sample, serial axes [rad]; empty = zeros
  std::vector<Pose> reference_poses;                     // per sample ghost (commanded); empty = none
  std::vector<std::vector<double>> actuator_velocities;  // per sample; empty = unknown

  bool empty() const { return times.empty(); }
  double startTime() const { return times.empty() ? 0.0 : times.front(); }
  double endTime() const { return times.empty() ? 0.0 : times.back(); }
  // Index of the last sample at or before t (clamped to the samples).
  int sampleAt(double t) const;
  // The scene state at time t: poses interpolated linearly (angles too:
  // samples are dense), the path of the last `trail_s` seconds.
  SceneState stateAt(double t, double trail_s = 2.0) const;
};

// Play, pause, scrub: the time shown, advanced by the frame time while playing.
struct Timeline {
  double time = 0.0;
  bool playing = false;
  double speed = 1.0;  // simulated seconds per wall second
  bool loop = true;
  // Advances by dt * speed while playing; wraps (loop) or stops at the end.
  void advance(const Motion& motion, double dt);
};

}  // namespace stewart::workbench
