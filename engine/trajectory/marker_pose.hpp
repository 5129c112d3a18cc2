#pragma once
// Platform poses from three or four motion-capture markers: the method of
// paper 001 (Data Acquisition). Per frame, with marker points m1, m2 and m3
// (m3 = mean of the 3rd and 4th marker when four are given, the paper's
// "average marker point"):
//   - point of interest (POI) = (m1 + m2 + m3) / 3, the pose's position;
//   - z = unit normal of the plane through m1, m2, m3, (m2 - m1) x (m3 - m1),
//     its sign chosen once: frame 0's normal is made to point along the
//     recording's +z (kept as is if it lies in the recording's x-y plane), and
//     every frame is flipped to agree with frame 0's, so it never flips in time;
//   - y = unit vector from the POI towards the midpoint of m1 and m2 (the
//     paper's "average marker point 2"), projected onto the plane; this is
//     the direction opposite to m3 as seen from the POI;
//   - x = y x z, which completes a right-handed frame (x = y x z, y = z x x,
//     z = x x y in any right-handed orthonormal basis), so R = [x y z] has
//     det +1.
// The recording frame is then mapped to the base frame, position' = scale *
// Rb * position + offset and R' = Rb * R with Rb from rotation_rpy, and, if
// centre_on, the trajectory is centred on `centre` (see MarkerPoseOptions).

#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/marker_gaps.hpp"
#include "engine/trajectory/markers.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

struct MarkerPoseOptions {
  // Three marker names (m1, m2, m3), or four where the last two are averaged into m3.
  std::vector<std::string> markers;
  // Longest interior drop-out (frames) that is interpolated; longer gaps are an InputError.
  int max_gap_frames = 10;
  // Factor on positions, e.g. to replay a motion larger or smaller than recorded.
  double scale = 1.0;
  // Rotation recording frame -> base frame, R = Rz(yaw) Ry(pitch) Rx(roll) [rad].
  Vec3 rotation_rpy = Vec3::Zero();
  // Added to the positions after rotation and scaling [m].
  Vec3 offset = Vec3::Zero();
  // When true, the mean position is moved onto centre's position (a shift, the
  // motion's directions are kept) and the orientations are right-multiplied by
  // one constant rotation that puts their mean (the rotation nearest to the sum
  // of the rotation matrices, by SVD) onto centre's orientation: this redefines
  // the platform axes relative to the marker plane and keeps every relative
  // rotation R_k R_0^T as measured.
  bool centre_on = true;
  // Typically the model's home pose.
  Pose centre = Pose::Zero();
};

// The pose of the marker frame at every frame of the recording, t = frame
// index / rate_hz from 0. Works on a copy: short gaps of the chosen markers
// are filled (fillShortGaps, reported in `gaps` with marker indices of the
// recording). Throws InputError for: not 3 or 4 names, a name used twice, an
// unknown name (listing the recording's names), a gap that may not be filled
// (from fillShortGaps: marker and frames), rate_hz = 0 ("rate unknown, give
// rate_hz"), an empty recording, a non-positive or non-finite scale, and
// collinear markers at some frame (naming the frame).
PoseTrajectory markerPoseTrajectory(const MarkerRecording& recording, const MarkerPoseOptions& options,
                                    GapReport* gaps = nullptr);

// The rotation nearest (Frobenius norm) to the mean of the given rotations:
// the SVD projection of their sum onto SO(3). Identity for an empty list.
Mat3 meanRotation(const std::vector<Mat3>& rotations);

}  // namespace stewart
