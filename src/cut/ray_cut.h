// What one ray keeps: the per-ray evaluation of a CutSet (cut/cut_set.h), made
// by CutView (cut/cut_view.h) for a pixel's ray.
//
// Per surface group a kept span [near, far] (the paper's D_near, D_far; near
// starts at 0, the eye, far at +inf = MAX_DEPTH) and a few removed open
// intervals (t0, t1), one per carved region. A depth t is visible for surface s
// when near <= t <= far for s's group and no interval of that group holds t:
// a point on a keep plane or on a carved region's face is kept. Everything
// cut gives near = +inf, far = -inf; no NaN ever appears.
//
// The renderer (casting a cut image directly) and the extraction (from the
// intersection buffer) both decide with visible() on the depth the buffer
// stores, a float, so their decisions are bitwise identical.
#pragma once

#include "cut/cut_set.h"

#include <array>
#include <cstdint>

namespace isocut {

class RayCut {
  public:
    struct Removed {
        float t0, t1;         // (t0, t1) is removed; empty when t0 >= t1
        std::uint8_t groups;  // bit g: applies to surface group g
    };

    bool visible(float t, int surface) const
    {
        const int g = groupOf_[surface];
        if (!(near_[g] <= t && t <= far_[g])) return false;
        for (int i = 0; i < removedCount_; ++i) {
            const Removed& r = removed_[i];
            if (((r.groups >> g) & 1u) && r.t0 < t && t < r.t1) return false;
        }
        return true;
    }

    int groupOf(int surface) const { return groupOf_[surface]; }
    int groupCount() const { return groupCount_; }
    float near(int group) const { return near_[group]; }
    float far(int group) const { return far_[group]; }
    int removedCount() const { return removedCount_; }
    const Removed& removed(int i) const { return removed_[i]; }

    // No depth beyond this is visible for any surface (the largest far).
    float end() const { return end_; }

    // The length L of the ray's unnormalised direction (cut/cut_view.h), for
    // CutView::crossing without recomputing it.
    float length() const { return length_; }

  private:
    friend class CutView;
    friend class CutDepthBuffers;

    const std::uint8_t* groupOf_ = nullptr;  // the CutSet's table; valid while the CutView lives
    int groupCount_ = 0;
    int removedCount_ = 0;
    float end_ = 0.0f;
    float length_ = 1.0f;
    // Only the first groupCount_ / removedCount_ entries are set: a RayCut is
    // made per pixel, and clearing the rest would cost more than the cut.
    std::array<float, CutSet::kMaxGroups> near_;
    std::array<float, CutSet::kMaxGroups> far_;
    std::array<Removed, CutSet::kMaxIntervals> removed_;
};

}  // namespace isocut
