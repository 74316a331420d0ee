// How many rays a run checks: at least 10^6 per run of the Release build (the
// issue's CI budget), a twentieth of that under sanitizers or without
// optimisation, where every ray costs 10-50x more.
#pragma once

#include <cstdint>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ISOCUT_ROBUSTNESS_SLOW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) ||                                   \
    __has_feature(undefined_behavior_sanitizer)
#define ISOCUT_ROBUSTNESS_SLOW 1
#endif
#endif
#if !defined(ISOCUT_ROBUSTNESS_SLOW) && !defined(__OPTIMIZE__)
#define ISOCUT_ROBUSTNESS_SLOW 1
#endif

namespace isocut::robustness {

#ifdef ISOCUT_ROBUSTNESS_SLOW
inline constexpr std::uint64_t kRayDivisor = 20;
#else
inline constexpr std::uint64_t kRayDivisor = 1;
#endif

// Rays per small hard field in RayProperties (19 of them: >= 1e6 in all,
// plus the long field, the random small volumes and the camera rays).
inline constexpr std::uint64_t kRaysPerField = 62000 / kRayDivisor;

// Rays per class of issue 13 (upper-face rays, lattice-corner touches on
// integer plateaus): >= 10^5 each in Release.
inline constexpr std::uint64_t kRaysPerClass = 100000 / kRayDivisor;

}  // namespace isocut::robustness
