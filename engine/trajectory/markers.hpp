#pragma once
// Motion-capture marker recordings, whatever file they came from (plain CSV,
// Vicon Nexus CSV, C3D). Positions are in metres in the recording's own frame;
// the readers convert from the file's unit.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"

namespace stewart {

// The fastest marker rate accepted from a file or a project: motion-capture
// systems sample at up to a few kHz; a larger rate is a corrupt header or a
// typing slip (and 1e30 Hz would make every sample time zero).
inline constexpr double kMaxMarkerRateHz = 1e5;

struct MarkerRecording {
  std::string source;                     // file it was read from
  std::vector<std::string> marker_names;  // as in the file
  double rate_hz = 0.0;                   // frames per second; 0 if the file does not say
  std::int64_t first_frame = 0;           // zero-based index of the first frame in the source
  // Marker m at frame f is positions[f * markerCount() + m] [m]; valid[...] is 0
  // where the file has no sample (blank cell, C3D residual < 0, NaN).
  std::vector<Vec3> positions;
  std::vector<std::uint8_t> valid;

  int markerCount() const { return static_cast<int>(marker_names.size()); }
  int frameCount() const { return marker_names.empty() ? 0 : static_cast<int>(positions.size() / marker_names.size()); }
  const Vec3& at(int frame, int marker) const { return positions[static_cast<size_t>(frame) * markerCount() + marker]; }
  bool isValid(int frame, int marker) const { return valid[static_cast<size_t>(frame) * markerCount() + marker] != 0; }
  // Index of a marker by exact name, or -1.
  int markerIndex(const std::string& name) const {
    for (int m = 0; m < markerCount(); ++m)
      if (marker_names[m] == name) return m;
    return -1;
  }
};

}  // namespace stewart
