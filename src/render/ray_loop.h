// The one loop every caster runs (castImage, castBuffer, probeRays, the
// accuracy bench): the rays are cut into tiles, the tiles run in parallel on
// TBB, each thread keeps one RayTracer (its traversal state, the finders'
// per-ray state, the sample reader's caches) and one tally, and at the end the
// tallies fold into CastStats. Cancel and progress are polled per tile. What a
// caster does with the hits of a ray is its own (a sink per ray, see
// ray_tracer.h), and so is the per-tile state it keeps (a sample maker, a
// buffer chunk): the tile function receives the tile's tracer and tally and a
// `rays` callable that walks the tile's rays.
//
// Why one loop: a faster way to walk a tile's rays (culling, packets, a
// cheaper set-up) is written here once and every caster has it.
//
// Include from .cpp files only: it pulls in OpenVDB through ray_tracer.h.
#pragma once

#include "camera/camera.h"
#include "render/cast_buffer.h"
#include "render/index_ray.h"
#include "render/ray_bounds.h"
#include "render/ray_tracer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

namespace isocut {

// What one thread counted, folded into CastStats at the end.
struct CastTally {
    std::uint64_t hits = 0, normals = 0, textureLookups = 0;
    TraversalCounters counters;
};

// One ray of the loop: its place in the image (or list), the world ray (the
// camera's; for listed index rays the same as the index ray), the index ray
// the traversal walks, and the depths along it that can hold transverse cubes
// (ray_bounds.h; empty when it meets none). Pass them to RayTracer::trace;
// they change no hit.
struct LoopRay {
    int x = 0, y = 0;
    Ray world;
    IndexRay index;
    DepthRange depths;
    // No transverse cube lies on the ray: trace() gives no hit (its own test,
    // !(near < far)). Half or more of a view's pixels: their world and index
    // rays are not computed (left default), and a caster may write its
    // no-hit result without tracing.
    bool culled() const { return !(depths.near < depths.far); }
};

// The camera's rays, one through each pixel centre, with their depth bounds.
class PixelRays {
  public:
    // rayBounds false: every ray walks the whole volume's box (the baseline).
    PixelRays(const RenderVolume& volume, const Camera& camera, bool rayBounds = true)
        : gen_(camera), worldToIndex_(volume.worldToIndex()),
          bounds_(rayBounds ? RayBounds(volume, camera) : RayBounds())
    {
    }
    int width() const { return gen_.camera().width; }
    int height() const { return gen_.camera().height; }
    static constexpr int kTile = 16;  // 16x16 pixels per tile
    int tileWidth() const { return kTile; }
    int tileHeight() const { return kTile; }
    LoopRay at(int x, int y) const
    {
        LoopRay r;
        r.x = x;
        r.y = y;
        r.depths = bounds_.at(x, y);
        if (r.culled()) return r;
        r.world = gen_.pixelRay(x, y);
        r.index = indexRay(r.world, worldToIndex_);
        return r;
    }

  private:
    RayGenerator gen_;
    glm::dmat4 worldToIndex_;
    RayBounds bounds_;
};

// Index rays given as a list (probe mode): x is the index, y = 0.
class ListedRays {
  public:
    explicit ListedRays(std::span<const IndexRay> rays) : rays_(rays) {}
    int width() const { return int(rays_.size()); }
    int height() const { return 1; }
    int tileWidth() const { return 64; }
    int tileHeight() const { return 1; }
    LoopRay at(int x, int) const
    {
        LoopRay r;
        r.x = x;
        const IndexRay& q = rays_[std::size_t(x)];
        r.index = q;
        r.world = Ray{{q.origin[0], q.origin[1], q.origin[2]}, {q.dir[0], q.dir[1], q.dir[2]}};
        return r;
    }

