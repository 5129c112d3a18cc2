// The "trajectory" job kind through runJob: files, metrics, skipped status and
// the guard against overwriting an input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "engine/jobs/run.hpp"
#include "engine/project/pose_table.hpp"
#include "engine/project/project.hpp"
#include "engine/trajectory/trajectory_build.hpp"
#include "tests/engine/jobs/job_test_support.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::jobNamed;

using test::errorOf;
using ::testing::HasSubstr;

nlohmann::json organDocument() {
  return readJsonFile(test::sourceDir() / "projects" / "organ_breathing.json");
}

TEST(TrajectoryJob, WritesACsvThatReadsBackAsThePosesAndReportsMetrics) {
  test::TempDir dir;
  const Project p = loadProject(test::sourceDir() / "projects" / "organ_breathing.json");
  const JobOutcome o = runJob(p, jobNamed(p, "breathing_model"), dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  ASSERT_EQ(o.files, std::vector<std::string>{"breathing_model_trajectory.csv"});
  EXPECT_EQ(o.metrics["samples"], 12001);
  EXPECT_DOUBLE_EQ(o.metrics["duration_s"].get<double>(), 120.0);
  EXPECT_NEAR(o.metrics["rate_hz"].get<double>(), 100.0, 1e-9);
  EXPECT_EQ(o.metrics["within_limits"], true);
  EXPECT_EQ(o.metrics["violation_intervals"], 0);
  EXPECT_DOUBLE_EQ(o.metrics["fit_scale"].get<double>(), 1.0);
  EXPECT_GT(o.metrics["velocity_worst_margin_rad_per_s"].get<double>(), 0.0);
  EXPECT_EQ(o.units["velocity_worst_margin_rad_per_s"], "rad/s");
  EXPECT_EQ(o.units["z_max_m"], "m");
  EXPECT_THAT(o.message, HasSubstr("12001 samples over 120 s at 100 Hz"));

  // The CSV has the pose-table columns, so an ik job can read it back.
  const PoseTable table = readPoseTable(dir.path() / "breathing_model_trajectory.csv");
  ASSERT_EQ(table.poses.size(), 12001u);
  const BuiltTrajectory built = buildTrajectory(p.model, findTrajectory(p, "breathing_model"));
  for (std::size_t k = 0; k < table.poses.size(); k += 37) {
    EXPECT_DOUBLE_EQ(table.times[k], built.trajectory.times[k]);
    for (int c = 0; c < 6; ++c) EXPECT_DOUBLE_EQ(table.poses[k][c], built.trajectory.poses[k][c]) << k;
  }
  std::ifstream in(dir.path() / "breathing_model_trajectory.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_THAT(header, HasSubstr("t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,q1_rad,"));
  EXPECT_THAT(header, HasSubstr(",qd6_rad_per_s,qdd1_rad_per_s2,"));
  EXPECT_TRUE(test::temporaryFilesIn(dir.path()).empty());
}

TEST(TrajectoryJob, AbsentOptionalRecordingIsSkippedNotFailed) {
  test::TempDir dir;
  nlohmann::json doc = organDocument();
  applyOverride(doc, "trajectories.1.file=no_such_recording.csv");
  const Project p = parseProject(doc, "organ.json", dir.path());
  const JobOutcome o = runJob(p, jobNamed(p, "chest_recording"), dir.path());
  EXPECT_EQ(o.status, "skipped");
  EXPECT_TRUE(o.ok());
  EXPECT_THAT(o.message, HasSubstr("no_such_recording.csv: not found (if_missing: skip)"));
  EXPECT_TRUE(o.files.empty());
  ProjectRun run;
  run.jobs = {o};
  EXPECT_TRUE(run.ok());
  EXPECT_EQ(resultsDocument(run)["status"], "ok");
}

TEST(TrajectoryJob, AbsentRequiredRecordingIsAnInputError) {
  test::TempDir dir;
  nlohmann::json doc = organDocument();
  applyOverride(doc, "trajectories.1.file=no_such_recording.csv");
  applyOverride(doc, "trajectories.1.if_missing=error");
  const Project p = parseProject(doc, "organ.json", dir.path());
  EXPECT_THAT(errorOf([&] { runJob(p, jobNamed(p, "chest_recording"), dir.path()); }),
              HasSubstr("trajectory 'chest_recording': " + (dir.path() / "no_such_recording.csv").string() +
                        ": cannot open the marker CSV file"));
}

TEST(TrajectoryJob, RefusesToOverwriteItsOwnSourceFile) {
  test::TempDir dir;
  const auto trace = dir.write("trace_trajectory.csv", "0 0 0 0 0 0 0\n1 0 0 0.001 0 0 0\n2 0 0 0 0 0 0\n");
  nlohmann::json doc = organDocument();
  doc["trajectories"] = {{{"name", "trace"}, {"type", "pose_trace"}, {"file", "trace_trajectory.csv"}}};
  doc["jobs"] = {{{"name", "trace"}, {"kind", "trajectory"}, {"trajectory", "trace"}}};
  const Project p = parseProject(doc, "organ.json", dir.path());
  const std::string before = [&] {
    std::ifstream in(trace);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_THAT(errorOf([&] { runJob(p, p.jobs[0], dir.path()); }), HasSubstr("is an input of this run"));
  std::ifstream in(trace);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
}

TEST(TrajectoryJob, ViolationsAreReportedNotFailed) {
  test::TempDir dir;
  const Project p = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  const JobOutcome o = runJob(p, jobNamed(p, "roll_chirp"), dir.path());
  EXPECT_EQ(o.status, "ok");
  EXPECT_EQ(o.metrics["within_limits"], false);
  EXPECT_GT(o.metrics["violation_intervals"].get<int>(), 0);
  EXPECT_LT(o.metrics["velocity_worst_margin_m_per_s"].get<double>(), 0.0);
  EXPECT_LT(o.metrics["acceleration_worst_margin_m_per_s2"].get<double>(), 0.0);
  // The roll rate passes its 35 deg/s motion limit first (10.7 s), the legs later (12.7 s).
  EXPECT_THAT(o.message, HasSubstr("violation intervals, first: roll pose_velocity "));
  EXPECT_LT(o.metrics["roll_velocity_worst_margin_rad_per_s"].get<double>(), 0.0);
  EXPECT_EQ(o.units["roll_velocity_worst_margin_rad_per_s"], "rad/s");
  EXPECT_GT(o.metrics["yaw_range_worst_margin_rad"].get<double>(), 0.0);  // the chirp does not yaw
}

}  // namespace
}  // namespace stewart
