// The paper's near and far depth buffers, materialised for a whole image: per
// surface group a D_near and a D_far image, and per carved interval its t0 and
// t1 images, built row by row in parallel (TBB) from a CutView.
//
// Extraction does not need them (it evaluates each row as it goes, which
// saves writing and re-reading 8 bytes per pixel); they are for showing the
// buffers, for a renderer that wants a cut per pixel at random, and for tests.
// at(x, y) equals CutView::ray(x, y) bit for bit.
#pragma once

#include "cut/cut_view.h"

#include <vector>

namespace isocut {

class CutDepthBuffers {
  public:
    explicit CutDepthBuffers(const CutView& view);

    int width() const { return width_; }
    int height() const { return height_; }

    // D_near / D_far of surface group g at pixel (x, y).
    float near(int g, int x, int y) const { return near_[plane(g, x, y)]; }
    float far(int g, int x, int y) const { return far_[plane(g, x, y)]; }

    RayCut at(int x, int y) const;

  private:
    std::size_t plane(int g, int x, int y) const
    {
        return (std::size_t(g) * std::size_t(height_) + std::size_t(y)) * std::size_t(width_) +
               std::size_t(x);
    }

    const CutView* view_;
    int width_, height_, groups_, intervals_;
    std::vector<float> near_, far_, t0_, t1_;  // [group or interval][y][x]
};

}  // namespace isocut
