#pragma once
// Small helpers shared by the test suites.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"
#include "engine/project/project.hpp"

namespace stewart::test {

// An example project of the repository: exampleProject("dlr_8dof.json").
inline std::filesystem::path exampleProject(const std::string& file) {
  return std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / file;
}

// The JSON document of an example project, to edit before parsing it.
inline nlohmann::json exampleDocument(const std::string& file) {
  return readJsonFile(exampleProject(file));
}

// The 8-DOF example's document with its earlier, steeper hexapod (joint
// circles 1.2 and 0.9 m, pairs 20 deg apart, home at 2.0 m, stroke 1.75-2.45
// m; the project notes give the same as --set options) and no motion limits
// (the example's envelope belongs to its own geometry).
inline nlohmann::json steepHexapodDocument() {
  nlohmann::json doc = exampleDocument("dlr_8dof.json");
  nlohmann::json& platform = doc["platform"];
  platform["geometry"]["base_radius"] = 1.2;
  platform["geometry"]["platform_radius"] = 0.9;
  platform["geometry"]["base_pair_angle_deg"] = 20.0;
  platform["geometry"]["platform_pair_angle_deg"] = 20.0;
  platform["home"]["position"] = {0.0, 0.0, 2.0};
  platform["actuators"]["min"] = 1.75;
  platform["actuators"]["max"] = 2.45;
  platform.erase("motion_limits");
  return doc;
}

// The steeper hexapod as a project: a fixed general geometry for tests whose
// figures do not depend on the example being a realistic machine.
inline Project steepHexapodExample() {
  return parseProject(steepHexapodDocument(), exampleProject("dlr_8dof.json").string(),
                      exampleProject("dlr_8dof.json").parent_path());
}

// The 8-DOF example with its motion limits (platform.motion_limits) replaced
// by `limits` (null: none), geometry and everything else as in the example.
inline Project exampleWithMotionLimits(const nlohmann::json& limits,
                                       nlohmann::json doc = exampleDocument("dlr_8dof.json")) {
  if (limits.is_null())
    doc["platform"].erase("motion_limits");
  else
    doc["platform"]["motion_limits"] = limits;
  return parseProject(doc, exampleProject("dlr_8dof.json").string(), exampleProject("dlr_8dof.json").parent_path());
}

// An empty folder under the build's test output, one per test (group/name):
// ctest runs tests in parallel processes, so no two tests share one.
inline std::filesystem::path freshTestDir(const std::string& group, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The message of the InputError `f` throws; "" and a test failure if it throws none.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

// Names of the temporary files of atomic writes (engine/core/output_file.hpp)
// in `folder`: none may outlive a write.
inline std::vector<std::string> temporaryFilesIn(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    long pid = 0;
    if (isTemporaryFileName(entry.path().filename().string(), pid)) names.push_back(entry.path().filename().string());
  }
  return names;
}

// The pid of a process that has ended (a child that exited at once): what a
// killed process's leftover files carry. -1 if fork failed.
inline long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  if (child < 0) return -1;
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

// A fresh directory for the running test, removed with everything in it when
// the object goes out of scope. The pid keeps parallel ctest processes apart.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("stewart_test_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to a file of that name in the directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// Dominant period of a signal in samples: the first local maximum of its
// autocorrelation, after the autocorrelation first drops below zero, that
// reaches 80 % of the highest value from there up to max_lag (so a multiple of
// the period, or a ripple, is not taken for it).
inline int dominantPeriod(const std::vector<double>& signal, int max_lag) {
  double mean = 0.0;
  for (double v : signal) mean += v;
  mean /= static_cast<double>(signal.size());
  const int n = static_cast<int>(signal.size());
  max_lag = std::min(max_lag, n - 2);
  std::vector<double> r(static_cast<size_t>(max_lag) + 2, 0.0);
  for (int lag = 0; lag <= max_lag + 1; ++lag) {
    for (int i = 0; i + lag < n; ++i) r[lag] += (signal[i] - mean) * (signal[i + lag] - mean);
    r[lag] /= n - lag;
  }
  int first = 1;
  while (first <= max_lag && r[first] > 0.0) ++first;
  if (first >= max_lag) return max_lag;
  const double highest = *std::max_element(r.begin() + first, r.begin() + max_lag + 1);
  for (int lag = first + 1; lag <= max_lag; ++lag)
    if (r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1] && r[lag] >= 0.8 * highest) return lag;
  return max_lag;
}

}  // namespace stewart::test
