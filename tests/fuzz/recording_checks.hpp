#pragma once
// Checks shared by the recording fuzz targets: what every reader promises
// about the trajectories and marker recordings it returns.

#include <cmath>
#include <string>

#include "engine/core/error.hpp"
#include "engine/trajectory/marker_pose.hpp"
#include "engine/trajectory/markers.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace stewart::fuzz {

// Times strictly increasing and finite, one finite pose per time.
inline void checkTrajectory(const PoseTrajectory& trajectory, const std::string& reader) {
  if (trajectory.times.size() != trajectory.poses.size())
    throw FuzzFinding(reader + ": times and poses differ in count");
  for (std::size_t k = 0; k < trajectory.times.size(); ++k) {
    if (!std::isfinite(trajectory.times[k]) || !trajectory.poses[k].allFinite())
      throw FuzzFinding(reader + ": a non-finite time or pose at sample " + std::to_string(k));
    if (k > 0 && !(trajectory.times[k] > trajectory.times[k - 1]))
      throw FuzzFinding(reader + ": times not strictly increasing at sample " + std::to_string(k));
  }
}

// Positions and validity flags agree in size and shape, valid samples are
// finite; then the marker frame of the first three markers (gap filling and
// plane fitting run on what the reader produced).
inline void checkRecording(const MarkerRecording& recording, const std::string& reader) {
  if (recording.positions.size() != recording.valid.size())
    throw FuzzFinding(reader + ": positions and validity flags differ in count");
  if (recording.markerCount() > 0 && recording.positions.size() % recording.marker_names.size() != 0)
    throw FuzzFinding(reader + ": positions are not a whole number of frames");
  if (!std::isfinite(recording.rate_hz) || recording.rate_hz < 0.0)
    throw FuzzFinding(reader + ": rate is negative or not finite");
  for (std::size_t i = 0; i < recording.positions.size(); ++i)
    if (recording.valid[i] && !recording.positions[i].allFinite())
      throw FuzzFinding(reader + ": a valid sample is not finite");
  if (recording.markerCount() < 3) return;
  MarkerPoseOptions options;
  options.markers = {recording.marker_names[0], recording.marker_names[1], recording.marker_names[2]};
  try {
    checkTrajectory(markerPoseTrajectory(recording, options), reader + " marker frame");
  } catch (const InputError&) {
    // Collinear markers, long gaps, an unknown rate: rejected with a message.
  }
}

}  // namespace stewart::fuzz
