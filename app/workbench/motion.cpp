#include "app/workbench/motion.hpp"

#include <algorithm>

namespace stewart::workbench {

int Motion::sampleAt(double t) const {
  if (times.empty()) return 0;
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const int index = static_cast<int>(it - times.begin()) - 1;
  return std::clamp(index, 0, static_cast<int>(times.size()) - 1);
}

namespace {
Pose lerp(const Pose& a, const Pose& b, double w) {
  return a + w * (b - a);
}
}  // namespace

SceneState Motion::stateAt(double t, double trail_s) const {
  SceneState state;
  if (times.empty()) return state;
  const int i = sampleAt(t);
  const int j = std::min(i + 1, static_cast<int>(times.size()) - 1);
  const double span = times[j] - times[i];
  const double w = span > 0.0 ? std::clamp((t - times[i]) / span, 0.0, 1.0) : 0.0;
  state.pose = lerp(poses[i], poses[j], w);
  if (!axis_angles.empty()) {
    state.axis_angles = axis_angles[i];
    for (std::size_t k = 0; k < state.axis_angles.size() && k < axis_angles[j].size(); ++k)
      state.axis_angles[k] += w * (axis_angles[j][k] - axis_angles[i][k]);
  }
  if (!reference_poses.empty()) state.reference_pose = lerp(reference_poses[i], reference_poses[j], w);
  if (!actuator_velocities.empty()) state.actuator_velocities = actuator_velocities[i];
  // The trail: at most ~200 points over the last trail_s seconds.
  const int first = sampleAt(t - trail_s);
  const int stride = std::max(1, (i - first) / 200);
  for (int k = first; k <= i; k += stride) state.path.push_back(poses[k].head<3>());
  state.path.push_back(state.pose.head<3>());
  return state;
}

void Timeline::advance(const Motion& motion, double dt) {
  if (!playing || motion.empty()) return;
  time += dt * speed;
  if (time > motion.endTime()) {
    if (loop) {
      time = motion.startTime();
    } else {
      time = motion.endTime();
      playing = false;
    }
  }
  time = std::clamp(time, motion.startTime(), motion.endTime());
}

}  // namespace stewart::workbench
