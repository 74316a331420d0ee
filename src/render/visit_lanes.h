// The spans of a walk's visits tested in SIMD lanes for every surface at
// once, and read back visit by visit as RayTracer::trace() would have found
// them: what traceAll (one ray's visits) and tracePacket (one slab's visits of
// a packet's rays) share.
//
// Each surface's spans go to its own LinearSpanBatch (intersect/
// linear_lanes.h) with its threshold, since the lanes test one T. A visit of
// a cube that is one surface's only gives that surface's hits in the
// finder's order; a cube of several surfaces gives theirs gathered surface
// by surface and sorted as trace() sorts them (sortCubeHits, surface_hit.h), so
// the order is trace()'s, bit for bit. Spans the lanes leave (Fallback) go to
// that surface's finder alone: the linear finder's carry changes no bit.
//
// Include from .cpp files only (through ray_tracer.h): SurfaceHit pulls in
// OpenVDB's math.
#pragma once

#include "intersect/linear_lanes.h"
#include "render/surface_hit.h"

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace isocut {

class VisitLanes {
  public:
    struct Surface {
        double threshold = 0.0;
        double tolerance = 0.0;  // the finder's first: EndRange{lo, hi}.tolerance(threshold)
    };
    explicit VisitLanes(std::vector<Surface> surfaces)
        : surfaces_(std::move(surfaces)), batches_(surfaces_.size())
    {
    }

    void clear()
    {
        visits_ = 0;
        for (auto& b : batches_) b.clear();
    }
    // The next visit (numbered from 0): its cube's corners, its span, and
    // the surfaces whose cube it is (bit s for surface s; ignored with one
    // surface, whose every visit is its cube's). Inline for one surface,
    // into the traversal's visit.
    [[gnu::always_inline]] void push(const CubeCorners& corners, const CubeRay& span, std::uint64_t surfaces)
    {
        if (batches_.size() == 1) {
            batches_[0].push(corners, span);
            ++visits_;
            return;
        }
        pushSeveral(corners, span, surfaces);
    }
    std::size_t size() const { return visits_; }

    void test()
    {
        for (std::size_t s = 0; s < batches_.size(); ++s)
            if (batches_[s].size()) batches_[s].test(surfaces_[s].threshold, surfaces_[s].tolerance);
    }

    // After test(): visit k's hits, in trace()'s order, to sink(SurfaceHit)
    // until it returns false; returns whether it never did. finders[s] is
    // surface s's (for the spans the lanes leave); cube is the visit's.
    template <class Finder, class Sink>
    bool emit(std::size_t k, const std::array<int, 3>& cube, std::vector<Finder>& finders, Sink&& sink)
    {
        if (batches_.size() == 1) return emitSurface(0, k, cube, finders[0], sink);
        const std::uint64_t on = on_[k];
        if (!on) return true;
        const std::size_t n = batches_.size();
        if (!(on & (on - 1))) {
            const int s = std::countr_zero(on);
            return emitSurface(s, slot_[k * n + std::size_t(s)], cube, finders[std::size_t(s)], sink);
        }
        hits_.clear();
        for (std::uint64_t m = on; m; m &= m - 1) {
            const int s = std::countr_zero(m);
            (void)emitSurface(s, slot_[k * n + std::size_t(s)], cube, finders[std::size_t(s)],
                              [&](const SurfaceHit& h) {
                                  hits_.push_back(h);
                                  return true;
                              });
        }
        sortCubeHits(hits_);
        for (const SurfaceHit& h : hits_)
            if (!sink(h)) return false;
        return true;
    }

  private:
    [[gnu::noinline]] void pushSeveral(const CubeCorners& corners, const CubeRay& span,
                                       std::uint64_t surfaces)
    {
        const std::size_t n = batches_.size();
        if (visits_ >= on_.size()) {  // grown by doubling, reused from ray to ray
            on_.resize(2 * visits_ + 16);
            slot_.resize(on_.size() * n);
        }
        on_[visits_] = surfaces;
        std::uint32_t* slot = slot_.data() + visits_ * n;
        for (std::uint64_t m = surfaces; m; m &= m - 1) {
            const std::size_t s = std::size_t(std::countr_zero(m));
            slot[s] = std::uint32_t(batches_[s].size());
            batches_[s].push(corners, span);
        }
        ++visits_;
    }

    template <class Finder, class Sink>
    [[gnu::always_inline]] bool emitSurface(int s, std::size_t i, const std::array<int, 3>& cube,
                                            Finder& finder, Sink&& sink)
    {
        const LinearSpanBatch& b = batches_[std::size_t(s)];
        switch (b.result(i)) {
        case LinearSpanBatch::Result::None:
            return true;
        case LinearSpanBatch::Result::Hit: {
            const Hit h = b.hit(i);
            return sink(SurfaceHit{h.t, s, h.kind, cube, h.point});
        }
        case LinearSpanBatch::Result::Fallback: {
            const auto [corners, span] = b.span(i);
            finder.beginRay();
            for (const Hit& h : finder.find(corners, span, surfaces_[std::size_t(s)].threshold))
                if (!sink(SurfaceHit{h.t, s, h.kind, cube, h.point})) return false;
            return true;
        }
        }
        return true;
    }

    std::vector<Surface> surfaces_;
    std::vector<LinearSpanBatch> batches_;
    std::size_t visits_ = 0;
    // Several surfaces: each visit's surfaces, and its span's index in each
    // of their batches (visit k, surface s at k * (the number of surfaces) + s).
    std::vector<std::uint64_t> on_;
    std::vector<std::uint32_t> slot_;
    std::vector<SurfaceHit> hits_;
};

}  // namespace isocut
