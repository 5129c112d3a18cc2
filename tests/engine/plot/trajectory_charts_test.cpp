// Figures of a trajectory: series per actuator in display units, limits,
// and the min/max reduction that keeps peaks of long series.

#include "engine/plot/trajectory_charts.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/project/project.hpp"
#include "tests/test_data.hpp"

namespace stewart {
namespace {

TEST(ReduceSeries, KeepsEndsAndExtremesInTimeOrder) {
  std::vector<double> x, y;
  for (int k = 0; k < 100000; ++k) {
    x.push_back(k * 1e-3);
    y.push_back(std::sin(x.back()) + (k == 54321 ? 5.0 : 0.0) - (k == 777 ? 7.0 : 0.0));
  }
  const double last_x = x.back(), last_y = y.back();
  reduceSeries(x, y, 3000);
  EXPECT_LE(x.size(), 3000u);
  EXPECT_GT(x.size(), 1000u);
  EXPECT_DOUBLE_EQ(x.front(), 0.0);
  EXPECT_DOUBLE_EQ(x.back(), last_x);
  EXPECT_DOUBLE_EQ(y.back(), last_y);
  EXPECT_TRUE(std::is_sorted(x.begin(), x.end()));
  EXPECT_DOUBLE_EQ(*std::max_element(y.begin(), y.end()), std::sin(54.321) + 5.0);  // the spike survives
  EXPECT_DOUBLE_EQ(*std::min_element(y.begin(), y.end()), std::sin(0.777) - 7.0);
  std::vector<double> sx{0, 1, 2}, sy{3, 4, 5};
  reduceSeries(sx, sy, 3000);
  EXPECT_EQ(sy, (std::vector<double>{3, 4, 5}));  // short series unchanged
}

TEST(TrajectoryFigures, OneChartPerQuantityInDisplayUnitsWithLimits) {
  const Project p = loadProject(test::sourceDir() / "projects" / "stewart_lift.json");
  const TrajectorySpec& spec = findTrajectory(p, "test1_unloaded_up_V2");
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  const TrajectoryAnalysis a = analyzeTrajectory(p.model, built);
  const std::vector<Figure> figures = trajectoryFigures(p.model, built, a, spec.name, "job");
  ASSERT_EQ(figures.size(), 5u);
  EXPECT_EQ(figures[0].file, "job_actuator_positions.png");
  EXPECT_EQ(figures[4].file, "job_platform_orientation.png");
  const Chart& positions = figures[0].chart;
  EXPECT_EQ(positions.title, "Actuator position: test1_unloaded_up_V2");
  EXPECT_EQ(positions.y_unit, "deg");  // rotary arms
  ASSERT_EQ(positions.series.size(), 3u);
  EXPECT_EQ(positions.series[0].name, "crank 1");
  // Values in degrees: the first sample is the IK angle of the first pose.
  EXPECT_NEAR(positions.series[1].y.front(), a.actuators.position(0, 1) * 180.0 / std::numbers::pi, 1e-9);
  ASSERT_EQ(positions.limits.size(), 2u);  // -60 and 75 deg, shared by the three arms
  EXPECT_NEAR(positions.limits[0].y, -60.0, 1e-9);
  EXPECT_NEAR(positions.limits[1].y, 75.0, 1e-9);
  const Chart& velocities = figures[1].chart;
  EXPECT_EQ(velocities.y_unit, "deg/s");
  ASSERT_EQ(velocities.limits.size(), 2u);
  EXPECT_NEAR(velocities.limits[1].y, 180.0, 1e-9);
  const Chart& position = figures[3].chart;
  EXPECT_EQ(position.y_unit, "mm");
  EXPECT_NEAR(position.series[2].y.front(), 10.0, 1e-9);  // z starts 10 mm above home
  EXPECT_NEAR(position.series[2].y.back(), 250.0, 1e-9);
}

TEST(TrajectoryFigures, PrismaticLegsInMillimetres) {
  const Project p = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  const TrajectorySpec& spec = findTrajectory(p, "heave_sine");
  const BuiltTrajectory built = buildTrajectory(p.model, spec);
  const auto figures = trajectoryFigures(p.model, built, analyzeTrajectory(p.model, built), spec.name, "h", 600);
  EXPECT_EQ(figures[0].chart.y_unit, "mm");
  EXPECT_EQ(figures[0].chart.series.size(), 6u);
  EXPECT_EQ(figures[0].chart.series[0].name, "leg 1");
  EXPECT_LE(figures[0].chart.series[0].x.size(), 600u);  // 10001 samples reduced
  EXPECT_NEAR(figures[0].chart.limits[1].y, 2320.0, 1e-9);
}

}  // namespace
}  // namespace stewart
