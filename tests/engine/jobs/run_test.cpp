#include "engine/jobs/run.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <new>

#include "engine/core/out_of_memory.hpp"
#include "engine/project/project.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;

TEST(RunJob, AnAllocationFailureFailsTheJobWithAResourceMessageNamingIt) {
  // A kind the engine leaves to registered runners; this one runs out of memory.
  registerJobRunner("out_of_memory_test", [](const Project&, const JobSpec&, const std::filesystem::path&,
                                             const ProgressFn&, JobOutcome&) { throw std::bad_alloc(); });
  const Project project;
  JobSpec job{"big_render", "out_of_memory_test", RenderJobSpec{}};
  const JobOutcome outcome = runJob(project, job, STEWART_TEST_OUTPUT_DIR);
  EXPECT_EQ(outcome.status, "failed");
  EXPECT_THAT(outcome.message, HasSubstr("error: out of memory running job 'big_render': it needed more than "));
}

TEST(OutOfMemory, TheMessageNamesTheProcessLimitWhenOneIsSet) {
  EXPECT_THAT(outOfMemoryMessage("`stewart workspace`"),
              HasSubstr("out of memory running `stewart workspace`: it needed more than "));
  struct rlimit saved {};
  ASSERT_EQ(::getrlimit(RLIMIT_DATA, &saved), 0);
  if (saved.rlim_max != RLIM_INFINITY && saved.rlim_max < (rlim_t{64} << 30)) GTEST_SKIP() << "hard data limit set";
  struct rlimit limited = saved;
  limited.rlim_cur = rlim_t{64} << 30;  // far above what this test uses
  ASSERT_EQ(::setrlimit(RLIMIT_DATA, &limited), 0);
  const std::string message = outOfMemoryMessage("job 'x'");
  ::setrlimit(RLIMIT_DATA, &saved);
  EXPECT_THAT(message, HasSubstr("the process's memory limit of 64 GiB (ulimit -v / -d)"));
}

}  // namespace
}  // namespace stewart
