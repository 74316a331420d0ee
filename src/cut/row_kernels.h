// The row loops of CutView::evaluateRow: a row's ray lengths, and a group's
// (or carved interval's) planes folded into near/far bounds per pixel.
//
// One kernel, written once with Highway's portable ops, compiled for every x86
// target Highway can reach (EMU128 for baseline x86-64, SSSE3, SSE4, AVX2,
// AVX-512) and chosen at run time for the CPU at hand: the binaries stay
// baseline x86-64. Each lane performs exactly the IEEE operations of
// CutView::ray() in the same order — separate multiplies and adds (the cut
// module builds with -ffp-contract=off), true division, correctly rounded
// sqrt, and max/min as `a > b ? a : b` and `a < b ? a : b` (maxps/minps on
// x86's SIMD targets, the select itself on the others) — so every target, and
// every lane of a row including its last partial vector, gives the bits the
// single-pixel path gives (tests/cut/test_row_kernels.cpp).
#pragma once

#include <cstddef>

namespace isocut::cutrow {

// One plane on one row: num = rn + bn x, den = rd + bd x (cut_view.h).
struct PlaneRow {
    float rn, rd, bn, bd;
};

// len[x] = sqrt(cx² + cy² + cz²), c = b + a x, for x in [0, W).
void rowLength(float* len, std::size_t W, float bx, float by, float bz, float ax, float ay, float az);

// For x in [0, W): lowerAcc[x] = max(lower0, plane 0's lower, plane 1's, ...),
// upperAcc[x] = min(upper0, ...), in plane order, with keep planes' bounds
// (keep) or carve planes' (!keep) as cut_view.cpp's keepBounds/carveBounds
// define them; len holds the row's ray lengths.
void foldPlanes(bool keep, float* lowerAcc, float* upperAcc, const float* len, std::size_t W,
                const PlaneRow* planes, int count, float lower0, float upper0);

// The Highway target the kernels run on now ("AVX2", "AVX3", "SSE4", ...),
// for build and benchmark reports.
const char* rowKernelTarget();

}  // namespace isocut::cutrow
