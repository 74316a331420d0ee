// Where each pixel's ray can meet a transverse cube at all, found before any
// ray is traced: the boxes of the union mask's occupied leaves (and active
// tiles) are splatted onto a coarse grid over the image, cells of 4x4 pixels
// (2x2 in images under 640 pixels across: cellFor),
// each keeping the least depth at which a box covering it begins and the
// greatest at which one ends. A ray then walks only [near, far] instead of the
// whole volume's box — the empty space in front of the surface and behind the
// last of it cost one splat per leaf instead of steps or skips on every ray —
// and a ray whose cell no box covers is not traced at all (SparseLeap-style
// empty-space culling per cell).
//
// Exact, not approximate: a traversal of [t0, t1] with t0 no later than the
// entry of the first transverse cube on the ray and t1 no earlier than the exit
// of the last reports the same spans, bit for bit, as one of the whole box
// (ray_cells.h: the DDA state at t is c(t), wherever the walk began; a span's
// times are min/max with the segment's ends only when the end cuts it), so
// every hit, image and buffer is unchanged. The bounds are made conservative
// for that: a box's depths are its own (orthographic: its corners' along the
// view axis; perspective: its farthest corner's distance and its distance from
// the eye, or its bounding sphere's where the grid is rotated), widened by a
// relative margin far above rounding, and its footprint the rectangle of its
// projected corners grown by a pixel. A leaf that covers many cells is
// splatted as its occupied octants (leaf_octants.h), so the rays over its
// empty parts start nearer the surface or are culled.
#pragma once

#include "camera/camera.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace isocut {

class RenderVolume;

// The depths along one ray that can hold transverse cubes; empty (near =
// +inf) when none can.
struct DepthRange {
    double near = 0.0;
    double far = std::numeric_limits<double>::infinity();
    bool empty() const { return !(near <= far); }
};

class RayBounds {
  public:
    // Pixels per cell edge for an image this many pixels across: 2 below
    // 640, 4 from there on. Coarser cells at a small size leave a ray more
    // empty cubes before its surface, finer ones cost more splatting than
    // they save. CThead's skin and bone at 300², one thread (callgrind):
    // castImage 409 M instructions with cells of 4 pixels, 402 M with 1,
    // 401 M with 2 (12.3, 9.5 and about 10.4 steps a ray); at 1024², cells of
    // 2 cut the steps from 6.6 to 6.1 a ray and the time not at all.
    static int cellFor(int width) { return width < 640 ? 2 : 4; }
    int cell() const { return 1 << shift_; }
    // From this many occupied boxes on, threads splat into their own grids,
    // merged by min / max (the same cells as one thread's, in any order).
    // Every cast of a view pays the splat before its first ray: CThead's skin
    // and bone at 1024² took 2.7–3.9 ms on one thread, 1.9–2.3 ms on two (the
    // copies and the merge included; bench_cast BM_RayBoundsCThead).
    static constexpr std::size_t kParallelBoxes = 1024;

    // No bounds: every ray walks the whole box (listed rays, the baseline).
    RayBounds() = default;
    RayBounds(const RenderVolume& volume, const Camera& camera)
        : RayBounds(volume, camera, cellFor(camera.width))
    {
    }
    // With cells of `cell` pixels, a power of two (rounded down to one; the
    // tests hold each size to the bounds). A shift, not a division, maps a
    // pixel to its cell: at() runs once a pixel.
    RayBounds(const RenderVolume& volume, const Camera& camera, int cell);

    // Where pixel (x, y)'s ray can meet transverse cubes.
    DepthRange at(int x, int y) const
    {
        if (cells_.empty()) return DepthRange{};
        return cells_[std::size_t(y >> shift_) * std::size_t(cellsX_) + std::size_t(x >> shift_)];
    }

    // Cells no box covers (their rays are never traced), of all cells.
    std::uint64_t emptyCells() const;
    std::uint64_t cellCount() const { return cells_.size(); }

  private:
    int shift_ = 0, cellsX_ = 0, cellsY_ = 0;  // cells of 2^shift_ pixels
    std::vector<DepthRange> cells_;
};

}  // namespace isocut