  private:
    std::span<const IndexRay> rays_;
};

// Runs tile(tracer, tally, rays) for every tile of source, in parallel, where
// rays(fn) calls fn(const LoopRay&) for each ray of the tile, rows then
// columns. traversal must be resolved (not Auto). Returns false when
// control.cancel was seen (some tiles then never ran); stats gets rays, the
// traversal used, the tallies and the seconds either way. finder is a
// concrete finder (hit_finder.h's calls; each thread's tracer copies it).
template <class FinderT, class Rays, class TileFn>
bool runRayLoopWith(const RenderVolume& volume, TraversalKind traversal, const FinderT& finder,
                    const Rays& source, const CastControl& control, CastStats& stats, TileFn&& tile)
{
    const auto start = std::chrono::steady_clock::now();
    const int width = source.width(), height = source.height();
    const int tw = source.tileWidth(), th = source.tileHeight();
    const std::size_t tiles = std::size_t((width + tw - 1) / tw) * std::size_t((height + th - 1) / th);
    tbb::enumerable_thread_specific<CastTally> tallies;
    std::size_t tilesDone = 0;
    std::mutex progressMutex;  // control.progress: one call at a time, in order
    std::atomic<bool> cancelled{false};

    tbb::enumerable_thread_specific<RayTracer<FinderT>> tracers(
        [&] { return RayTracer<FinderT>(volume, traversal, finder); });
    tbb::parallel_for(tbb::blocked_range2d<int>(0, height, th, 0, width, tw), [&](const auto& r) {
        if (cancelled.load(std::memory_order_relaxed)) return;
        if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
            cancelled = true;
            return;
        }
        auto rays = [&](auto&& fn) {
            for (int y = r.rows().begin(); y != r.rows().end(); ++y)
                for (int x = r.cols().begin(); x != r.cols().end(); ++x) fn(source.at(x, y));
        };
        tile(tracers.local(), tallies.local(), rays);
        if (control.progress) {
            const std::lock_guard lock(progressMutex);
            control.progress(double(++tilesDone) / double(tiles));
        }
    });

    stats = CastStats{};
    stats.rays = std::uint64_t(width) * std::uint64_t(height);
    stats.traversalUsed = traversal;
    for (const CastTally& t : tallies) {
        stats.hits += t.hits;
        stats.normals += t.normals;
        stats.textureLookups += t.textureLookups;
        stats.traversal += t.counters;
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return !cancelled;
}

// The rays of a block of neighbouring pixels that are traced, in the form
// RayTracer::tracePacket takes (index rays and depths as arrays).
inline constexpr int kPacket = 4;  // a block is kPacket x kPacket pixels
struct RayPacket {
    static constexpr int kMax = kPacket * kPacket;
    std::array<IndexRay, kMax> index;
    std::array<DepthRange, kMax> depths;
    std::array<const LoopRay*, kMax> rays;
    int n = 0;
};
static_assert(RayPacket::kMax <= PacketSweep::kMaxLanes);

// A tile's rays as packets: rays(fn) as runRayLoop hands a tile function,
// gathered, then per block of pixels culled(ray) for each culled ray and
// packet(const RayPacket&) for the others, if any.
template <class RaysFn, class CulledFn, class PacketFn>
void forEachPacket(RaysFn&& rays, CulledFn&& culled, PacketFn&& packet)
{
    thread_local std::vector<LoopRay> tile;  // reused from tile to tile
    tile.clear();
    rays([&](const LoopRay& r) { tile.push_back(r); });
    if (tile.empty()) return;
    // Rows then columns: the first row's length is the tile's width.
    int tw = 0;
    while (tw < int(tile.size()) && tile[std::size_t(tw)].y == tile.front().y) ++tw;
    const int th = int(tile.size()) / tw;
    RayPacket p;
    for (int by = 0; by < th; by += kPacket)
        for (int bx = 0; bx < tw; bx += kPacket) {
            p.n = 0;
            for (int y = by; y < std::min(by + kPacket, th); ++y)
                for (int x = bx; x < std::min(bx + kPacket, tw); ++x) {
                    const LoopRay& r = tile[std::size_t(y * tw + x)];
                    if (r.culled()) {
                        culled(r);
                        continue;
                    }
                    const std::size_t i = std::size_t(p.n++);
                    p.index[i] = r.index;
                    p.depths[i] = r.depths;
                    p.rays[i] = &r;
                }
            if (p.n > 0) packet(static_cast<const RayPacket&>(p));
        }
}

// The same with the finder a HitFinder names (chosen once, hit_finder.h).
template <class Rays, class TileFn>
bool runRayLoop(const RenderVolume& volume, TraversalKind traversal, const HitFinder& finder,
                const Rays& source, const CastControl& control, CastStats& stats, TileFn&& tile)
{
    return withFinder(finder, [&](const auto& f) {
        return runRayLoopWith(volume, traversal, f, source, control, stats, std::forward<TileFn>(tile));
    });
}

}  // namespace isocut
