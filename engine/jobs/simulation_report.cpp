#include "engine/jobs/simulation_report.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/jobs/report.hpp"
#include "engine/jobs/run.hpp"
#include "engine/trajectory/trajectory_limits.hpp"

namespace stewart {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kRadPerSecToRpm = 60.0 / (2.0 * std::numbers::pi);
const char* const kPoseNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

bool isAngle(int coordinate) {
  return coordinate >= kRoll;
}

std::string effortSuffix(const Model& model) {
  return model.isRotary() ? "N_m" : "N";
}

// Stride between written rows for about rate_hz rows per second.
int rowStride(const SimulationResult& run, double rate_hz) {
  if (rate_hz <= 0.0 || run.samples() < 2) return 1;
  const double dt = (run.time.back() - run.time.front()) / (run.samples() - 1);
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt))));
}

void header(std::ostringstream& out, const Model& model) {
  out << "t_s";
  for (const char* kind : {"_cmd", ""})
    for (int c = 0; c < 6; ++c) out << ',' << kPoseNames[c] << kind << (isAngle(c) ? "_rad" : "_m");
  const std::string p = actuatorUnitSuffix(model, 0), v = actuatorUnitSuffix(model, 1), e = effortSuffix(model);
  const std::string ff = model.lift_drive ? "motor_N_m" : e;
  for (int i = 1; i <= model.legCount(); ++i) {
    std::string a = "q";  // appended, not "q" + to_string: that trips g++ 12's -Wrestrict
    a += std::to_string(i);
    out << ',' << a << "_cmd_" << p << ',' << a << '_' << p << ',' << a << "_rate_cmd_" << v << ',' << a << "_rate_"
        << v << ",feedforward" << i << '_' << ff << ",effort" << i << '_' << e << ",motor_speed" << i
        << "_rad_per_s,motor_torque" << i << "_N_m,power" << i << "_W,saturated" << i;
  }
  for (std::size_t k = 1; k <= model.serial_axes.size(); ++k)
    out << ",axis" << k << "_cmd_rad,axis" << k << "_rad,axis" << k << "_torque_N_m";
  out << ",loop_drift_m\n";
}

void row(std::ostringstream& out, const Model& model, const SimulationResult& r, int k) {
  out << formatShortest(r.time[k]);
  for (const Pose* pose : {&r.commanded_pose[k], &r.actual_pose[k]})
    for (int c = 0; c < 6; ++c) out << ',' << formatShortest((*pose)[c]);
  for (int i = 0; i < model.legCount(); ++i) {
    for (const Eigen::MatrixXd* m :
         {&r.commanded_position, &r.actual_position, &r.commanded_velocity, &r.actual_velocity, &r.feedforward,
          &r.effort, &r.motor_speed, &r.motor_torque, &r.power})
      out << ',' << formatShortest((*m)(k, i));
    out << ',' << r.saturated(k, i);
  }
  for (Eigen::Index a = 0; a < r.axis_actual.cols(); ++a)
    out << ',' << formatShortest(r.axis_commanded(k, a)) << ',' << formatShortest(r.axis_actual(k, a)) << ','
        << formatShortest(r.axis_torque(k, a));
  out << ',' << formatShortest(r.loop_drift_m.size() > k ? r.loop_drift_m[k] : 0.0) << '\n';
}

void put(nlohmann::json& out, nlohmann::json& units, const std::string& key, double value, const std::string& unit) {
  out[key] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  if (!unit.empty()) units[key] = unit;
}

// The delivered (actual) motion against the model's motion limits: how many
// intervals exceed one, and the first of them in words.
void motionLimitMetrics(const Model& model, const SimulationResult& run, nlohmann::json& out) {
  if (!model.motion_limits.any() || run.samples() < 3) return;
  LimitSummary summary;
  const std::vector<TrajectoryViolation> first = checkMotionLimits(model, run.time, run.actual_pose, 1, &summary);
  out["motion_limit_intervals"] = summary.intervals();
  if (!first.empty()) out["motion_limit_first_violation"] = first.front().describe();
}

}  // namespace

void writeSimulationCsv(const Model& model, const SimulationResult& run, double rate_hz,
                        const std::filesystem::path& path) {
  std::ostringstream out;
  header(out, model);
  const int stride = rowStride(run, rate_hz);
  for (int k = 0; k < run.samples(); k += stride) row(out, model, run, k);
  if (run.samples() > 0 && (run.samples() - 1) % stride != 0) row(out, model, run, run.samples() - 1);
  writeTextFileAtomically(out.str(), path);
}

