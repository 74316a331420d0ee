// Limits more than one module must agree on, in the one module all of them
// depend on, so that none restates a number.
#pragma once

#include "util/error.h"

#include <cstddef>
#include <string>

namespace isocut {

// Surfaces per volume: a surface id is the low 6 bits of a hit's surfaceKind
// byte (hitbuffer/hit_layout.h) and a bit of a 64-bit cut mask (cut/cut_set.h),
// so every app and the scene loader refuse more rather than alias ids.
inline constexpr int kMaxSurfaces = 64;

// Throws isocut::Error "<what>: N surfaces, at most 64" when count is over the limit.
inline void checkSurfaceCount(std::size_t count, const std::string& what)
{
    if (count > std::size_t(kMaxSurfaces))
        throw Error(what + ": " + std::to_string(count) + " surfaces (thresholds), at most " +
                    std::to_string(kMaxSurfaces));
}

}  // namespace isocut
