// The per-ray core every renderer shares: walk the union of the surfaces'
// transverse cubes with one of the two traversals, run the hit finder of each
// surface whose cube it is, and hand the hits to a sink in depth order. The
// sink returns false to stop (first-hit images) or true to go on (the
// intersection buffer, hit counts, probes). tracePacket does the same for a
// few neighbouring pixels' rays at once, each with its sink (traverse/
// packet_sweep.h).
//
// A template over the finder type (withFinder picks it once per tile) and the
// sink; one RayTracer per thread (finders keep per-ray state, the
// hierarchical traversal and the sample reader ValueAccessors and caches).
// A brick of a larger volume (RenderVolume::isBrick) walks its ghost cubes
// as any other, so that per-ray finder state is what one process would
// have, and drops their hits: each hit comes from the one brick owning its cube.
//
// Include from .cpp files only: it pulls in OpenVDB.
#pragma once

#include "intersect/cube_ray.h"
#include "intersect/linear_lanes.h"
#include "render/ray_bounds.h"
#include "render/render_settings.h"
#include "render/render_volume.h"
#include "render/surface_hit.h"
#include "traverse/flat_dda.h"
#include "traverse/hierarchical_dda.h"
#include "traverse/packet_sweep.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace isocut {

template <class Finder> class RayTracer {
  public:
    // traversal must be Flat or Hierarchical (resolve Auto before).
    RayTracer(const RenderVolume& volume, TraversalKind traversal, const Finder& finder)
        : volume_(&volume), brick_(volume.isBrick()), samples_(volume.samples()),
          finders_(volume.surfaceCount(), finder)
    {
        if (traversal == TraversalKind::Hierarchical)
            hierarchical_.emplace(volume.hierarchical());
        else
            flat_.emplace(volume.flatTraversal());
        if (flat_) packet_.emplace(flat_->bits(), flat_->box(), flat_->domain());
        if (volume.surfaceCount() > 1 && !volume.masksFollowCorners())
            for (const auto& s : volume.surfaces()) masks_.emplace_back(s.mask->tree());
        if constexpr (requires(Finder f) { f.setValueBounds(0.0, 0.0); }) {
            const auto [lo, hi] = volume.valueBounds();
            for (auto& f : finders_) f.setValueBounds(double(lo), double(hi));
            if constexpr (std::is_same_v<Finder, LinearFinder>) {
                lanesPossible_ = volume.surfaceCount() == 1 && !brick_ && double(lo) <= double(hi);
                lanes_ = lanesPossible_;
                if (lanesPossible_) {
                    laneT_ = double(volume.surfaces().front().threshold);
                    laneTolerance_ = EndRange{double(lo), double(hi)}.tolerance(laneT_);
                }
            }
        }
    }

    // The tracer's reader of the density (for normals at the hits it found).
    SampleReader& samples() { return samples_; }

    template <class Sink>
    TraversalCounters trace(const IndexRay& ray, Sink&& sink, double tMin = 0.0,
                            double tMax = std::numeric_limits<double>::infinity())
    {
        if (!(tMin < tMax)) return {};  // culled before tracing (ray_bounds.h): nothing to meet
        for (auto& f : finders_) f.beginRay();
        auto visit = [&](const CubeSpan& span) { return visitCube(ray, span, sink); };
        if (flat_) return flat_->traverse(ray, visit, tMin, tMax);
        return hierarchical_->traverse(ray, visit, tMin, tMax);
    }

    // The same within depth bounds (ray_loop.h's LoopRay::depths): no
    // transverse cube lies outside them, so the hits are those of trace(ray, sink).
    template <class Sink> TraversalCounters trace(const IndexRay& ray, const DepthRange& depths, Sink&& sink)
    {
        return trace(ray, std::forward<Sink>(sink), depths.near, depths.far);
    }

    // trace() for a sink that takes every hit (it returns true until the
    // ray's end: the intersection buffer, probes). Where lanesApply(), the
    // ray is walked first and the spans of its transverse cubes are then
    // tested together in SIMD lanes (intersect/linear_lanes.h): the same hits,
    // bit for bit, at less cost per cube. The sink may still stop early.
    template <class Sink>
    TraversalCounters traceAll(const IndexRay& ray, const DepthRange& depths, Sink&& sink)
    {
        if (!lanes_) return trace(ray, depths, std::forward<Sink>(sink));
        batch_.clear();
        cubes_.clear();
        TraversalCounters n;
        if (depths.near < depths.far) {
            auto visit = [&](const CubeSpan& span) {
                batch_.push(
                    samples_.corners(span.cube),
                    CubeRay{ray.origin - openvdb::math::Vec3d(span.cube[0], span.cube[1], span.cube[2]),
                            ray.dir, span.tIn, span.tOut});
                cubes_.push_back(span.cube);
                return true;
            };
            n = flat_ ? flat_->traverse(ray, visit, depths.near, depths.far)
                      : hierarchical_->traverse(ray, visit, depths.near, depths.far);
        }
        batch_.test(laneT_, laneTolerance_);
        for (std::size_t i = 0; i < batch_.size(); ++i) {
            switch (batch_.result(i)) {
            case LinearSpanBatch::Result::None:
                break;
            case LinearSpanBatch::Result::Hit: {
                const Hit h = batch_.hit(i);
                if (!sink(SurfaceHit{h.t, 0, h.kind, cubes_[i], h.point})) return n;
                break;
            }
            case LinearSpanBatch::Result::Fallback: {
                // The finder on this span alone: its carry changes no bit.
                const auto [corners, cr] = batch_.span(i);
                Finder& f = finders_[0];
                f.beginRay();
                for (const Hit& h : f.find(corners, cr, laneT_))
                    if (!sink(SurfaceHit{h.t, 0, h.kind, cubes_[i], h.point})) return n;
                break;
            }
            }
        }
        return n;
    }

    // trace() for the rays of a packet, a few neighbouring pixels (n <=
    // PacketSweep::kMaxLanes), each ray with its depths; sink(i, hit) takes
    // ray i's hits in its order and returns false when it wants no more.
    // Where packetsApply(), the rays sweep the flat traversal's bits together
    // (traverse/packet_sweep.h), a cube's corners are read once for the
    // packet and its spans are tested in lanes (linear_lanes.h): each ray's
    // hits are trace()'s, bit for bit. Otherwise, or for a ray the sweep does
    // not take, trace() one ray at a time.
    template <class Sink>
    TraversalCounters tracePacket(const IndexRay* rays, const DepthRange* depths, int n, Sink&& sink)
    {
        assert(n >= 0 && n <= PacketSweep::kMaxLanes);
        TraversalCounters counters;
        const PacketSweep::LaneMask all = (PacketSweep::LaneMask(1) << n) - 1;  // n <= 16
        PacketSweep::LaneMask single = all;
        if (packetsApply()) {
            double tMin[PacketSweep::kMaxLanes], tMax[PacketSweep::kMaxLanes];
            for (int i = 0; i < n; ++i) {
                tMin[i] = depths[i].near;
                tMax[i] = depths[i].far;
            }
            const std::uint64_t tested = packet_->cubesTested(), visited = packet_->cubesVisited();
            single = packet_->sweep(rays, tMin, tMax, n, [&](const LaneSpan* spans, int count) {
                return testSlab(rays, spans, count, sink);
            });
            counters.cubesStepped += packet_->cubesTested() - tested;
            counters.cubesVisited += packet_->cubesVisited() - visited;
            counters.packetRays += std::uint64_t(std::popcount(all & ~single));
        }
        for (int i = 0; i < n; ++i)
            if ((single >> i) & 1u)
                counters += trace(rays[i], depths[i], [&](const SurfaceHit& h) { return sink(i, h); });
        return counters;
    }

    // Whether tracePacket() sweeps: where lanesApply(), with the flat traversal.
    bool packetsApply() const { return lanes_ && packets_ && packet_.has_value(); }
    void setPackets(bool on) { packets_ = on; }

    // Whether traceAll() tests in lanes: the linear finder, one surface,
    // the volume's value bounds known (the lanes read ends against them),
    // not a brick (whose ghost cubes trace() walks), and setLanes(true).
    bool lanesApply() const { return lanes_; }
    void setLanes(bool on) { lanes_ = on && lanesPossible_; }

  private:
    // One slab of a packet's sweep: every visit's span tested in lanes, then
    // each ray's hits handed to its sink in its order. Returns the rays that
    // want no more.
    template <class Sink>
    PacketSweep::LaneMask testSlab(const IndexRay* rays, const LaneSpan* spans, int count, Sink& sink)
    {
        batch_.clear();
        CubeCorners corners;
        for (int k = 0; k < count; ++k) {
            const CubeSpan& s = spans[k].span;
            const std::array<int, 3>& prev = spans[k > 0 ? k - 1 : 0].span.cube;
            if (k == 0 || s.cube[0] != prev[0] || s.cube[1] != prev[1] || s.cube[2] != prev[2])
                corners = samples_.corners(s.cube);
            const IndexRay& ray = rays[spans[k].lane];
            batch_.push(corners, CubeRay{ray.origin - openvdb::math::Vec3d(s.cube[0], s.cube[1], s.cube[2]),
                                         ray.dir, s.tIn, s.tOut});
        }
        batch_.test(laneT_, laneTolerance_);
        // Each ray's visits in its order: grouped by lane (counted), then
        // by tIn within a lane (a ray's visits of one slab are few and never
        // share a tIn).
        std::array<int, PacketSweep::kMaxLanes + 1> start{};
        for (int k = 0; k < count; ++k) ++start[std::size_t(spans[k].lane) + 1];
        for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
        order_.resize(std::size_t(count));
        std::array<int, PacketSweep::kMaxLanes> fill;
        std::copy_n(start.begin(), fill.size(), fill.begin());
        for (int k = 0; k < count; ++k) {
            const std::size_t lane = std::size_t(spans[k].lane);
            int at = fill[lane]++;
            // Insertion into the lane's run, by tIn.
            while (at > start[lane] && spans[order_[std::size_t(at - 1)]].span.tIn > spans[k].span.tIn) {
                order_[std::size_t(at)] = order_[std::size_t(at - 1)];
                --at;
            }
            order_[std::size_t(at)] = k;
        }
        PacketSweep::LaneMask done = 0;
        for (const int k : order_) {
            const int lane = spans[k].lane;
            if ((done >> lane) & 1u) continue;
            const std::array<int, 3>& cube = spans[k].span.cube;
            switch (batch_.result(std::size_t(k))) {
            case LinearSpanBatch::Result::None:
                break;
            case LinearSpanBatch::Result::Hit: {
                const Hit h = batch_.hit(std::size_t(k));
                if (!sink(lane, SurfaceHit{h.t, 0, h.kind, cube, h.point})) done |= 1u << lane;
                break;
            }
            case LinearSpanBatch::Result::Fallback: {
                const auto [c, cr] = batch_.span(std::size_t(k));
                Finder& f = finders_[0];
                f.beginRay();
                for (const Hit& h : f.find(c, cr, laneT_))
                    if (!sink(lane, SurfaceHit{h.t, 0, h.kind, cube, h.point})) {
                        done |= 1u << lane;
                        break;
                    }
                break;
            }
            }
        }
        return done;
    }

    template <class Sink> bool visitCube(const IndexRay& ray, const CubeSpan& span, Sink& sink)
    {
        const auto& surfaces = volume_->surfaces();
        const CubeCorners corners = samples_.corners(span.cube);
        const CubeRay cr{ray.origin - openvdb::math::Vec3d(span.cube[0], span.cube[1], span.cube[2]), ray.dir,
                         span.tIn, span.tOut};
        const int n = int(surfaces.size());
        // Whether the cube is one of surface s's (several surfaces only): its
        // corners straddle T where the masks follow that rule, else its mask.
        float lo = 0, hi = 0;
        if (n > 1 && masks_.empty()) {
            lo = corners.min();
            hi = corners.max();
        }
        const auto onSurface = [&](int s) {
            if (masks_.empty()) {
                const float T = surfaces[std::size_t(s)].threshold;
                return hi > T && !(lo > T);
            }
            return masks_[std::size_t(s)].isValueOn(openvdb::Coord(span.cube[0], span.cube[1], span.cube[2]));
        };
        if (brick_ && !volume_->ownedCubes().contains(span.cube)) {
            // A ghost cube: the finders see it (their per-ray state), the sink does not.
            for (int s = 0; s < n; ++s)
                if (n == 1 || onSurface(s))
                    (void)finders_[std::size_t(s)].find(corners, cr,
                                                        double(surfaces[std::size_t(s)].threshold));
            return true;
        }
        if (n == 1) {
            for (const Hit& h : finders_[0].find(corners, cr, double(surfaces[0].threshold)))
                if (!sink(SurfaceHit{h.t, 0, h.kind, span.cube, h.point})) return false;
            return true;
        }
        // Several surfaces. Most cubes are one surface's only: its finder's
        // hits are in t order already (what the sort below, stable at these
        // sizes, leaves them in), so they go straight to the sink.
        std::uint64_t on = 0;
        for (int s = 0; s < n; ++s)
            if (onSurface(s)) on |= std::uint64_t(1) << s;
        if (!(on & (on - 1))) {
            if (!on) return true;
            const int s = std::countr_zero(on);
            for (const Hit& h :
                 finders_[std::size_t(s)].find(corners, cr, double(surfaces[std::size_t(s)].threshold)))
                if (!sink(SurfaceHit{h.t, s, h.kind, span.cube, h.point})) return false;
            return true;
        }
        // Gather each surface's hits, then emit by t.
        hits_.clear();
        for (int s = 0; s < n; ++s) {
            if (!((on >> s) & 1u)) continue;
            for (const Hit& h :
                 finders_[std::size_t(s)].find(corners, cr, double(surfaces[std::size_t(s)].threshold)))
                hits_.push_back(SurfaceHit{h.t, s, h.kind, span.cube, h.point});
        }
        std::sort(hits_.begin(), hits_.end(), [](const SurfaceHit& a, const SurfaceHit& b) {
            return a.t < b.t || (a.t == b.t && a.surface < b.surface);
        });
        for (const SurfaceHit& h : hits_)
            if (!sink(h)) return false;
        return true;
    }

    const RenderVolume* volume_;
    bool brick_ = false;
    SampleReader samples_;
    // Per surface, its transverse cubes (several surfaces whose masks need
    // not follow their corners only): the mask's leaves, one bit per cube.
    std::vector<openvdb::tree::ValueAccessor<const openvdb::MaskTree, false>> masks_;
    std::optional<FlatDda> flat_;
    std::optional<HierarchicalDda> hierarchical_;
    std::vector<Finder> finders_;
    std::vector<SurfaceHit> hits_;
    // traceAll's lanes: whether they apply, the threshold and the finder's
    // first tolerance, and the ray's spans and their cubes.
    bool lanesPossible_ = false, lanes_ = false;
    double laneT_ = 0.0, laneTolerance_ = 0.0;
    LinearSpanBatch batch_;
    std::vector<std::array<int, 3>> cubes_;
    // tracePacket's sweep (with the flat traversal), whether it is used, and
    // a slab's visits in ray order.
    std::optional<PacketSweep> packet_;
    bool packets_ = true;
    std::vector<int> order_;
};

}  // namespace isocut
