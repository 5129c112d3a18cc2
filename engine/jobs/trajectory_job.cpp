#include <sstream>

#include "engine/jobs/kinematic_jobs.hpp"
#include "engine/jobs/report.hpp"
#include "engine/jobs/trajectory_report.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart {
namespace {

std::string summaryLine(const BuiltTrajectory& built, const TrajectoryAnalysis& analysis) {
  const PoseTrajectory& t = built.trajectory;
  std::ostringstream line;
  line.precision(4);
  line << t.sampleCount() << " samples over " << t.duration() << " s at " << analysis.mean_rate_hz << " Hz";
  if (built.fit_scale) line << ", scaled by " << *built.fit_scale;
  if (analysis.summary.withinLimits()) {
    line << "; within limits";
  } else {
    const int intervals = analysis.summary.intervals();
    line << "; " << intervals << " violation interval" << (intervals == 1 ? "" : "s");
    if (!analysis.violations.empty()) line << ", first: " << analysis.violations.front().describe();
  }
  return line.str();
}

}  // namespace

void runTrajectoryJob(const JobContext& context, const TrajectoryJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  const TrajectorySpec* to_run = context.trajectoryToRun(spec.trajectory, outcome);
  if (!to_run) return;
  const TrajectorySpec& trajectory = *to_run;
  const std::string file_name = fileStemForJob(context.job.name) + "_trajectory.csv";
  const std::filesystem::path csv = context.outputFile(file_name);
  context.report(0.0);
  const BuiltTrajectory built = buildTrajectory(model, trajectory);
  context.report(0.5);
  const TrajectoryAnalysis analysis = analyzeTrajectory(model, built, spec.max_reports);
  writeTrajectoryCsv(model, built, analysis, csv);
  outcome.files.push_back(file_name);
  trajectoryMetrics(model, built, analysis, outcome.metrics, outcome.units);
  outcome.figures = trajectoryFigures(model, built, analysis, trajectory.name, fileStemForJob(context.job.name));
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);  // never over an input
  outcome.message = summaryLine(built, analysis);
  context.report(1.0);
}

}  // namespace stewart
