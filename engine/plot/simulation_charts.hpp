#pragma once
// The figures of a simulated run, as backend-neutral charts: tracking error
// per actuator, delivered efforts against their limit, motor power, and the
// commanded (dashed) against the actual pose; for the lift also motor speed
// [rpm] and motor torque. And the figures of paper 002's study: one chart per
// test and quantity with the three speeds V1..V3.

#include <string>
#include <vector>

#include "engine/model/model.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/simulation/simulate.hpp"

namespace stewart {

std::vector<Figure> simulationFigures(const Model& model, const SimulationResult& run, const std::string& title,
                                      const std::string& file_stem, int max_points_per_series = 3000);

// One run of paper 002's study: which test (1..6), which speed (1..3), and its result.
struct LiftStudyRun {
  int test = 1;
  int speed_index = 1;
  double speed = 0.0;  // m/s
  const SimulationResult* result = nullptr;
};

// Per test: motor speed [rpm], motor torque [N m] and power [kW] of motor 1
// over time, one series per speed, like the paper's Figs. 9-14.
std::vector<Figure> liftStudyFigures(const std::vector<LiftStudyRun>& runs, const std::string& file_stem,
                                     int max_points_per_series = 3000);

}  // namespace stewart
