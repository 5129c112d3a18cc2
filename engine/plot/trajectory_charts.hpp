#pragma once
// The figures of a checked trajectory, as backend-neutral charts: actuator
// positions, velocities and accelerations against their limits, and the
// platform's position relative to home and its orientation. The trajectory job
// attaches them to its outcome; the app layer draws them to PNG.

#include <string>
#include <vector>

#include "engine/model/model.hpp"
#include "engine/plot/chart.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart {

// A chart to be written as `file` (a PNG name in the results folder).
struct Figure {
  std::string file;
  Chart chart;
};

// Charts in display units (mm, deg, mm/s, deg/s, ...). Long series are
// reduced to at most `max_points_per_series` points by keeping each bucket's
// first, minimum and maximum samples, so peaks survive.
std::vector<Figure> trajectoryFigures(const Model& model, const BuiltTrajectory& built,
                                      const TrajectoryAnalysis& analysis, const std::string& trajectory_name,
                                      const std::string& file_stem, int max_points_per_series = 3000);

// The min/max reduction above on one series (x increasing); series with at
// most max_points points are returned unchanged.
void reduceSeries(std::vector<double>& x, std::vector<double>& y, int max_points);

}  // namespace stewart
