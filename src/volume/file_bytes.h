// Reading a whole input file into memory, with the messages every reader wants:
// a missing file, a directory, an unreadable one. Volumes here are at most a few
// hundred MiB, so one read is both the simplest and the fastest way in.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace isocut {

using Bytes = std::vector<unsigned char>;

// Throws isocut::Error naming path when it does not exist, is not a regular
// file, or cannot be read.
Bytes readFileBytes(const std::filesystem::path& path);

// The size in bytes of a regular file; throws isocut::Error like readFileBytes.
std::uint64_t fileSize(const std::filesystem::path& path);

}  // namespace isocut