void simulationMetrics(const Model& model, const SimulationResult& run, const TrackingMetrics& m, nlohmann::json& out,
                       nlohmann::json& units) {
  out["simulation_status"] = simulationStatusName(run.status);
  put(out, units, "stop_time_s", run.stop_time_s, "s");
  put(out, units, "metrics_from_s", m.from_s, "s");
  out["steps"] = run.steps;
  put(out, units, "step_s", run.samples() > 1 ? run.stop_time_s / std::max(1L, run.steps) : 0.0, "s");
  put(out, units, "real_time_factor", run.real_time_factor, "");
  put(out, units, "simulation_wall_time_s", run.wall_time_s, "s");
  put(out, units, "max_loop_drift_m", run.max_loop_drift_m, "m");
  out["feedback"] = run.servo_loop     ? "servo_cascade"
                    : run.hobby_servos ? "hobby_servo"
                    : run.stable_pd    ? "stable_pd"
                                       : "explicit";
  for (int c = 0; c < 6; ++c) {
    if (!model.free_coordinates[c]) continue;
    const std::string name = kPoseNames[c], unit = isAngle(c) ? "rad" : "m";
    put(out, units, "rms_error_" + name + "_" + unit, m.pose_error[c].rms, unit);
    put(out, units, "max_error_" + name + "_" + unit, m.pose_error[c].max_abs, unit);
    put(out, units, "r2_" + name, m.pose_r_squared[c], "");
  }
  const std::string noun = actuatorNoun(model), p = actuatorUnitSuffix(model, 0), e = effortSuffix(model);
  const std::string pu = unitFromSuffix(p), eu = model.isRotary() ? "N m" : "N";
  double worst_rms = 0.0, worst_effort = 0.0, worst_power = 0.0, worst_saturated = 0.0;
  for (int i = 0; i < model.legCount(); ++i) {
    const std::string a = noun + std::to_string(i + 1);
    put(out, units, "rms_error_" + a + "_" + p, m.position_error[i].rms, pu);
    put(out, units, "max_error_" + a + "_" + p, m.position_error[i].max_abs, pu);
    put(out, units, "peak_effort_" + a + "_" + e, m.peak_effort[i], eu);
    put(out, units, "moe_effort_" + a + "_" + e + "2_s", m.moe_effort[i], eu + "^2 s");
    put(out, units, "peak_power_" + a + "_W", m.peak_power[i], "W");
    put(out, units, "moe_power_" + a + "_W2_s", m.moe_power[i], "W^2 s");
    put(out, units, "saturated_fraction_" + a, m.saturated_fraction[i], "");
    if (model.lift_drive) {
      put(out, units, "peak_motor_torque_" + a + "_N_m", m.peak_motor_torque[i], "N m");
      put(out, units, "moe_motor_torque_" + a + "_N2_m2_s", m.moe_motor_torque[i], "N^2 m^2 s");
      put(out, units, "ise_motor_speed_" + a + "_rpm2_s",
          m.motor_speed_error[i].ise * kRadPerSecToRpm * kRadPerSecToRpm, "rpm^2 s");
    }
    worst_rms = std::max(worst_rms, m.position_error[i].rms);
    worst_effort = std::max(worst_effort, m.peak_effort[i]);
    worst_power = std::max(worst_power, m.peak_power[i]);
    worst_saturated = std::max(worst_saturated, m.saturated_fraction[i]);
  }
  put(out, units, "max_rms_error_" + p, worst_rms, pu);
  put(out, units, "peak_effort_" + e, worst_effort, eu);
  put(out, units, "peak_power_W", worst_power, "W");
  put(out, units, "max_saturated_fraction", worst_saturated, "");
  motionLimitMetrics(model, run, out);
}

std::string simulationSummary(const Model& model, const SimulationResult& run, const TrackingMetrics& m) {
  std::ostringstream s;
  s.precision(3);
  const double step = run.steps > 0 ? run.stop_time_s / run.steps : 0.0;
  s << run.stop_time_s << " s in steps of " << step * 1000.0 << " ms, " << run.real_time_factor << "x real time";
  if (!run.completed()) s << ", " << simulationStatusName(run.status) << ": " << run.message;
  s << "; pose RMS error";
  for (int c = 0; c < 6; ++c)
    if (model.free_coordinates[c])
      s << ' ' << kPoseNames[c] << ' '
        << (isAngle(c) ? m.pose_error[c].rms * kRadToDeg * 1000.0 : m.pose_error[c].rms * 1e6)
        << (isAngle(c) ? " mdeg" : " um");
  s << "; R^2";
  for (int c = 0; c < 3; ++c)
    if (model.free_coordinates[c]) {
      s << ' ' << kPoseNames[c] << ' ';
      if (std::isfinite(m.pose_r_squared[c]))
        s << m.pose_r_squared[c];
      else
        s << "-";  // the command does not move this axis
    }
  return s.str();
}

}  // namespace stewart
