#include "engine/plot/optimization_charts.hpp"

#include <cmath>
#include <numbers>

namespace stewart {
namespace {

const char* signName(int sign) {
  return sign < 0 ? "negative" : "positive";
}

const WorstCaseRun* bestRun(const WorstCaseResult& result, const WorstCaseSign& sign) {
  return sign.best_run >= 0 && sign.best_run < static_cast<int>(result.runs.size()) ? &result.runs[sign.best_run]
                                                                                    : nullptr;
}

// The static estimate +- (axis torque), or the value at rest (load case), as dashed lines.
void addStaticLines(Chart& chart, const StaticEstimate& estimate) {
  const Rgba grey{0.35f, 0.35f, 0.35f, 1.0f};
  if (estimate.applies) {
    chart.limits.push_back({"static estimate +", estimate.value, grey, true});
    chart.limits.push_back({"static estimate -", -estimate.value, grey, true});
  } else {
    chart.limits.push_back({"value at rest", estimate.value, grey, true});
  }
}

Chart valueChart(const WorstCaseResult& result, int max_points) {
  Chart chart;
  chart.title = "Worst case " + result.objective + ": best motion of each sign against " +
                (result.static_estimate.applies ? "the static estimate" : "the value at rest");
  chart.y_label = result.objective;
  chart.y_unit = result.unit;
  for (std::size_t i = 0; i < result.signs.size(); ++i) {
    const WorstCaseSign& sign = result.signs[i];
    if (!bestRun(result, sign)) continue;
    ChartSeries s{std::string("maximising ") + (sign.sign < 0 ? "-" : "+") + result.objective, sign.motion.time,
                  sign.motion.value, seriesColour(static_cast<int>(i))};
    reduceSeries(s.x, s.y, max_points);
    chart.series.push_back(std::move(s));
  }
  addStaticLines(chart, result.static_estimate);
  return chart;
}

// A motor's position as a fraction of its half range about the middle; an
// endless axis's angle in half turns (1 = 180 deg).
double positionFraction(const MotorInput& motor, double q) {
  if (!motor.bounded || !(motor.max > motor.min)) return q / std::numbers::pi;
  return (q - 0.5 * (motor.max + motor.min)) / (0.5 * (motor.max - motor.min));
}

std::string positionLegend(const MotorInput& motor) {
  return motor.bounded ? motor.id : motor.id + " (angle / 180 deg)";
}

// Positions (derivative 0), velocities (1) or accelerations (2) of the moving
// motors as fractions of their limits; limits at +-1.
Chart motionChart(const MotorInputs& inputs, const WorstCaseResult& result, const WorstCaseSign& sign, int derivative,
                  int max_points) {
  static const char* const kTitles[3] = {"positions (stroke about mid-range, axis angles)", "velocities",
                                         "accelerations"};
  Chart chart;
  chart.title = "Worst case " + result.objective + ", maximising " + (sign.sign < 0 ? "-" : "+") + result.objective +
                ": motor " + kTitles[derivative];
  chart.y_label = derivative == 0 ? "position / half range" : "fraction of limit";
  chart.y_unit = "";
  const MotionSamples& m = sign.motion;
  const Eigen::MatrixXd& values = derivative == 0 ? m.position : derivative == 1 ? m.velocity : m.acceleration;
  for (int i = 0; i < inputs.motorCount() && i < values.cols(); ++i) {
    const MotorInput& motor = inputs.motors[i];
    if (!motor.moving) continue;
    const double limit = derivative == 1 ? motor.max_velocity : motor.max_acceleration;
    if (derivative > 0 && !(limit > 0.0)) continue;  // not limited: no fraction to show
    ChartSeries s{derivative == 0 ? positionLegend(motor) : motor.id, m.time, {}, seriesColour(i)};
    for (Eigen::Index k = 0; k < values.rows(); ++k)
      s.y.push_back(derivative == 0 ? positionFraction(motor, values(k, i)) : values(k, i) / limit);
    reduceSeries(s.x, s.y, max_points);
    chart.series.push_back(std::move(s));
  }
  chart.limits.push_back({"limit -1", -1.0});
  chart.limits.push_back({"limit +1", 1.0});
  return chart;
}

std::string runName(const WorstCaseRun& run) {
  std::string name = signName(run.sign);
  name += " start ";
  name += std::to_string(run.start + 1);
  return name;
}

Chart historyChart(const WorstCaseResult& result) {
  Chart chart;
  chart.title = "Worst case " + result.objective + ": Ipopt objective per iteration (every run)";
  chart.x_label = "iteration";
  chart.x_unit = "";
  chart.y_label = "maximised value (sign applied)";
  chart.y_unit = result.unit;
  for (std::size_t r = 0; r < result.runs.size(); ++r) {
    const WorstCaseRun& run = result.runs[r];
    ChartSeries s{runName(run), {}, {}, seriesColour(static_cast<int>(r))};
    for (const IpoptIterate& it : run.history) {
      s.x.push_back(it.iteration);
      s.y.push_back(it.objective);
    }
    if (!s.x.empty()) chart.series.push_back(std::move(s));
  }
  chart.legend = chart.series.size() <= 8;
  return chart;
}

// One marker per start (isolated samples, NaN between them, are drawn as dots).
Chart startsChart(const WorstCaseResult& result) {
  Chart chart;
  chart.title = "Worst case " + result.objective + ": peak value per start";
  chart.x_label = "start";
  chart.x_unit = "";
  chart.y_label = "peak " + result.objective;
  chart.y_unit = result.unit;
  for (std::size_t i = 0; i < result.signs.size(); ++i) {
    const int sign = result.signs[i].sign;
    ChartSeries s{std::string("maximising ") + (sign < 0 ? "-" : "+") + result.objective,
                  {},
                  {},
                  seriesColour(static_cast<int>(i))};
    s.width_px = 4.0f;
    for (const WorstCaseRun& run : result.runs) {
      if (run.sign != sign || !run.feasible) continue;
      if (!s.x.empty()) {
        s.x.push_back(std::nan(""));
        s.y.push_back(std::nan(""));
      }
      s.x.push_back(run.start + 1);
      s.y.push_back(run.peak_value);
    }
    if (!s.x.empty()) chart.series.push_back(std::move(s));
  }
  addStaticLines(chart, result.static_estimate);
  chart.x_min = 0.5;
  chart.x_max = result.options.starts + 0.5;
  return chart;
}

ChartSeries curveSeries(const std::string& name, const std::vector<MotorCurvePoint>& curve, Rgba colour) {
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  ChartSeries s{name, {}, {}, colour};
  s.width_px = 2.5f;
  for (const MotorCurvePoint& p : curve) {
    s.x.push_back(p.speed * kRpm);
    s.y.push_back(p.torque);
  }
  return s;
}

// A chart of |motor torque| against |motor speed| (rpm) from 0, 0.
Chart operatingChart(const std::string& title) {
  Chart chart;
  chart.title = title;
  chart.x_label = "|motor speed|";
  chart.x_unit = "rpm";
  chart.y_label = "|motor torque|";
  chart.y_unit = "N m";
  chart.x_min = 0.0;
  chart.y_min = 0.0;
  return chart;
}

// One motor's operating points over time: (|speed| in rpm, |torque|).
ChartSeries operatingPoints(const std::string& name, const std::vector<double>& speed,
                            const std::vector<double>& torque, int index) {
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  ChartSeries s{name, {}, {}, seriesColour(index)};
  for (std::size_t k = 0; k < speed.size(); ++k) {
    s.x.push_back(std::abs(speed[k]) * kRpm);
    s.y.push_back(std::abs(torque[k]));
  }
  return s;
}

}  // namespace

Figure motorDutyFigure(const SerialAxis& axis, const std::vector<DutyTrace>& traces, const std::string& file_stem) {
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  Chart chart =
      operatingChart(axis.name + ": motor torque against speed" + (axis.motor ? " (" + axis.motor->name + ")" : ""));
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const MotorDuty& d = *traces[i].duty;
    chart.series.push_back(operatingPoints(traces[i].name, d.speed, d.torque, static_cast<int>(i)));
    // RMS at the mean speed: a short mark across it.
    ChartSeries rms{traces[i].name + " RMS at mean speed", {}, {}, seriesColour(static_cast<int>(i))};
    rms.width_px = 4.0f;
    const double centre = d.mean_speed * kRpm, half = std::max(20.0, 0.03 * d.peak_speed * kRpm);
    rms.x = {std::max(0.0, centre - half), centre + half};
    rms.y = {d.rms_torque, d.rms_torque};
    chart.series.push_back(std::move(rms));
  }
  if (axis.motor) {
    chart.series.push_back(curveSeries("intermittent (S3)", axis.motor->intermittent, Rgba{0.8f, 0.1f, 0.1f, 1.0f}));
    chart.series.push_back(curveSeries("continuous (S1)", axis.motor->continuous, Rgba{0.35f, 0.35f, 0.35f, 1.0f}));
  }
  return {file_stem + "_motor.png", chart};
}

