#include "engine/trajectory/marker_pose.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

namespace stewart {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

// Indices of the chosen markers in the recording, validated.
std::vector<int> markerIndices(const MarkerRecording& recording, const std::vector<std::string>& names) {
  if (names.size() != 3 && names.size() != 4)
    throw InputError(recording.source + ": the marker pose needs 3 or 4 marker names, got " +
                     std::to_string(names.size()) + (names.empty() ? "" : " (" + joinNames(names) + ")"));
  std::vector<int> indices;
  for (const std::string& name : names) {
    const int index = recording.markerIndex(name);
    if (index < 0)
      throw InputError(recording.source + ": no marker \"" + name + "\"; the recording has " +
                       joinNames(recording.marker_names));
    if (std::find(indices.begin(), indices.end(), index) != indices.end())
      throw InputError(recording.source + ": marker \"" + name + "\" is given twice; the marker pose needs " +
                       std::to_string(names.size()) + " different markers");
    indices.push_back(index);
  }
  return indices;
}

// A recording of only the chosen markers (same source, rate, first frame), so
// gap filling copies and touches nothing else.
MarkerRecording selectMarkers(const MarkerRecording& recording, const std::vector<int>& indices) {
  MarkerRecording selected;
  selected.source = recording.source;
  selected.rate_hz = recording.rate_hz;
  selected.first_frame = recording.first_frame;
  for (int m : indices) selected.marker_names.push_back(recording.marker_names[m]);
  const int frames = recording.frameCount();
  selected.positions.reserve(static_cast<size_t>(frames) * indices.size());
  selected.valid.reserve(selected.positions.capacity());
  for (int f = 0; f < frames; ++f)
    for (int m : indices) {
      selected.positions.push_back(recording.at(f, m));
      selected.valid.push_back(recording.isValid(f, m) ? 1 : 0);
    }
  return selected;
}

struct MarkerTriangle {
  Vec3 m1, m2, m3;
};

MarkerTriangle triangleAt(const MarkerRecording& selected, int frame) {
  const Vec3 m3 =
      selected.markerCount() == 4 ? Vec3(0.5 * (selected.at(frame, 2) + selected.at(frame, 3))) : selected.at(frame, 2);
  return {selected.at(frame, 0), selected.at(frame, 1), m3};
}

Vec3 planeNormal(const MarkerTriangle& t, const MarkerRecording& selected, int frame) {
  const Vec3 a = t.m2 - t.m1;
  const Vec3 b = t.m3 - t.m1;
  const Vec3 n = a.cross(b);
  // Relative test: the sine of the angle at m1 below 1e-9 means the markers are on one line.
  if (!(n.norm() > 1e-9 * a.norm() * b.norm()))
    throw InputError(selected.source + ": markers " + joinNames(selected.marker_names) + " are collinear at frame " +
                     std::to_string(selected.first_frame + frame) + "; they do not define a plane");
  return n.normalized();
}

// Frame 0's normal with the sign rule of the header: along the recording's +z.
Vec3 referenceNormal(const MarkerRecording& selected) {
  const Vec3 n0 = planeNormal(triangleAt(selected, 0), selected, 0);
  return n0.z() < 0.0 ? Vec3(-n0) : n0;
}

// The marker frame of paper 001 in the recording frame (see the header).
Mat3 markerFrame(const MarkerTriangle& t, const Vec3& z_in, const Vec3& reference_normal) {
  const Vec3 z = z_in.dot(reference_normal) < 0.0 ? Vec3(-z_in) : z_in;
  const Vec3 poi = (t.m1 + t.m2 + t.m3) / 3.0;
  const Vec3 towards_pair = 0.5 * (t.m1 + t.m2) - poi;
  const Vec3 y = (towards_pair - towards_pair.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

void centre(std::vector<Vec3>& positions, std::vector<Mat3>& rotations, const Pose& target) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : positions) mean += p;
  mean /= static_cast<double>(positions.size());
  const Vec3 shift = target.head<3>() - mean;
  for (Vec3& p : positions) p += shift;
  // Right-multiplying keeps R_k R_0^T; the SVD projection commutes with it, so the new mean is the target.
  const Mat3 correction = meanRotation(rotations).transpose() * rotationOf(target);
  for (Mat3& R : rotations) R = R * correction;
}

std::string describeOrigin(const MarkerRecording& recording, const std::vector<std::string>& names) {
  std::string text = recording.source + " markers " + names[0] + "," + names[1] + "," + names[2];
  if (names.size() == 4) text += "+" + names[3];
  return text;
}

}  // namespace

Mat3 meanRotation(const std::vector<Mat3>& rotations) {
  if (rotations.empty()) return Mat3::Identity();
  Mat3 sum = Mat3::Zero();
  for (const Mat3& R : rotations) sum += R;
  const Eigen::JacobiSVD<Mat3> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

PoseTrajectory markerPoseTrajectory(const MarkerRecording& recording, const MarkerPoseOptions& options,
                                    GapReport* gaps) {
  const std::vector<int> indices = markerIndices(recording, options.markers);
  if (!(recording.rate_hz > 0.0) || !std::isfinite(recording.rate_hz))
    throw InputError(recording.source + ": rate unknown, give rate_hz (the recording's rate is " +
                     std::to_string(recording.rate_hz) + " Hz)");
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError(recording.source + ": marker pose scale must be a finite number > 0, got " +
                     std::to_string(options.scale));
  const int frames = recording.frameCount();
  if (frames == 0) throw InputError(recording.source + ": the recording has no frames");

  MarkerRecording selected = selectMarkers(recording, indices);
  GapReport report = fillShortGaps(selected, {}, options.max_gap_frames);
  for (GapReport::Gap& gap : report.gaps) gap.marker = indices[gap.marker];
  if (gaps != nullptr) *gaps = std::move(report);

  const Mat3 Rb = rotationFromRpy(options.rotation_rpy.x(), options.rotation_rpy.y(), options.rotation_rpy.z());
  const Vec3 reference_normal = referenceNormal(selected);
  std::vector<Vec3> positions(frames);
  std::vector<Mat3> rotations(frames);
  for (int f = 0; f < frames; ++f) {
    const MarkerTriangle t = triangleAt(selected, f);
    const Mat3 R = markerFrame(t, planeNormal(t, selected, f), reference_normal);
    positions[f] = options.scale * (Rb * ((t.m1 + t.m2 + t.m3) / 3.0)) + options.offset;
    rotations[f] = Rb * R;
  }
  if (options.centre_on) centre(positions, rotations, options.centre);

  PoseTrajectory trajectory;
  trajectory.origin = describeOrigin(recording, options.markers);
  trajectory.times.resize(frames);
  trajectory.poses.resize(frames);
  for (int f = 0; f < frames; ++f) {
    trajectory.times[f] = f / recording.rate_hz;
    trajectory.poses[f] << positions[f], rpyFromRotation(rotations[f]);
  }
  return trajectory;
}

}  // namespace stewart
