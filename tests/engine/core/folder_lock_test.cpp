// The results-folder lock (engine/core/folder_lock.hpp): a second holder is
// refused with the owner named, a released or killed holder frees the folder.

#include "engine/core/folder_lock.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::TempDir;
using ::testing::HasSubstr;

TEST(FolderLock, ASecondHolderIsRefusedNamingTheFolderAndTheOwner) {
  TempDir dir;
  {
    const FolderLock first(dir.path(), "stewart run pid 42 since 2024-05-01T12:00:00Z", "--out");
    EXPECT_TRUE(fs::exists(dir.path() / FolderLock::kFileName));
    const std::string message = errorOf([&] { FolderLock second(dir.path(), "another", "--out"); });
    EXPECT_THAT(message, HasSubstr("--out: folder '" + dir.path().string() +
                                   "' is in use by stewart run pid 42 "
                                   "since 2024-05-01T12:00:00Z; wait for it or choose another --out"));
  }
  EXPECT_FALSE(fs::exists(dir.path() / FolderLock::kFileName)) << "released: the lock file goes";
  EXPECT_NO_THROW(FolderLock again(dir.path(), "again", "--out"));
}

TEST(FolderLock, AKilledHolderNeverBlocksTheNextRun) {
  TempDir dir;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    [[maybe_unused]] auto* held = new FolderLock(dir.path(), folderLockOwner("stewart run", "now"), "--out");
    ::_exit(0);  // no destructor: as if killed
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(fs::exists(dir.path() / FolderLock::kFileName)) << "the dead owner's file is still there";
  EXPECT_NO_THROW(FolderLock next(dir.path(), "next", "--out"));
}

TEST(FolderLock, OwnerTextNamesCommandPidAndTime) {
  EXPECT_EQ(folderLockOwner("stewart run", "T"), "stewart run pid " + std::to_string(::getpid()) + " since T");
}

}  // namespace
}  // namespace stewart
