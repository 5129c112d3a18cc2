// Design comparison: the same jobs for two designs, metrics matched by key
// with differences, key figures first.

#include "app/workbench/comparison.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "tests/test_support.hpp"

namespace stewart::workbench {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  return test::freshTestDir("workbench", name);
}

Project dlr(double base_radius) {
  const fs::path file = fs::path(STEWART_SOURCE_DIR) / "projects" / "dlr_8dof.json";
  return loadProject(file, {"platform.geometry.base_radius=" + std::to_string(base_radius)});
}

const ComparisonRow* find(const ComparisonTable& t, const std::string& key) {
  const auto it = std::find_if(t.rows.begin(), t.rows.end(), [&](const ComparisonRow& r) { return r.key == key; });
  return it == t.rows.end() ? nullptr : &*it;
}

TEST(CompareDesigns, AWiderBaseChangesTheWorkspaceVolumeAndIdenticalDesignsDoNot) {
  const Project a = dlr(1.2), b = dlr(1.5);
  const ComparisonTable t = compareDesigns(a, "A", b, "B", {"position_workspace"}, freshDir("compare_volume"));
  const ComparisonRow* volume = find(t, "volume_m3");
  ASSERT_NE(volume, nullptr);
  EXPECT_TRUE(volume->key_figure);
  EXPECT_EQ(volume->unit, "m^3");
  ASSERT_TRUE(volume->a && volume->b);
  EXPECT_GT(*volume->a, 0.0);
  EXPECT_NE(*volume->a, *volume->b);
  EXPECT_DOUBLE_EQ(*volume->difference(), *volume->b - *volume->a);
  EXPECT_TRUE(t.rows.front().key_figure) << "key figures come first";

  const ComparisonTable same = compareDesigns(a, "A", a, "A again", {"position_workspace"}, freshDir("compare_same"));
  EXPECT_DOUBLE_EQ(*find(same, "volume_m3")->difference(), 0.0);
}

TEST(CompareDesigns, AJobMissingFromTheSecondDesignIsReported) {
  const Project a = dlr(1.2);
  Project b = dlr(1.2);
  b.jobs.erase(std::remove_if(b.jobs.begin(), b.jobs.end(), [](const JobSpec& j) { return j.name == "heave_sine"; }),
               b.jobs.end());
  const ComparisonTable t = compareDesigns(a, "A", b, "B", {"heave_sine"}, freshDir("compare_missing"));
  ASSERT_EQ(t.messages.size(), 1u);
  EXPECT_NE(t.messages[0].find("B has no job 'heave_sine'"), std::string::npos);
  const ComparisonRow* peak = find(t, "peak_actuator_velocity_m_per_s");
  ASSERT_NE(peak, nullptr);
  EXPECT_TRUE(peak->a.has_value());
  EXPECT_FALSE(peak->b.has_value());
  EXPECT_FALSE(peak->difference().has_value());
}

TEST(CompareDesigns, KeyFiguresAreTheReviewFigures) {
  EXPECT_TRUE(isKeyFigure("volume_m3"));
  EXPECT_TRUE(isKeyFigure("peak_effort_N"));
  EXPECT_TRUE(isKeyFigure("positive_peak_N_m"));
  EXPECT_TRUE(isKeyFigure("max_rms_error_m"));
  EXPECT_FALSE(isKeyFigure("grid_points"));
}

}  // namespace
}  // namespace stewart::workbench
