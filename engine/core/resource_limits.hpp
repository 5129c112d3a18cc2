#pragma once
// How much work one input may ask for: samples of a trajectory, simulation
// steps, workspace grid points, FK seeds, pixels and frames of a render, poses
// of an ik job. Each limit carries what one unit costs (memory, time), so a
// refusal says what the request would have cost and what is accepted, e.g.
//   "p.json: /trajectories/0/conditioning/0/rate: 1e+06 Hz over 100 s is 1e8
//    samples (about 30 GB of poses and actuator states); expected at most 1e7
//    samples (about 3 GB of poses and actuator states)"
// The limits keep the largest accepted job well inside a 24 GB, 2-core machine
// and far above what the papers' studies need (120 s at 1 kHz is 1.2e5
// samples). docs/PROJECT_FORMAT.md ("Size limits") and docs/CLI.md list them.

#include <string>

namespace stewart {

struct WorkLimit {
  std::string unit;               // plural noun of what is counted: "samples", "grid points"
  double max_count = 0.0;         // the largest count accepted
  double bytes_per_unit = 0.0;    // memory held per unit (0: not worth quoting)
  double seconds_per_unit = 0.0;  // compute per unit on the reference machine (0: not worth quoting)
  std::string spent_on;           // what the cost is, e.g. "of poses and actuator states"

  bool accepts(double count) const { return count <= max_count; }  // false for NaN
  // "about 3 GB of poses and actuator states" for `count` units.
  std::string cost(double count) const;
};

// Samples of one sampled trajectory (a source, a resampling, a joint plan).
WorkLimit trajectorySamples();
// Steps of one simulation (duration / step).
WorkLimit simulationSteps();
// Points of one workspace grid.
WorkLimit workspacePoints();
// Seeded solves of `fk --all`.
WorkLimit assemblySeeds();
// Poses of one ik job or `ik --poses` table.
WorkLimit ikPoses();
// Pixels of one rendered frame with `msaa` samples per pixel.
WorkLimit framePixels(int msaa);
// Frames of one render of `pixels_per_frame` pixels.
WorkLimit renderFrames(double pixels_per_frame);

// Sides of a rendered frame in pixels.
inline constexpr int kMinFrameSide = 16;
inline constexpr int kMaxFrameSide = 8192;

// Throws InputError naming `where` unless both sides lie in [kMinFrameSide,
// kMaxFrameSide] and the frame is within framePixels(msaa).
void requireFrameSize(int width, int height, int msaa, const std::string& where);

// Throws InputError "<where>: <request> is <count> <unit> (about <cost>);
// expected at most <max> <unit> (about <cost>)<advice>" unless the limit
// accepts `count` (NaN is refused). `request` says where the count comes
// from ("1e+06 Hz over 100 s"); `advice` (may be empty) starts with "; ".
void requireWithinLimit(const WorkLimit& limit, double count, const std::string& where, const std::string& request,
                        const std::string& advice = "");
// The message of that refusal without "<where>: ", for callers that place it
// themselves. An empty `request` leaves out "<request> is ".
std::string refusalText(const WorkLimit& limit, double count, const std::string& request,
                        const std::string& advice = "");

// Counts, memory and durations as they appear in messages: "120000", "1.2e7",
// "350 MB", "3 GB", "40 s", "2.5 h".
std::string approximateCount(double count);
std::string approximateBytes(double bytes);
std::string approximateDuration(double seconds);

}  // namespace stewart
