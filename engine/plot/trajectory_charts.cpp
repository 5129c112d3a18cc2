#include "engine/plot/trajectory_charts.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stewart {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct ActuatorUnits {
  double scale;  // SI -> display
  std::string position, velocity, acceleration;
};

ActuatorUnits actuatorUnits(const Model& model) {
  if (model.isRotary()) return {kRadToDeg, "deg", "deg/s", "deg/s^2"};
  return {1000.0, "mm", "mm/s", "mm/s^2"};
}

ChartSeries seriesOf(const std::string& name, const std::vector<double>& t, const Eigen::MatrixXd& m, int column,
                     double scale, int index, int max_points) {
  ChartSeries s;
  s.name = name;
  s.x = t;
  s.y.resize(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) s.y[k] = m(static_cast<Eigen::Index>(k), column) * scale;
  s.colour = seriesColour(index);
  reduceSeries(s.x, s.y, max_points);
  return s;
}

// One chart per derivative: every actuator, with its limits where the model has them.
Chart actuatorChart(const Model& model, const std::vector<double>& t, const Eigen::MatrixXd& values, int derivative,
                    int max_points) {
  const ActuatorUnits u = actuatorUnits(model);
  const char* noun = model.isRotary() ? "crank" : "leg";
  static const char* const kWhat[3] = {"position", "velocity", "acceleration"};
  Chart chart;
  chart.title = std::string("Actuator ") + kWhat[derivative];
  chart.y_label = std::string(model.isRotary() ? "crank angle" : "leg length");
  if (derivative == 1) chart.y_label += " rate";
  if (derivative == 2) chart.y_label += " acceleration";
  chart.y_unit = derivative == 0 ? u.position : derivative == 1 ? u.velocity : u.acceleration;
  for (int i = 0; i < model.legCount(); ++i)
    chart.series.push_back(
        seriesOf(std::string(noun) + " " + std::to_string(i + 1), t, values, i, u.scale, i, max_points));
  // Limits: identical on every leg in the example projects; one line per distinct value.
  std::vector<std::pair<std::string, double>> limits;
  for (const ActuatorLimits& l : model.actuator_limits) {
    if (derivative == 0 && l.max > l.min) {
      limits.push_back({"min", l.min * u.scale});
      limits.push_back({"max", l.max * u.scale});
    } else if (derivative == 1 && l.max_velocity > 0.0) {
      limits.push_back({"-max", -l.max_velocity * u.scale});
      limits.push_back({"+max", l.max_velocity * u.scale});
    } else if (derivative == 2 && l.max_acceleration > 0.0) {
      limits.push_back({"-max", -l.max_acceleration * u.scale});
      limits.push_back({"+max", l.max_acceleration * u.scale});
    }
  }
  for (const auto& [name, value] : limits) {
    bool seen = false;
    for (const ChartLimit& existing : chart.limits) seen = seen || std::abs(existing.y - value) < 1e-12;
    if (!seen) chart.limits.push_back({"limit " + name, value});
  }
  return chart;
}

Chart poseChart(const Model& model, const PoseTrajectory& t, bool angles, int max_points) {
  Chart chart;
  chart.title = angles ? "Platform orientation" : "Platform position relative to home";
  chart.y_label = angles ? "angle" : "displacement";
  chart.y_unit = angles ? "deg" : "mm";
  static const char* const kNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const int first = angles ? kRoll : kX;
  for (int c = first; c < first + 3; ++c) {
    ChartSeries s;
    s.name = kNames[c];
    s.x = t.times;
    for (const Pose& p : t.poses) s.y.push_back(angles ? p[c] * kRadToDeg : (p[c] - model.home[c]) * 1000.0);
    s.colour = seriesColour(c - first);
    reduceSeries(s.x, s.y, max_points);
    chart.series.push_back(std::move(s));
  }
  return chart;
}

}  // namespace

void reduceSeries(std::vector<double>& x, std::vector<double>& y, int max_points) {
  const std::size_t n = x.size();
  if (max_points < 3 || n <= static_cast<std::size_t>(max_points)) return;
  const std::size_t buckets = static_cast<std::size_t>(max_points - 1) / 3;  // 3 per bucket + the last sample
  std::vector<double> rx, ry;
  rx.reserve(3 * buckets + 1);
  ry.reserve(3 * buckets + 1);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;  // [lo, hi)
    std::size_t imin = lo, imax = lo;
    for (std::size_t k = lo; k < hi; ++k) {
      if (y[k] < y[imin] || std::isnan(y[imin])) imin = k;
      if (y[k] > y[imax] || std::isnan(y[imax])) imax = k;
    }
    // First, then the extremes in time order, so the polyline stays monotonic in x.
    std::size_t picks[3] = {lo, std::min(imin, imax), std::max(imin, imax)};
    for (std::size_t p = 0; p < 3; ++p) {
      if (p > 0 && picks[p] == picks[p - 1]) continue;
      rx.push_back(x[picks[p]]);
      ry.push_back(y[picks[p]]);
    }
  }
  rx.push_back(x.back());
  ry.push_back(y.back());
  x = std::move(rx);
  y = std::move(ry);
}

std::vector<Figure> trajectoryFigures(const Model& model, const BuiltTrajectory& built,
                                      const TrajectoryAnalysis& analysis, const std::string& trajectory_name,
                                      const std::string& file_stem, int max_points_per_series) {
  const ActuatorTrajectory& q = analysis.actuators;
  const std::vector<double>& t = built.trajectory.times;
  std::vector<Figure> figures;
  figures.push_back(
      {file_stem + "_actuator_positions.png", actuatorChart(model, t, q.position, 0, max_points_per_series)});
  figures.push_back(
      {file_stem + "_actuator_velocities.png", actuatorChart(model, t, q.velocity, 1, max_points_per_series)});
  figures.push_back(
      {file_stem + "_actuator_accelerations.png", actuatorChart(model, t, q.acceleration, 2, max_points_per_series)});
  figures.push_back(
      {file_stem + "_platform_position.png", poseChart(model, built.trajectory, false, max_points_per_series)});
  figures.push_back(
      {file_stem + "_platform_orientation.png", poseChart(model, built.trajectory, true, max_points_per_series)});
  for (Figure& f : figures) f.chart.title += ": " + trajectory_name;
  return figures;
}

}  // namespace stewart
