// A cut: planes that remove parts of the surfaces, in world space (paper §4,
// and beyond it: carved regions, per-surface cuts).
//
//  - Keep planes keep their positive half-space, (X − P)·N >= 0; a point on
//    the plane is kept. Several keep planes keep the intersection.
//  - Carve planes with the same region id remove, together, the intersection
//    of their negative half-spaces (X − P)·N < 0: a convex region (a box corner
//    from three planes, a wedge from two). Several regions remove their union.
//  - Each plane applies to the surfaces in its mask only. For surface s the
//    cut is the one made by the planes whose mask holds s (so a carve region
//    whose planes have different masks is, for a surface, the region of the
//    planes that apply to it).
//
// Surfaces that the same planes apply to form one group: per ray, a cut is a
// near/far pair per group and a few removed intervals (cut/ray_cut.h). CutSet
// works those groups out once.
#pragma once

#include "util/limits.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

enum class CutMode : std::uint8_t { Keep, Carve };

using SurfaceMask = std::uint64_t;  // bit s = surface s, s < kMaxSurfaces
static_assert(kMaxSurfaces <= 64, "a SurfaceMask holds one bit per surface");
inline constexpr SurfaceMask kAllSurfaces = ~SurfaceMask(0);

// The mask of the listed surface indices; throws isocut::Error for an index
// outside 0..kMaxSurfaces-1.
SurfaceMask surfaceMask(std::span<const int> surfaces);

struct CutPlane {
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};  // any non-zero length
    CutMode mode = CutMode::Keep;
    int region = 0;  // carve: planes with the same id form one region
    SurfaceMask surfaces = kAllSurfaces;
};

class CutSet {
  public:
    static constexpr int kMaxPlanes = 64;
    static constexpr int kMaxGroups = 8;     // distinct per-surface plane combinations
    static constexpr int kMaxIntervals = 8;  // carve regions, counted per distinct plane subset

    CutSet();  // no planes: everything is kept

    // Validates and normalises. Throws isocut::Error naming the plane index for
    // a zero or non-finite normal, a non-finite or absurdly far point (beyond
    // 1e15), an empty surface mask; and for more planes, groups or regions
    // than the limits above.
    explicit CutSet(std::vector<CutPlane> planes);

    const std::vector<CutPlane>& planes() const { return planes_; }  // normals unit length
    bool empty() const { return planes_.empty(); }
    bool hasCarve() const { return !intervals_.empty(); }

    int groupCount() const { return int(groups_.size()); }
    int groupOf(int surface) const { return groupOf_[std::size_t(surface)]; }
    const std::array<std::uint8_t, kMaxSurfaces>& groupTable() const { return groupOf_; }
    const std::vector<int>& keepPlanes(int group) const { return groups_[std::size_t(group)]; }

    // A removed interval: the planes of one region that apply to some groups.
    struct Interval {
        std::vector<int> planes;
        std::uint8_t groups = 0;  // bit g = applies to group g
    };
    const std::vector<Interval>& intervals() const { return intervals_; }

  private:
    std::vector<CutPlane> planes_;
    std::array<std::uint8_t, kMaxSurfaces> groupOf_{};
    std::vector<std::vector<int>> groups_;  // keep planes per group
    std::vector<Interval> intervals_;
};

}  // namespace isocut
