#include "engine/core/resource_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

// Per-unit costs, measured on the reference machine (2 cores, llvmpipe) with
// the example projects; see docs/PROJECT_FORMAT.md ("Size limits").
constexpr double kBytesPerTrajectorySample =
    300.0;                                         // poses, times, actuator positions/velocities/accelerations, copies
constexpr double kBytesPerSimulationStep = 700.0;  // the recorded time series of a six-leg platform
constexpr double kSecondsPerSimulationStep = 20e-6;   // Bullet, IK, feed-forward, PID per 1 ms step
constexpr double kSecondsPerWorkspacePoint = 0.3e-6;  // IK with the full limit report
constexpr double kSecondsPerAssemblySeed = 7e-6;      // one damped solve from a random seed
constexpr double kBytesPerIkPose = 250.0;             // the pose, its actuator values and limit report
constexpr double kSecondsPerIkPose = 3e-6;            // reading, solving and writing one pose
constexpr double kSecondsPerPixel = 22e-9;            // drawing and reading back at 4x MSAA (20 ms at 1280 x 720)

std::string formatted(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// Two significant digits without an exponent for 0.1 <= value < 1000: "3.5", "35", "350".
std::string roughly(double value, const char* unit) {
  return formatted(value >= 100.0 ? "%.0f" : "%.2g", value) + " " + unit;
}

}  // namespace

std::string WorkLimit::cost(double count) const {
  std::string text;
  if (bytes_per_unit > 0.0) text = approximateBytes(count * bytes_per_unit);
  if (seconds_per_unit > 0.0) {
    if (!text.empty()) text += " and ";
    text += approximateDuration(count * seconds_per_unit);
  }
  return text.empty() ? text : "about " + text + (spent_on.empty() ? "" : " " + spent_on);
}

WorkLimit trajectorySamples() {
  return {"samples", 1e7, kBytesPerTrajectorySample, 0.0, "of poses and actuator states"};
}

WorkLimit simulationSteps() {
  return {"steps", 5e6, kBytesPerSimulationStep, kSecondsPerSimulationStep, "of recorded states and computing"};
}

WorkLimit workspacePoints() {
  return {"grid points", 1e7, 0.0, kSecondsPerWorkspacePoint, "of inverse kinematics"};
}

WorkLimit assemblySeeds() {
  return {"seeds", 1e6, 0.0, kSecondsPerAssemblySeed, "of seeded solves"};
}

WorkLimit ikPoses() {
  return {"poses", 1e6, kBytesPerIkPose, kSecondsPerIkPose, "of poses and results"};
}

WorkLimit framePixels(int msaa) {
  // Multisampled colour and depth-stencil (4 bytes each per sample), the
  // resolved colour, the read-back and the image handed to the writer.
  const double bytes = 8.0 * std::max(msaa, 1) + 12.0;
  return {"pixels", 4096.0 * 4096.0, bytes, 0.0,
          "of frame buffers at " + std::to_string(std::max(msaa, 1)) + "x multisampling"};
}

WorkLimit renderFrames(double pixels_per_frame) {
  return {"frames", 1e5, 0.0, kSecondsPerPixel * pixels_per_frame, "of rendering"};
}

void requireWithinLimit(const WorkLimit& limit, double count, const std::string& where, const std::string& request,
                        const std::string& advice) {
  if (!limit.accepts(count)) throw InputError(where + ": " + refusalText(limit, count, request, advice));
}

std::string refusalText(const WorkLimit& limit, double count, const std::string& request, const std::string& advice) {
  // Just above the limit the short form would read like the limit itself ("1e6"): write the count out.
  std::string counted = approximateCount(count);
  if (counted == approximateCount(limit.max_count) && std::abs(count) < 1e15) counted = formatted("%.0f", count);
  std::string message = (request.empty() ? "" : request + " is ") + counted + " " + limit.unit;
  const std::string cost = limit.cost(count);
  if (!cost.empty() && std::isfinite(count)) message += " (" + cost + ")";
  message += "; expected at most " + approximateCount(limit.max_count) + " " + limit.unit;
  const std::string allowed = limit.cost(limit.max_count);
  if (!allowed.empty()) message += " (" + allowed + ")";
  return message + advice;
}

void requireFrameSize(int width, int height, int msaa, const std::string& where) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < kMinFrameSide || height < kMinFrameSide || width > kMaxFrameSide || height > kMaxFrameSide)
    throw InputError(where + ": " + size + " pixels, expected width and height in " + std::to_string(kMinFrameSide) +
                     ".." + std::to_string(kMaxFrameSide));
  requireWithinLimit(framePixels(msaa), static_cast<double>(width) * height, where, "the frame",
                     "; choose a smaller size (3840x2160 is " + approximateCount(3840.0 * 2160.0) + " pixels)");
}

std::string approximateCount(double count) {
  if (!std::isfinite(count)) return formatted("%g", count);
  if (std::abs(count) < 1e6) return formatted("%.0f", count);
  int exponent = static_cast<int>(std::floor(std::log10(std::abs(count))));
  std::string digits = formatted("%.2g", count / std::pow(10.0, exponent));
  if (digits == "10") digits = "1", ++exponent;  // 9.96e7 rounds up to 1e8
  return digits + "e" + std::to_string(exponent);
}

std::string approximateBytes(double bytes) {
  if (!std::isfinite(bytes)) return "unbounded memory";
  if (bytes >= 1e12) return roughly(bytes / 1e12, "TB");
  if (bytes >= 1e9) return roughly(bytes / 1e9, "GB");
  if (bytes >= 1e6) return roughly(bytes / 1e6, "MB");
  if (bytes >= 1e3) return roughly(bytes / 1e3, "kB");
  return formatted("%.0f bytes", bytes);
}

std::string approximateDuration(double seconds) {
  if (!std::isfinite(seconds)) return "unbounded time";
  const double years = seconds / (365.0 * 86400.0);
  if (years >= 1000.0) return approximateCount(years) + " years";
  if (years >= 1.0) return roughly(years, "years");
  if (seconds >= 86400.0) return roughly(seconds / 86400.0, "days");
  if (seconds >= 3600.0) return roughly(seconds / 3600.0, "h");
  if (seconds >= 60.0) return roughly(seconds / 60.0, "min");
  if (seconds >= 1.0) return roughly(seconds, "s");
  return roughly(seconds * 1e3, "ms");
}

}  // namespace stewart
