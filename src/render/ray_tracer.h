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
#include "render/visit_lanes.h"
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
                lanesPossible_ = !brick_ && double(lo) <= double(hi);
                lanes_ = lanesPossible_;
                if (lanesPossible_) {
                    std::vector<VisitLanes::Surface> ts;
                    for (const auto& s : volume.surfaces())
                        ts.push_back({double(s.threshold),
                                      EndRange{double(lo), double(hi)}.tolerance(double(s.threshold))});
                    visitLanes_.emplace(std::move(ts));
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
    // tested together in SIMD lanes, each surface's against its threshold
    // (render/visit_lanes.h): the same hits, bit for bit, at less cost per
    // cube. The sink may still stop early.
    template <class Sink>
    TraversalCounters traceAll(const IndexRay& ray, const DepthRange& depths, Sink&& sink)
    {
        if (!lanes_) return trace(ray, depths, std::forward<Sink>(sink));
        VisitLanes& lanes = *visitLanes_;
        lanes.clear();
        cubes_.clear();
        TraversalCounters n;
        if (depths.near < depths.far) {
            auto visit = [&](const CubeSpan& span) {
                const CubeCorners corners = samples_.corners(span.cube);
                lanes.push(
                    corners,
                    CubeRay{ray.origin - openvdb::math::Vec3d(span.cube[0], span.cube[1], span.cube[2]),
                            ray.dir, span.tIn, span.tOut},
                    surfacesOf(span.cube, corners));
                cubes_.push_back(span.cube);
                return true;
            };
            n = flat_ ? flat_->traverse(ray, visit, depths.near, depths.far)
                      : hierarchical_->traverse(ray, visit, depths.near, depths.far);
        }
        lanes.test();
        for (std::size_t i = 0; i < lanes.size(); ++i)
            if (!lanes.emit(i, cubes_[i], finders_, sink)) return n;
        return n;
    }

    // trace() for the rays of a packet, a few neighbouring pixels (n <=
    // PacketSweep::kMaxLanes), each ray with its depths; sink(i, hit) takes
    // ray i's hits in its order and returns false when it wants no more.
    // Where packetsApply(), the rays sweep the flat traversal's bits together
    // (traverse/packet_sweep.h) and a cube's corners are read once for the
    // packet; the linear finder's spans are tested in lanes (visit_lanes.h),
    // a stateless finder's (exact, sampled) one visit at a time as trace()
    // tests them: each ray's hits are trace()'s, bit for bit. Otherwise, or
    // for a ray the sweep does not take, trace() one ray at a time.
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

    // Whether tracePacket() sweeps: with the flat traversal, not in a brick,
    // and for the linear finder (whose per-ray carry the lanes replace) where
    // lanesApply().
    bool packetsApply() const
    {
        return packets_ && packet_.has_value() && !brick_ && (Finder::kRayState ? lanes_ : true);
    }
    void setPackets(bool on) { packets_ = on; }

    // Whether traceAll() tests in lanes: the linear finder, the volume's
    // value bounds known (the lanes read ends against them), not a brick
    // (whose ghost cubes trace() walks), and setLanes(true).
    bool lanesApply() const { return lanes_; }
    void setLanes(bool on) { lanes_ = on && lanesPossible_; }

  private:
    // One slab of a packet's sweep: every visit's span tested in lanes, then
    // each ray's hits handed to its sink in its order. Returns the rays that
    // want no more.
    template <class Sink>
    PacketSweep::LaneMask testSlab(const IndexRay* rays, const LaneSpan* spans, int count, Sink& sink)
    {
        // The linear finder: every visit's span into the lanes, tested at
        // once. A stateless finder: each visit's corners, for visitCube below.
        const bool inLanes = lanes_;
        if (inLanes)
            visitLanes_->clear();
        else
            slabCorners_.resize(std::size_t(count));
        CubeCorners corners;
        std::uint64_t on = 1;
        for (int k = 0; k < count; ++k) {
            const CubeSpan& s = spans[k].span;
            const std::array<int, 3>& prev = spans[k > 0 ? k - 1 : 0].span.cube;
            if (k == 0 || s.cube[0] != prev[0] || s.cube[1] != prev[1] || s.cube[2] != prev[2]) {
                corners = samples_.corners(s.cube);
                if (inLanes) on = surfacesOf(s.cube, corners);
            }
            if (inLanes) {
                const IndexRay& ray = rays[spans[k].lane];
                visitLanes_->push(corners,
                                  CubeRay{ray.origin - openvdb::math::Vec3d(s.cube[0], s.cube[1], s.cube[2]),
                                          ray.dir, s.tIn, s.tOut},
                                  on);
            } else {
                slabCorners_[std::size_t(k)] = corners;
            }
        }
        if (inLanes) visitLanes_->test();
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
            auto laneSink = [&](const SurfaceHit& h) { return sink(lane, h); };
            const bool more =
                inLanes ? visitLanes_->emit(std::size_t(k), spans[k].span.cube, finders_, laneSink)
                        : visitCube(rays[lane], spans[k].span, slabCorners_[std::size_t(k)], laneSink);
            if (!more) done |= PacketSweep::LaneMask(1u << lane);
        }
        return done;
    }

    // The surfaces (bit s for surface s) whose transverse cube `cube` is, of
    // the union the traversal walks: with one surface, all of it; else where
    // its corners straddle T where the masks follow that rule, or its mask.
    std::uint64_t surfacesOf(const std::array<int, 3>& cube, const CubeCorners& corners)
    {
        const auto& surfaces = volume_->surfaces();
        const std::size_t n = surfaces.size();
        if (n == 1) return 1;
        std::uint64_t on = 0;
        if (masks_.empty()) {
            const float lo = corners.min(), hi = corners.max();
            for (std::size_t s = 0; s < n; ++s) {
                const float T = surfaces[s].threshold;
                if (hi > T && !(lo > T)) on |= std::uint64_t(1) << s;
            }
        } else {
            const openvdb::Coord c(cube[0], cube[1], cube[2]);
            for (std::size_t s = 0; s < n; ++s)
                if (masks_[s].isValueOn(c)) on |= std::uint64_t(1) << s;
        }
        return on;
    }

    template <class Sink> bool visitCube(const IndexRay& ray, const CubeSpan& span, Sink& sink)
    {
        return visitCube(ray, span, samples_.corners(span.cube), sink);
    }
    template <class Sink>
    bool visitCube(const IndexRay& ray, const CubeSpan& span, const CubeCorners& corners, Sink& sink)
    {
        const auto& surfaces = volume_->surfaces();
        const CubeRay cr{ray.origin - openvdb::math::Vec3d(span.cube[0], span.cube[1], span.cube[2]), ray.dir,
                         span.tIn, span.tOut};
        const int n = int(surfaces.size());
        if (brick_ && !volume_->ownedCubes().contains(span.cube)) {
            // A ghost cube: the finders see it (their per-ray state), the sink does not.
            for (std::uint64_t m = surfacesOf(span.cube, corners); m; m &= m - 1) {
                const int s = std::countr_zero(m);
                (void)finders_[std::size_t(s)].find(corners, cr, double(surfaces[std::size_t(s)].threshold));
            }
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
        const std::uint64_t on = surfacesOf(span.cube, corners);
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
        sortCubeHits(hits_);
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
    // The lanes (the linear finder's, traceAll's and tracePacket's): whether
    // they apply, every surface's batches, and traceAll's cubes of a ray.
    bool lanesPossible_ = false, lanes_ = false;
    std::optional<VisitLanes> visitLanes_;
    std::vector<std::array<int, 3>> cubes_;
    // tracePacket's sweep (with the flat traversal), whether it is used, and
    // a slab's visits in ray order.
    std::optional<PacketSweep> packet_;
    bool packets_ = true;
    std::vector<int> order_;
    std::vector<CubeCorners> slabCorners_;  // a stateless finder's: each visit's cube's
};

}  // namespace isocut
