#pragma once
// CSV and metrics of a simulated run, shared by the simulate and lift_study
// jobs (and later the GUI), so that every front end reports the same fields.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/model.hpp"
#include "engine/simulation/simulate.hpp"
#include "engine/simulation/tracking_metrics.hpp"

namespace stewart {

// One row per recorded sample, thinned to about `rate_hz` rows per second
// (0 = every sample): t_s; commanded and actual pose (x_cmd_m ... yaw_cmd_rad,
// x_m ... yaw_rad); per actuator i the commanded and actual position and
// velocity, feed-forward, delivered effort, motor speed, motor torque, power
// and a saturation flag; serial axes' commanded and actual angle and torque;
// loop_drift_m. Written atomically; InputError if it cannot be written.
void writeSimulationCsv(const Model& model, const SimulationResult& run, double rate_hz,
                        const std::filesystem::path& path);

// Flat metrics (keys end in a unit suffix) and their units: status, timing,
// drift; per free pose coordinate RMS and max error and R^2; per actuator RMS
// and max error, peak effort and power, MOE of effort, motor torque and
// power, ISE of the motor speed, saturated fraction; the worst of each over
// the actuators; with motion limits, the delivered motion's intervals beyond
// them (motion_limit_intervals) and the first (motion_limit_first_violation).
void simulationMetrics(const Model& model, const SimulationResult& run, const TrackingMetrics& metrics,
                       nlohmann::json& out, nlohmann::json& units);

// "60 s in steps of 1 ms, 48x real time; pose RMS error z 12 um roll 1.5 mdeg; R^2 z 0.999"
std::string simulationSummary(const Model& model, const SimulationResult& run, const TrackingMetrics& metrics);

}  // namespace stewart
