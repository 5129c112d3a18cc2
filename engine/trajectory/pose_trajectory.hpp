#pragma once
// A platform motion as sampled poses: what every trajectory source produces
// and every consumer (IK over time, simulation, rendering) reads.

#include <string>
#include <vector>

#include "engine/core/pose.hpp"

namespace stewart {

struct PoseTrajectory {
  std::vector<double> times;  // s, strictly increasing
  std::vector<Pose> poses;    // absolute, base frame, SI (x y z roll pitch yaw)
  std::string origin;         // where it came from, for reports ("chest.csv markers M01,M02,M03")

  int sampleCount() const { return static_cast<int>(times.size()); }
  double duration() const { return times.empty() ? 0.0 : times.back() - times.front(); }
};

}  // namespace stewart
