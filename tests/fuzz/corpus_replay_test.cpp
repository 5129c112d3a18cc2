// Replays the fuzz regression corpus through the fuzz targets in the normal
// test build: tests/fuzz/corpus/<target>/ holds inputs that crashed or
// misbehaved once (issue 14's cases among them) and small seeds. A target
// lets through anything but an InputError, so an input that throws anything
// else fails its test, naming the file.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.hpp"

namespace stewart::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = STEWART_SOURCE_DIR;

std::vector<fs::path> filesIn(const fs::path& dir, const std::string& extension = "") {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && (extension.empty() || entry.path().extension() == extension))
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs every file through the target; returns how many were replayed.
std::size_t replay(void (*target)(Input), const std::vector<fs::path>& files) {
  for (const fs::path& file : files) {
    const std::vector<std::uint8_t> bytes = bytesOf(file);
    try {
      target(bytes);
    } catch (const std::exception& e) {
      ADD_FAILURE() << file.string() << ": " << e.what();
    }
  }
  return files.size();
}

std::size_t replayCorpus(void (*target)(Input), const std::string& name) {
  return replay(target, filesIn(kSource / "tests/fuzz/corpus" / name));
}

TEST(FuzzCorpus, ProjectLoaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(projectLoader, "project_loader"), 10u);
  EXPECT_EQ(replay(projectLoader, filesIn(kSource / "projects", ".json")), 3u);
}

TEST(FuzzCorpus, C3dReaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(c3dReader, "c3d_reader"), 1u);
}

TEST(FuzzCorpus, MarkerCsvReaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(markerCsvReader, "marker_csv_reader"), 1u);
}

TEST(FuzzCorpus, PoseTraceReaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(poseTraceReader, "pose_trace_reader"), 1u);
}

TEST(FuzzCorpus, SurrogateReaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(surrogateReader, "surrogate_reader"), 1u);
}

TEST(FuzzCorpus, GuiScriptReaderReplaysItsCorpusWithoutAFinding) {
  EXPECT_GE(replayCorpus(guiScriptReader, "gui_script_reader"), 1u);
  EXPECT_GE(replay(guiScriptReader, filesIn(kSource / "tests/gui/scripts", ".txt")), 10u);
}

}  // namespace
}  // namespace stewart::fuzz
