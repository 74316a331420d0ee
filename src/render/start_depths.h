// Where each pixel's ray can first meet a transverse cube, found before any
// ray is traced: the boxes of the union mask's occupied leaves (and active
// tiles) are splatted onto a coarse grid over the image, cells of 4x4 pixels,
// each keeping the least depth at which a box covering it begins. A ray then
// starts its traversal there instead of at the volume's box, and a ray whose
// cell no box covers is not traced at all (empty-space culling per cell,
// SparseLeap-style: the empty space in front of the surface costs one splat
// per leaf instead of skips on every ray).
//
// Exact, not approximate: a traversal started at t0 no later than the entry of
// the first transverse cube on the ray reports the same spans, bit for bit, as
// one started at the box (ray_cells.h: the DDA state at t is c(t), wherever
// the walk began), so every hit, image and buffer is unchanged. The bounds are
// made conservative for that: a box's bound is the distance from the eye (the
// image plane, orthographic) to its bounding sphere, less a relative margin
// far above rounding, and its footprint the rectangle of its projected
// corners grown by a pixel.
#pragma once

#include "camera/camera.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace isocut {

class RenderVolume;

class StartDepths {
  public:
    static constexpr int kCell = 4;  // pixels per cell edge

    // No bounds: every ray starts at 0 (listed rays, tests).
    StartDepths() = default;
    StartDepths(const RenderVolume& volume, const Camera& camera);

    // A lower bound on the t of the first transverse cube along pixel (x, y)'s
    // ray, +inf when the ray meets none.
    double at(int x, int y) const
    {
        if (cells_.empty()) return 0.0;
        return cells_[std::size_t(y / kCell) * std::size_t(cellsX_) + std::size_t(x / kCell)];
    }

    // Cells no box covers (their rays are never traced), of all cells.
    std::uint64_t emptyCells() const;
    std::uint64_t cellCount() const { return cells_.size(); }

  private:
    int cellsX_ = 0, cellsY_ = 0;
    std::vector<double> cells_;
};

}  // namespace isocut
