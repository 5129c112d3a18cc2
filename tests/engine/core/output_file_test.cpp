// The one output check and atomic writer (engine/core/output_file.hpp): what
// it refuses, that temporary files are unique and never outlive the write
// (exceptions, signals, killed processes), and that links stay links.

#include "engine/core/output_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::TempDir;
using test::temporaryFilesIn;
using ::testing::HasSubstr;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(OutputFile, RefusesFoldersFifosAndDevicesNamingTheOptionAndPath) {
  TempDir dir;
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string fifo_error = errorOf([&] { checkOutputTarget(fifo, "--out"); });
  EXPECT_THAT(fifo_error, HasSubstr("--out: '" + fifo.string() + "' is a FIFO"));
  EXPECT_THAT(errorOf([&] { checkOutputTarget(dir.path(), "job 'x'"); }), HasSubstr("job 'x': "));
  EXPECT_THAT(errorOf([&] { checkOutputTarget(dir.path(), "job 'x'"); }), HasSubstr("is a folder"));
  EXPECT_THAT(errorOf([&] { checkOutputTarget("/dev/null", "--out"); }), HasSubstr("is a character device"));
  // A link to a device is the device.
  fs::create_symlink("/dev/null", dir.path() / "null_link");
  EXPECT_THAT(errorOf([&] { checkOutputTarget(dir.path() / "null_link", "--out"); }),
              HasSubstr("is a character device"));
  EXPECT_THAT(errorOf([&] { AtomicFile file(fifo, {.what = "--out"}); }), HasSubstr("is a FIFO"));
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
  // New names and regular files are fine.
  EXPECT_NO_THROW(checkOutputTarget(dir.path() / "new.csv", "--out"));
  EXPECT_NO_THROW(checkOutputTarget(dir.write("old.csv", "x"), "--out"));
  EXPECT_THAT(errorOf([&] { checkOutputFolder(dir.path() / "old.csv", "--out"); }), HasSubstr("not a folder"));
  EXPECT_NO_THROW(checkOutputFolder(dir.path(), "--out"));
}

TEST(OutputFile, TemporaryFilesAreUniqueCarryThePidAndGoAwayWithoutCommit) {
  TempDir dir;
  const fs::path target = dir.path() / "out.csv";
  {
    AtomicFile first(target), second(target);
    EXPECT_NE(first.temporaryPath(), second.temporaryPath());
    EXPECT_EQ(first.temporaryPath().parent_path(), target.parent_path()) << "same folder: rename is atomic";
    long pid = 0;
    ASSERT_TRUE(isTemporaryFileName(first.temporaryPath().filename().string(), pid));
    EXPECT_EQ(pid, ::getpid());
    EXPECT_EQ(temporaryFilesIn(dir.path()).size(), 2u);
  }
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
  EXPECT_FALSE(fs::exists(target));
  // An exception between creating and committing: nothing left, the old file intact.
  dir.write("out.csv", "old");
  try {
    AtomicFile file(target);
    std::ofstream(file.temporaryPath()) << "half";
    throw std::runtime_error("the writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(readText(target), "old");
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
  writeTextFileAtomically("new", target);
  EXPECT_EQ(readText(target), "new");
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
}

TEST(OutputFile, ALinkStaysALinkAndItsTargetKeepsItsMode) {
  TempDir dir;
  fs::create_directories(dir.path() / "real");
  const fs::path real = dir.write("real/data.csv", "old");
  fs::permissions(real, fs::perms::owner_read | fs::perms::owner_write);
  fs::create_symlink("real/data.csv", dir.path() / "link.csv");
  EXPECT_EQ(resolveOutputTarget(dir.path() / "link.csv"), dir.path() / "real/data.csv");
  writeTextFileAtomically("new", dir.path() / "link.csv");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link.csv"));
  EXPECT_EQ(readText(real), "new");
  EXPECT_EQ(fs::status(real).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_TRUE(temporaryFilesIn(dir.path() / "real").empty());
}

TEST(OutputFile, ReadOnlyTargetsAreRefusedOnlyWhenAsked) {
  TempDir dir;
  const fs::path target = dir.write("ro.csv", "old");
  fs::permissions(target, fs::perms::owner_read);
  EXPECT_TRUE(isReadOnlyFile(target));
  EXPECT_FALSE(isReadOnlyFile(dir.path() / "missing.csv"));
  EXPECT_THAT(errorOf([&] { writeTextFileAtomically("new", target, {.allow_read_only = false, .what = "save"}); }),
              HasSubstr("save: '" + target.string() + "' is read-only"));
  EXPECT_EQ(readText(target), "old");
  writeTextFileAtomically("new", target);  // outputs replace read-only files, as mv does
  EXPECT_EQ(readText(target), "new");
}

TEST(OutputFile, TemporaryFileNamesAreRecognisedExactly) {
  long pid = 0;
  EXPECT_TRUE(isTemporaryFileName(".a.csv.stewart-tmp-123-4", pid));
  EXPECT_EQ(pid, 123);
  EXPECT_TRUE(isTemporaryFileName("p.json.tmp-77", pid));
  EXPECT_EQ(pid, 77);
  for (const char* other : {"a.csv", ".a.csv.stewart-tmp-123", ".a.csv.stewart-tmp-x-4", "a.csv.stewart-tmp-123-4",
                            "p.json.tmp-", "p.json.tmp-12a", "p.csv.tmp-12", ".json.tmp-5x"})
    EXPECT_FALSE(isTemporaryFileName(other, pid)) << other;
}

TEST(OutputFile, StaleTemporaryFilesOfDeadProcessesAreRemovedOthersKept) {
  TempDir dir;
  const long dead = test::deadPid();
  ASSERT_GT(dead, 0);
  const fs::path stale = dir.write(".a.csv.stewart-tmp-" + std::to_string(dead) + "-1", "x");
  const fs::path ours = dir.write(".a.csv.stewart-tmp-" + std::to_string(::getpid()) + "-1", "x");
  const fs::path live = dir.write(".a.csv.stewart-tmp-" + std::to_string(::getppid()) + "-1", "x");
  const fs::path user = dir.write("a.csv", "x");
  fs::create_directories(dir.path() / (".b.csv.stewart-tmp-" + std::to_string(dead) + "-2"));
  EXPECT_EQ(removeStaleTemporaryFiles(dir.path()), 1u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(ours));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(user));
  EXPECT_TRUE(fs::is_directory(dir.path() / (".b.csv.stewart-tmp-" + std::to_string(dead) + "-2")))
      << "only regular files are removed";
}

TEST(OutputFile, ATerminatingSignalRemovesTheOpenTemporaryFile) {
  TempDir dir;
  const fs::path target = dir.path() / "video.mp4";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    installTemporaryFileCleanupOnSignals();
    AtomicFile file(target);
    std::ofstream(file.temporaryPath()) << "half a video";
    ::raise(SIGTERM);
    ::_exit(3);  // not reached: the signal ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the process must still end by the signal";
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
  EXPECT_FALSE(fs::exists(target));
}

TEST(OutputFile, ADeviceNodeIsNeverReplaced) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod of a character device needs root";
  TempDir dir;
  const fs::path node = dir.path() / "null";
  ASSERT_EQ(::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  EXPECT_THAT(errorOf([&] { writeTextFileAtomically("x", node, {.what = "--out"}); }),
              HasSubstr("is a character device"));
  struct stat st {};
  ASSERT_EQ(::stat(node.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_TRUE(temporaryFilesIn(dir.path()).empty());
}

}  // namespace
}  // namespace stewart