Figure legDriveFigure(const ElectricCylinderParams& drive, const std::string& drive_name,
                      const std::vector<CylinderTrace>& traces, const std::string& file_stem) {
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  Chart chart = operatingChart("leg motors: torque against speed (" + drive_name + ")");
  for (std::size_t i = 0; i < traces.size(); ++i)
    chart.series.push_back(
        operatingPoints(traces[i].name, traces[i].duty->speed, traces[i].duty->torque, static_cast<int>(i)));
  const double peak = drive.torque_constant_nm_per_a * drive.max_current_a, top = drive.max_motor_speed_rad_s * kRpm;
  ChartSeries limit{
      "drive peak torque and speed limit", {0.0, top, top}, {peak, peak, 0.0}, Rgba{0.8f, 0.1f, 0.1f, 1.0f}};
  limit.width_px = 2.5f;
  chart.series.push_back(std::move(limit));
  return {file_stem + "_leg_motor.png", chart};
}

std::vector<Figure> worstCaseFigures(const MotorInputs& inputs, const WorstCaseResult& result,
                                     const std::string& file_stem, int max_points_per_series) {
  std::vector<Figure> figures{{file_stem + "_value.png", valueChart(result, max_points_per_series)}};
  static const char* const kMotionFiles[3] = {"_position.png", "_velocity.png", "_acceleration.png"};
  for (const WorstCaseSign& sign : result.signs) {
    if (!bestRun(result, sign) || sign.motion.time.size() < 2) continue;
    for (int d = 0; d < 3; ++d)
      figures.push_back({file_stem + "_motion_" + signName(sign.sign) + kMotionFiles[d],
                         motionChart(inputs, result, sign, d, max_points_per_series)});
  }
  figures.push_back({file_stem + "_history.png", historyChart(result)});
  figures.push_back({file_stem + "_starts.png", startsChart(result)});
  return figures;
}

}  // namespace stewart
