// A CutSet seen from one camera: the per-plane quantities of the paper's depth
// buffers, folded once so that a pixel's cut costs a few multiply-adds.
//
// For plane k and pixel (x, y), with E the ray origin, D the unit direction,
//   t_k = ((P_k − E)·N_k) / (D·N_k).
// A perspective camera's unnormalised direction d = D·L is affine in x and y,
// and E fixed; an orthographic one's E is affine and D fixed. So both read
//   t_k = num_k(x, y) · L(x, y) / den_k(x, y),
// num and den affine in (x, y), L = |d| (perspective) or 1. A plane counts as
// parallel to the ray when |D·N| <= kParallelTolerance (|D| = |N| = 1): it then
// keeps the whole ray if E is on or above it, and cuts it all otherwise.
//
// The arithmetic is float and every path evaluates the same expressions in the
// same order (Row, ray(), crossing()), so a row evaluated by the vector kernels
// (cut/row_kernels.h, whichever SIMD target the CPU gets) and one pixel
// evaluated alone agree to the bit: IEEE operations are exact functions of
// their inputs whatever the instruction width. (This relies on no -ffast-math
// and no FMA contraction: the cut module builds with -ffp-contract=off, which
// is also GCC's ISO mode's default; src/CMakeLists.txt.)
#pragma once

#include "camera/camera.h"
#include "cut/cut_set.h"
#include "cut/ray_cut.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace isocut {

class CutView {
  public:
    static constexpr float kParallelTolerance = 1e-6f;

    CutView(const Camera& camera, const CutSet& cuts);  // validates the camera

    int width() const { return width_; }
    int height() const { return height_; }
    const CutSet& cuts() const { return cuts_; }
    const RayGenerator& rays() const { return rays_; }

    // The cut of pixel (x, y)'s ray, y = 0 the top row.
    RayCut ray(int x, int y) const;

    // Where plane k crosses pixel (x, y)'s ray: t and whether the plane faces
    // along the ray (D·N > 0); parallel planes report parallel = true.
    struct Crossing {
        float t;
        bool parallel;
        bool facing;
    };
    Crossing crossing(int plane, int x, int y) const;
    // The same, with the pixel's ray length given (RayCut::length()).
    Crossing crossing(int plane, int x, int y, float length) const;

    // Pixel (x, y)'s ray length L as RayCut::length() reports it (1 when the
    // set has no planes).
    float rayLength(int x, int y) const;

    // Pixel (x, y)'s ray from the cut's own float coefficients, given its
    // length (RayCut::length()): rays().pixelRay() to float precision without
    // its double normalisation, for per-pixel work such as shading a cap.
    Ray pixelRay(int x, int y, float length) const;

    // One image row of cuts, for loops over pixels; reuse it across rows (it
    // allocates only when the width or the set's size grows).
    class Row {
      public:
        const float* length() const { return data_.data(); }  // L per pixel (RayCut::length())
        const float* near(int group) const { return &data_[std::size_t(1 + group) * width_]; }
        const float* far(int group) const { return &data_[std::size_t(1 + groups_ + group) * width_]; }
        const float* t0(int i) const { return &data_[std::size_t(1 + 2 * groups_ + i) * width_]; }
        const float* t1(int i) const
        {
            return &data_[std::size_t(1 + 2 * groups_ + intervals_ + i) * width_];
        }
        RayCut at(int x) const;  // equals CutView::ray(x, y) of the row's y (inline: made per pixel)

      private:
        friend class CutView;
        float* slot(int i) { return &data_[std::size_t(i) * width_]; }
        // L (1 without planes), near per group, far per group, t0 and t1 per interval.
        std::vector<float> data_;
        std::size_t width_ = 0;
        int groups_ = 0;
        int intervals_ = 0;
        const CutView* view_ = nullptr;
    };
    void evaluateRow(int y, Row& row) const;

  private:
    struct Coefficients {
        float an, bn, cn;  // num = (an + cn*y) + bn*x
        float ad, bd, cd;  // den = (ad + cd*y) + bd*x
    };
    float lengthAt(float fx, float fy) const;  // L, whether or not the set has planes

    CutSet cuts_;
    RayGenerator rays_;
    int width_, height_;
    bool perspective_;
    float d0_[3], dx_[3], dy_[3];  // perspective: unnormalised direction = (d0 + dy*y) + dx*x
    std::vector<Coefficients> coef_;
};

inline RayCut CutView::Row::at(int x) const
{
    RayCut r;
    r.groupOf_ = view_->cuts_.groupTable().data();
    r.groupCount_ = groups_;
    r.end_ = -std::numeric_limits<float>::infinity();
    const std::size_t i = std::size_t(x);
    r.length_ = data_[i];
    for (int g = 0; g < groups_; ++g) {
        r.near_[std::size_t(g)] = near(g)[i];
        r.far_[std::size_t(g)] = far(g)[i];
        r.end_ = std::max(r.end_, r.far_[std::size_t(g)]);
    }
    const auto& intervals = view_->cuts_.intervals();
    r.removedCount_ = intervals_;
    for (int k = 0; k < intervals_; ++k)
        r.removed_[std::size_t(k)] = {t0(k)[i], t1(k)[i], intervals[std::size_t(k)].groups};
    return r;
}

}  // namespace isocut
