// Size-like values of jobs (engine/project/job_parser.cpp): refused at
// validation, before any work, with what they would cost (issue 14, case 8).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "engine/project/pose_table.hpp"
#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using json = nlohmann::json;
using test::errorOf;
using ::testing::HasSubstr;

using test::exampleDocument;

// The example with `jobs` as its only jobs.
std::string errorForJobs(const std::string& file, const json& jobs) {
  json doc = exampleDocument(file);
  doc["jobs"] = jobs;
  return errorOf([&] { parseProject(doc, "p.json", test::exampleProject(file).parent_path()); });
}

TEST(JobParser, Issue14Case08_WorkspaceGridsAreLimitedByTheirPoints) {
  EXPECT_THAT(errorForJobs("dlr_8dof.json", json::parse(R"([{"name": "w", "kind": "workspace",
      "samples_per_axis": 1001}])")),
              HasSubstr("p.json: /jobs/0/samples_per_axis: a grid of 1001 samples per axis is 1e9 grid points (about "
                        "5 min of inverse kinematics); expected at most 1e7 grid points"));
  EXPECT_THAT(errorForJobs("dlr_8dof.json", json::parse(R"([{"name": "w", "kind": "workspace",
      "grid": {"lower": [-1, -1, 1], "upper": [1, 1, 3], "samples": [1001, 1001, 11]}}])")),
              HasSubstr("p.json: /jobs/0/grid: a grid of 1001 x 1001 x 11 samples is 1.1e7 grid points"));
  // The lift varies z alone: 1001 samples are 1001 points.
  json doc = exampleDocument("stewart_lift.json");
  doc["jobs"] = json::parse(R"([{"name": "w", "kind": "workspace", "samples_per_axis": 1001}])");
  EXPECT_NO_THROW(parseProject(doc, "p.json", test::exampleProject("stewart_lift.json").parent_path()));
}

TEST(JobParser, Issue14Case08_RenderFramesAreLimitedByTheirMemory) {
  EXPECT_THAT(errorForJobs("dlr_8dof.json", json::parse(R"([{"name": "r", "kind": "render",
      "trajectory": "heave_sine", "size": [8192, 8192]}])")),
              HasSubstr("p.json: /jobs/0/size: the frame is 6.7e7 pixels (about 3 GB of frame buffers at 4x "
                        "multisampling); expected at most 1.7e7 pixels"));
  json doc = exampleDocument("dlr_8dof.json");
  doc["jobs"] = json::parse(R"([{"name": "r", "kind": "render", "trajectory": "heave_sine", "size": [3840, 2160]}])");
  EXPECT_NO_THROW(parseProject(doc, "p.json", test::exampleProject("dlr_8dof.json").parent_path()));
}

TEST(JobParser, Issue14Case08_PoseTablesAreLimitedByTheirRows) {
  test::TempDir dir;
  std::string rows = "x y z roll pitch yaw\n";
  rows.reserve(13'000'100);
  for (int k = 0; k <= 1'000'000; ++k) rows += "0 0 2 0 0 0\n";
  const auto table = dir.write("poses.txt", rows);
  const std::string message = errorOf([&] { readPoseTable(table); });
  EXPECT_THAT(message, HasSubstr(table.string() + ":1000002: the table up to here is 1000001 poses (about"));
  EXPECT_THAT(message, HasSubstr("expected at most 1e6 poses"));
}

}  // namespace
}  // namespace stewart
