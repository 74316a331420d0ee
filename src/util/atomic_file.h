// Outputs are written to a temporary file beside the destination and renamed
// over it only when complete, so a failure never leaves a half-written file and
// never clobbers an existing one.
#pragma once

#include <filesystem>
#include <functional>

namespace isocut {

// Calls write(tmpPath); on success renames tmpPath to path. On any exception the
// temporary file is removed and the exception propagates; path is untouched.
void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& tmpPath)>& write);

}  // namespace isocut
