// report.md: the job table, metrics with units, embedded figures, linked files.

#include "engine/jobs/report_markdown.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace stewart {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ReportMarkdown, ListsJobsMetricsFiguresAndFiles) {
  ProjectRun run;
  run.project_name = "Lift";
  run.project_file = "/p/lift.json";
  run.started_utc = "2026-12-13T09:00:00Z";
  run.overrides = {"platform.masses.payload.mass=40.3"};
  JobOutcome a;
  a.name = "up";
  a.kind = "trajectory";
  a.message = "3 samples | within limits";
  a.metrics = {{"duration_s", 2.5}, {"within_limits", true}};
  a.units = {{"duration_s", "s"}};
  a.files = {"up_trajectory.csv", "up_actuator_positions.png"};
  JobOutcome b;
  b.name = "video";
  b.kind = "render";
  b.status = "skipped";
  b.files = {"video.mp4"};
  run.jobs = {a, b};
  const std::string md = runReportMarkdown(run);
  EXPECT_THAT(md, HasSubstr("# Lift\n"));
  EXPECT_THAT(md, HasSubstr("run 2026-12-13T09:00:00Z with stewart "));
  EXPECT_THAT(md, HasSubstr("**ok**, overrides: `platform.masses.payload.mass=40.3`."));
  EXPECT_THAT(md, HasSubstr("| up | trajectory | ok |"));
  EXPECT_THAT(md, HasSubstr("| video | render | skipped |"));
  EXPECT_THAT(md, HasSubstr("## up (trajectory): ok\n\n3 samples | within limits\n"));
  EXPECT_THAT(md, HasSubstr("| duration_s | 2.5 | s |"));
  EXPECT_THAT(md, HasSubstr("| within_limits | true |  |"));
  EXPECT_THAT(md, HasSubstr("![up_actuator_positions.png](up_actuator_positions.png)"));
  EXPECT_THAT(md, HasSubstr("Files: [up_trajectory.csv](up_trajectory.csv)"));
  EXPECT_THAT(md, HasSubstr("Files: [video.mp4](video.mp4)"));
  EXPECT_THAT(md, Not(HasSubstr("![video.mp4]")));
}

TEST(ReportMarkdown, EscapesTableCells) {
  ProjectRun run;
  run.project_name = "P";
  JobOutcome a;
  a.name = "a|b";
  a.kind = "ik";
  a.status = "failed";
  run.jobs = {a};
  const std::string md = runReportMarkdown(run);
  EXPECT_THAT(md, HasSubstr("| a\\|b | ik | failed |"));
  EXPECT_THAT(md, HasSubstr("**failed**"));
}

}  // namespace
}  // namespace stewart
