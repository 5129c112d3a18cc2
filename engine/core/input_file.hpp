#pragma once
// Reading a whole input file (project, GUI script, recording, pose table)
// into memory, with limits: only regular files are read, and never more than
// a stated number of bytes, so a device such as /dev/zero, a FIFO or a
// directory given as an input is an InputError naming the path instead of a
// hang or an exhausted memory.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace stewart {

// Project files and GUI scripts are kilobytes; 64 MiB leaves room for generated ones.
inline constexpr std::uintmax_t kMaxDocumentFileBytes = std::uintmax_t{64} << 20;
// Recordings (C3D, marker CSV, pose traces, surrogate traces) and pose tables.
inline constexpr std::uintmax_t kMaxRecordingFileBytes = std::uintmax_t{1} << 30;

// The whole content of the regular file at `path`. Throws InputError naming the
// path and `what` (a noun, e.g. "pose table") when it cannot be opened or read, is
// not a regular file (directory, device, FIFO, socket) or holds more than
// `max_bytes` bytes; at most max_bytes + 1 bytes are ever read.
std::string readInputFile(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes);

// "64 MiB", "512 bytes", "70000000 bytes (66.8 MiB)": a byte count as it appears in messages.
std::string describeByteCount(std::uintmax_t bytes);

}  // namespace stewart
