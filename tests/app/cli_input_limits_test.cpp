// Issue 14 case 7: inputs that ended in a crash, an exhausted memory or an
// "internal error" (exit 1) now end in exit 2 with a message naming the file:
// numbers beyond a double, deep nesting, /dev/zero as a project or GUI script,
// a directory as a trajectory's source file.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace stewart::test::cli;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr rlim_t kTwoGiB = rlim_t{2} << 30;

void expectBadInputNaming(const CliResult& r, const std::string& message_start) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, Not(HasSubstr("internal error")));
  EXPECT_THAT(r.err, HasSubstr("error: " + message_start)) << r.err;
}

fs::path writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CliInputLimits, Issue14Case07_NumbersBeyondADoubleAreExit2NamingFileLineAndColumn) {
  const fs::path dir = scratchDir();
  const fs::path version = writeText(dir / "version.json", "{\"format_version\": 1e400}\n");
  expectBadInputNaming(runCli({"validate", version.string()}), version.string() + ":1:20: number out of range");
  // 1e309 in a field deep inside a real project.
  json organ = json::parse(readFile(project("organ_breathing.json")));
  organ["platform"]["geometry"]["rod_length"] = "PLACEHOLDER";
  std::string text = organ.dump(2);
  text.replace(text.find("\"PLACEHOLDER\""), 13, "1e309");
  const fs::path field = writeText(dir / "field.json", text);
  const CliResult r = runCli({"validate", field.string()});
  expectBadInputNaming(r, field.string() + ":");
  EXPECT_THAT(r.err, HasSubstr(": number out of range: got 1e309"));
}

TEST(CliInputLimits, Issue14Case07_HundredThousandDeepNestingIsExit2NotACrash) {
  const fs::path dir = scratchDir();
  const fs::path deep = writeText(dir / "deep.json", std::string(100000, '[') + std::string(100000, ']'));
  expectBadInputNaming(runCli({"validate", deep.string()}), deep.string() + ":1:257: JSON nested too deeply");
  const fs::path deep_object =
      writeText(dir / "deep_object.json",
                "{\"format_version\": 1, \"platform\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  expectBadInputNaming(runCli({"describe", deep_object.string()}), deep_object.string() + ":1:");
}

TEST(CliInputLimits, Issue14Case07_DevZeroAsTheProjectIsExit2NamingIt) {
  const ScopedAddressSpaceLimit limit(kTwoGiB);
  expectBadInputNaming(runCli({"validate", "/dev/zero"}), "/dev/zero: is a character device");
  expectBadInputNaming(runCli({"run", "/dev/zero", "--out", (scratchDir() / "out").string()}),
                       "/dev/zero: is a character device");
}

TEST(CliInputLimits, Issue14Case07_DevZeroAsTheGuiScriptIsExit2NamingIt) {
  const ScopedAddressSpaceLimit limit(kTwoGiB);
  const fs::path dir = scratchDir();
  expectBadInputNaming(runCli({"gui", "--headless", "--script", "/dev/zero", "--state-dir", (dir / "state").string(),
                               "--no-recovery", project("dlr_8dof.json").string()}),
                       "/dev/zero: is a character device, expected a regular file (the GUI script)");
}

TEST(CliInputLimits, Issue14Case07_ADirectoryAsATrajectorySourceIsExit2NamingIt) {
  const ScopedAddressSpaceLimit limit(kTwoGiB);
  const fs::path dir = scratchDir();
  const fs::path source = dir / "recording.csv";
  fs::create_directories(source);
  json organ = json::parse(readFile(project("organ_breathing.json")));
  for (json& trajectory : organ["trajectories"]) {
    if (trajectory["name"] != "chest_recording") continue;
    trajectory["file"] = source.string();
    trajectory.erase("if_missing");
  }
  const fs::path file = writeText(dir / "organ.json", organ.dump(2));
  expectBadInputNaming(runCli({"trajectory", file.string(), "--source", "chest_recording"}),
                       "trajectory 'chest_recording': " + source.string() + ": is a directory");
}

}  // namespace
