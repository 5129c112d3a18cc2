// Planned output names (engine/jobs/job_outputs.hpp): checked at load for
// collisions between jobs and with the run's own files.

#include "engine/jobs/job_outputs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using json = nlohmann::json;
using test::errorOf;
using test::exampleProject;
using ::testing::HasSubstr;

std::filesystem::path projectsDir() {
  return exampleProject("dlr_8dof.json").parent_path();
}

using test::exampleDocument;

json& jobNamed(json& document, const std::string& name) {
  for (json& job : document["jobs"])
    if (job["name"] == name) return job;
  throw std::logic_error("no job " + name);
}

TEST(JobOutputs, EveryExampleJobPlansItsFilesAndNoTwoShareOne) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"}) {
    SCOPED_TRACE(file);
    const Project p = loadProject(exampleProject(file));
    std::set<std::string> all;
    std::size_t count = 0;
    for (const JobSpec& job : p.jobs) {
      const auto files = plannedOutputFiles(job, p.model, p.trajectories);
      EXPECT_FALSE(files.empty()) << job.name;
      for (const std::string& f : files) {
        EXPECT_EQ(f.find('/'), std::string::npos) << f;
        all.insert(f);
        ++count;
      }
    }
    EXPECT_EQ(all.size(), count);
    for (const std::string& reserved : reservedOutputNames()) EXPECT_EQ(all.count(reserved), 0u) << reserved;
  }
}

TEST(JobOutputs, PlannedNamesFollowTheJobKind) {
  const Project p = loadProject(exampleProject("stewart_lift.json"));
  const auto files = [&](const std::string& name) {
    for (const JobSpec& job : p.jobs)
      if (job.name == name) return plannedOutputFiles(job, p.model, p.trajectories);
    return std::vector<std::string>{};
  };
  EXPECT_EQ(files("ik_lift_levels"), std::vector<std::string>{"ik_lift_levels_ik.csv"});
  EXPECT_EQ(files("tilted_up_video"), std::vector<std::string>{"test5_tilted_up_V3.mp4"});
  const auto study = files("paper002_study");
  EXPECT_EQ(study.front(), "paper002_study_tables.csv");
  EXPECT_THAT(study, ::testing::Contains("paper002_study_test1_unloaded_up_V1.csv"));
  EXPECT_THAT(study, ::testing::Contains("paper002_study_test6_torque.png"));
}

TEST(JobOutputs, TwoJobsWithOneFileStemAreRejectedAtLoadNamingBoth) {
  json doc = exampleDocument("dlr_8dof.json");
  json copy = jobNamed(doc, "ik_around_home");
  copy["name"] = "a/b";
  doc["jobs"].push_back(copy);
  copy["name"] = "a_b";
  doc["jobs"].push_back(copy);
  const std::size_t n = doc["jobs"].size();
  const std::string message = errorOf([&] { parseProject(doc, "p.json", projectsDir()); });
  EXPECT_THAT(message, HasSubstr("p.json: /jobs/" + std::to_string(n - 1) + "/name: job 'a_b' writes 'a_b_ik.csv'"));
  EXPECT_THAT(message, HasSubstr("job 'a/b' (/jobs/" + std::to_string(n - 2) + "/name) also writes"));
}

TEST(JobOutputs, ARenderFileNamedLikeTheRunsOwnFilesIsRejected) {
  for (const char* reserved : {"results.json", "report.md", ".stewart-run.lock"}) {
    SCOPED_TRACE(reserved);
    json doc = exampleDocument("dlr_8dof.json");
    jobNamed(doc, "heave_sine_video")["file"] = reserved;
    const std::string message = errorOf([&] { parseProject(doc, "p.json", projectsDir()); });
    EXPECT_THAT(message, HasSubstr("/file: job 'heave_sine_video' writes '" + std::string(reserved) + "'"));
    EXPECT_THAT(message, HasSubstr("reserved"));
  }
}

TEST(JobOutputs, ARenderFileTakingAnotherJobsNameIsRejected) {
  json doc = exampleDocument("dlr_8dof.json");
  jobNamed(doc, "heave_sine_video")["file"] = "heave_sine_trajectory.csv";
  EXPECT_THAT(errorOf([&] { parseProject(doc, "p.json", projectsDir()); }),
              HasSubstr("which job 'heave_sine' (/jobs/2/name) also writes"));
}

TEST(JobOutputs, ALiftStudyWritingOneNameTwiceIsRejected) {
  json doc = exampleDocument("stewart_lift.json");
  // Its tables file is <job>_tables.csv and each run's <job>_<trajectory>.csv.
  for (json& t : doc["trajectories"])
    if (t["name"] == "test1_unloaded_up_V1") t["name"] = "tables";
  jobNamed(doc, "test1_unloaded_up_V1")["trajectory"] = "tables";
  const std::string message = errorOf([&] { parseProject(doc, "p.json", projectsDir()); });
  EXPECT_THAT(message, HasSubstr("/trajectories: job 'paper002_study' writes 'paper002_study_tables.csv' twice"));
}

}  // namespace
}  // namespace stewart
