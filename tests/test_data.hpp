#pragma once
// Where tests find the real recordings in ../shared/data (see PROVENANCE.md
// there). A test that reads them starts with STEWART_REQUIRE_SHARED_DATA():
// it skips with a clear message in a user's clone without the folder, and
// fails under CI (environment variable CI set), so CI never skips it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace stewart::test {

// The repository root (STEWART_SOURCE_DIR, set by tests/CMakeLists.txt).
inline std::filesystem::path sourceDir() {
  return std::filesystem::path(STEWART_SOURCE_DIR);
}

// <repo>/../shared/data.
inline std::filesystem::path sharedDataDir() {
  return sourceDir().parent_path() / "shared" / "data";
}

// True when the environment variable CI is set to anything but "", "0", "false" or "no".
inline bool runningUnderCi() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string_view v(ci);
  return !(v.empty() || v == "0" || v == "false" || v == "FALSE" || v == "no");
}

inline bool sharedDataPresent() {
  return std::filesystem::is_directory(sharedDataDir());
}

}  // namespace stewart::test

// Use at the top of a TEST body (it may return from it).
#define STEWART_REQUIRE_SHARED_DATA()                                             \
  do {                                                                            \
    if (!::stewart::test::sharedDataPresent()) {                                  \
      if (::stewart::test::runningUnderCi()) {                                    \
        GTEST_FAIL() << "shared data folder " << ::stewart::test::sharedDataDir() \
                     << " is absent; CI must not skip tests that read it";        \
      } else {                                                                    \
        GTEST_SKIP() << "shared data folder " << ::stewart::test::sharedDataDir() \
                     << " is absent (a clone without ../shared/data); skipping";  \
      }                                                                           \
    }                                                                             \
  } while (0)
