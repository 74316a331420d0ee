// The tightest loop of an extraction's plain rows (cut/extract.cpp: one
// surface group, plain colours): which hit each pixel of a row shows.
//
// Per pixel it is the scalar loop
//   for h in [begin, end): if t > far: none; if t >= near and kept(t): h
// (kept: outside every removed interval (t0, t1)). Pixel by pixel that loop
// waits on a load per hit and stops at an unpredictable one; here a vector
// of pixels goes at once: step k gathers every undecided pixel's k-th depth,
// and a block of pixels takes as many steps as its longest decision. There is
// no arithmetic, so every target gives the scalar loop's indices, for any
// depths, sorted or not.
//
// Written once with Highway's portable ops and chosen at run time, like the
// row kernels (cut/row_kernels.h); tests/cut/test_first_kept_row.cpp runs
// every target against the scalar loop. A row's last pixels that do not fill
// a vector, and rows whose hit indices pass 2^31 (the gathers' indices are
// signed), go through the scalar loop itself.
#pragma once

#include <cstddef>
#include <cstdint>

namespace isocut::cutrow {

inline constexpr std::uint32_t kNoHit = 0xffffffffu;

// A row's hits: pixel x's are depth[off[x] - o0 .. off[x + 1] - o0), indices
// mod 2^32 as hit_buffer.h keeps them. Only those are read, and depth[0].
struct RowHits {
    const std::uint32_t* off;
    std::uint32_t o0;
    const float* depth;
};

// shown[x] for x in [0, width): pixel x's first hit kept by [nearT[x],
// farT[x]] and outside every (t0[i][x], t1[i][x]), i < intervals; kNoHit when
// none.
void firstKeptRow(RowHits hits, const float* nearT, const float* farT, int intervals, const float* const* t0,
                  const float* const* t1, std::size_t width, std::uint32_t* shown);

// The Highway target it runs on now, for tests and reports.
const char* firstKeptTarget();

}  // namespace isocut::cutrow
