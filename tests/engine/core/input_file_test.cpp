#include "engine/core/input_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "engine/core/error.hpp"
#include "engine/project/pose_table.hpp"
#include "engine/trajectory/c3d.hpp"
#include "engine/trajectory/pose_trace.hpp"
#include "engine/trajectory/surrogate.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using test::TempDir;
using ::testing::HasSubstr;

TEST(InputFile, ReadsTheWholeRegularFile) {
  TempDir dir;
  const std::string text = std::string("a\0b\nc", 5) + std::string(200000, 'x');
  EXPECT_EQ(readInputFile(dir.write("f.txt", text), "text file", kMaxDocumentFileBytes), text);
  EXPECT_EQ(readInputFile(dir.write("empty.txt", ""), "text file", 10), "");
}

TEST(InputFile, AFileOverTheLimitIsRefusedWithBothSizes) {
  TempDir dir;
  EXPECT_EQ(readInputFile(dir.write("ten.txt", "0123456789"), "pose table", 10), "0123456789");
  const auto path = dir.write("eleven.txt", "0123456789A");
  EXPECT_EQ(errorOf([&] { readInputFile(path, "pose table", 10); }),
            path.string() + ": the pose table is too large: got 11 bytes, expected at most 10 bytes");
}

TEST(InputFile, FilesThatAreNotRegularAreRefusedNamingWhatTheyAre) {
  TempDir dir;
  EXPECT_EQ(errorOf([&] { readInputFile(dir.path(), "GUI script", kMaxDocumentFileBytes); }),
            dir.path().string() + ": is a directory, expected a regular file (the GUI script)");
  EXPECT_EQ(errorOf([] { readInputFile("/dev/zero", "JSON file", kMaxDocumentFileBytes); }),
            "/dev/zero: is a character device, expected a regular file (the JSON file)");
  // A FIFO with no writer: opening must not wait for one.
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(errorOf([&] { readInputFile(fifo, "JSON file", kMaxDocumentFileBytes); }),
              HasSubstr("pipe: is a FIFO (named pipe), expected a regular file"));
  EXPECT_THAT(errorOf([&] { readInputFile(dir.path() / "absent", "C3D file", kMaxRecordingFileBytes); }),
              HasSubstr("absent: cannot open the C3D file: No such file or directory"));
}

TEST(InputFile, EveryRecordingReaderRefusesADirectory) {
  TempDir dir;
  const std::string name = dir.path().string();
  EXPECT_THAT(errorOf([&] { readC3d(dir.path()); }), HasSubstr(name + ": is a directory"));
  EXPECT_THAT(errorOf([&] { readPoseTrace(dir.path()); }), HasSubstr(name + ": is a directory"));
  EXPECT_THAT(errorOf([&] { readSurrogate(dir.path()); }), HasSubstr(name + ": is a directory"));
  EXPECT_THAT(errorOf([&] { readPoseTable(dir.path()); }), HasSubstr(name + ": is a directory"));
}

TEST(InputFile, ByteCountsAreExactInMessages) {
  EXPECT_EQ(describeByteCount(1), "1 byte");
  EXPECT_EQ(describeByteCount(1023), "1023 bytes");
  EXPECT_EQ(describeByteCount(kMaxDocumentFileBytes), "64 MiB");
  EXPECT_EQ(describeByteCount(kMaxRecordingFileBytes), "1 GiB");
  EXPECT_EQ(describeByteCount(kMaxDocumentFileBytes + 1), "67108865 bytes (64.0 MiB)");
  EXPECT_EQ(describeByteCount(1536), "1536 bytes (1.5 KiB)");
}

}  // namespace
}  // namespace stewart
