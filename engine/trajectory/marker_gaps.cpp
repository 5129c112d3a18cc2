#include "engine/trajectory/marker_gaps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

namespace stewart {

namespace {

std::vector<int> selectedMarkers(const MarkerRecording& recording, const std::vector<int>& markers) {
  if (markers.empty()) {
    std::vector<int> all(static_cast<std::size_t>(recording.markerCount()));
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  for (int m : markers)
    if (m < 0 || m >= recording.markerCount())
      throw InputError(recording.source + ": marker index " + std::to_string(m) +
                       " is out of range (the recording has " + std::to_string(recording.markerCount()) + " markers)");
  return markers;
}

std::string formatTime(double seconds, double rate_hz) {
  // Enough decimals to tell neighbouring frames apart.
  const int decimals = std::clamp(static_cast<int>(std::ceil(std::log10(rate_hz))), 2, 6);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, seconds);
  return buffer;
}

std::string describeGap(const MarkerRecording& recording, const GapReport::Gap& gap) {
  const std::int64_t first = recording.first_frame + gap.first_frame;
  const std::int64_t last = recording.first_frame + gap.last_frame;
  std::string text = "marker \"" + recording.marker_names[gap.marker] + "\": frames " + std::to_string(first) + ".." +
                     std::to_string(last);
  if (recording.rate_hz > 0.0)
    text += " (" + formatTime(first / recording.rate_hz, recording.rate_hz) + ".." +
            formatTime(last / recording.rate_hz, recording.rate_hz) + " s)";
  return text + " missing";
}

// Lagrange interpolation through (t[i], v[i]) evaluated at x.
Vec3 lagrange(const std::array<double, 4>& t, const std::array<Vec3, 4>& v, int n, double x) {
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    double w = 1.0;
    for (int j = 0; j < n; ++j)
      if (j != i) w *= (x - t[j]) / (t[i] - t[j]);
    sum += w * v[i];
  }
  return sum;
}

}  // namespace

GapReport findGaps(const MarkerRecording& recording, const std::vector<int>& markers) {
  GapReport report;
  const int frames = recording.frameCount();
  for (int m : selectedMarkers(recording, markers)) {
    for (int f = 0; f < frames;) {
      if (recording.isValid(f, m)) {
        ++f;
        continue;
      }
      const int first = f;
      while (f < frames && !recording.isValid(f, m)) ++f;
      report.gaps.push_back({m, first, f - 1, false});
    }
  }
  return report;
}

GapReport fillShortGaps(MarkerRecording& recording, const std::vector<int>& markers, int max_gap_frames) {
  if (max_gap_frames < 0)
    throw InputError(recording.source + ": the longest gap that may be interpolated must be >= 0 frames, got " +
                     std::to_string(max_gap_frames));
  GapReport report = findGaps(recording, markers);
  const int frames = recording.frameCount();

  // Check every gap before changing anything.
  std::string first_problem;
  int problems = 0;
  for (const GapReport::Gap& gap : report.gaps) {
    std::string why;
    const int length = gap.last_frame - gap.first_frame + 1;
    if (gap.first_frame == 0 && gap.last_frame == frames - 1)
      why = ": the marker has no sample at all";
    else if (gap.first_frame == 0)
      why = " at the start of the recording; only gaps with samples on both sides may be interpolated";
    else if (gap.last_frame == frames - 1)
      why = " at the end of the recording; only gaps with samples on both sides may be interpolated";
    else if (length > max_gap_frames)
      why = ", longer than the " + std::to_string(max_gap_frames) + " frames that may be interpolated";
    if (why.empty()) continue;
    if (problems++ == 0) first_problem = describeGap(recording, gap) + why;
  }
  if (problems > 0) {
    std::string message = recording.source + ": " + first_problem;
    if (problems > 1) message += " (and " + std::to_string(problems - 1) + " more gaps that cannot be interpolated)";
    throw InputError(message);
  }

  // Interpolate from the original samples only: gaps are filled after all are known.
  const std::vector<std::uint8_t> original_valid = recording.valid;
  const int count = recording.markerCount();
  const auto wasValid = [&](int f, int m) {
    return f >= 0 && f < frames && original_valid[static_cast<std::size_t>(f) * count + m] != 0;
  };
  for (GapReport::Gap& gap : report.gaps) {
    const int m = gap.marker;
    const int before = gap.first_frame - 1;
    const int after = gap.last_frame + 1;
    std::array<double, 4> t{};
    std::array<Vec3, 4> v;
    int n = 0;
    const bool cubic = wasValid(before - 1, m) && wasValid(after + 1, m);
    const auto add = [&](int f) {
      t[n] = f;
      v[n] = recording.at(f, m);
      ++n;
    };
    if (cubic) add(before - 1);
    add(before);
    add(after);
    if (cubic) add(after + 1);
    for (int f = gap.first_frame; f <= gap.last_frame; ++f) {
      const std::size_t i = static_cast<std::size_t>(f) * count + m;
      recording.positions[i] = lagrange(t, v, n, f);
      recording.valid[i] = 1;
    }
    gap.filled = true;
  }
  return report;
}

}  // namespace stewart
