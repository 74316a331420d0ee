#include "render/cast_buffer.h"

#include "cut/cut_view.h"
#include "hitbuffer/hit_buffer_builder.h"
#include "render/hit_samples.h"
#include "render/index_ray.h"
#include "render/ray_tracer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <mutex>

namespace isocut {

HitBuffer castBuffer(const RenderVolume& volume, const Camera& camera, const CastOptions& o,
                     BufferStats* stats, const CastControl& control)
{
    const auto start = std::chrono::steady_clock::now();
    const TraversalKind kind = resolveTraversal(volume, o.traversal);
    const RayGenerator rays(camera);
    const ShadingSetup setup(volume, o);
    const int width = camera.width, height = camera.height;
    HitBufferBuilder builder(width, height, setup.layout, o.maxHitsPerRay);

    struct Tally {
        std::uint64_t hits = 0, normals = 0, textureLookups = 0;
        TraversalCounters counters;
    };
    tbb::enumerable_thread_specific<Tally> tallies;
    constexpr int kTile = 16;
    const std::size_t tiles =
        std::size_t((width + kTile - 1) / kTile) * std::size_t((height + kTile - 1) / kTile);
    std::size_t tilesDone = 0;
    std::mutex progressMutex;  // control.progress: one call at a time, in order
    std::atomic<bool> cancelled{false};

    withFinder(o.finder, [&](const auto& finder) {
        using FinderT = std::decay_t<decltype(finder)>;
        tbb::enumerable_thread_specific<RayTracer<FinderT>> tracers(
            [&] { return RayTracer<FinderT>(volume, kind, finder); });
        tbb::parallel_for(tbb::blocked_range2d<int>(0, height, kTile, 0, width, kTile), [&](const auto& r) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
                cancelled = true;
                return;
            }
            auto& tracer = tracers.local();
            Tally& tally = tallies.local();
            SampleMaker maker(volume, o, setup, tracer.samples());
            HitBufferBuilder::Chunk chunk = builder.chunk();
            for (int y = r.rows().begin(); y != r.rows().end(); ++y)
                for (int x = r.cols().begin(); x != r.cols().end(); ++x) {
                    const Ray world = rays.pixelRay(x, y);
                    const IndexRay ray = indexRay(world, volume.worldToIndex());
                    chunk.beginPixel(x, y);
                    tally.counters += tracer.trace(ray, [&](const SurfaceHit& h) {
                        if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                        chunk.add(maker.make(h, world.dir));
                        ++tally.hits;
                        return true;
                    });
                }
            builder.submit(std::move(chunk));
            tally.normals += maker.normals;
            tally.textureLookups += maker.textureLookups;
            if (control.progress) {
                const std::lock_guard lock(progressMutex);
                control.progress(double(++tilesDone) / double(tiles));
            }
        });
    });
    if (cancelled) return HitBuffer();

    HitBuffer buffer = builder.assemble();
    if (stats) {
        *stats = BufferStats{};
        stats->cast.rays = std::uint64_t(width) * std::uint64_t(height);
        stats->cast.traversalUsed = kind;
        for (const Tally& t : tallies) {
            stats->cast.hits += t.hits;
            stats->cast.normals += t.normals;
            stats->cast.textureLookups += t.textureLookups;
            stats->cast.traversal += t.counters;
        }
        stats->droppedHits = buffer.droppedHits();
        stats->cast.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return buffer;
}

CutImage extractImage(const RenderVolume& volume, const HitBuffer& buffer, const Camera& camera,
                      const CutSet& cuts, const CastOptions& o)
{
    CutImage out;
    extractImage(volume, buffer, camera, cuts, o, out);
    return out;
}

void extractImage(const RenderVolume& volume, const HitBuffer& buffer, const Camera& camera,
                  const CutSet& cuts, const CastOptions& o, CutImage& out)
{
    extractImage(buffer, camera, cuts, ExtractSettings(volume, o), out);
}

ExtractSettings::ExtractSettings(const RenderVolume& volume, const CastOptions& options)
    : setup_(std::make_shared<const ShadingSetup>(volume, options))
{
}

const ExtractStyle& ExtractSettings::style() const
{
    return setup_->style;
}

void extractImage(const HitBuffer& buffer, const Camera& camera, const CutSet& cuts,
                  const ExtractSettings& settings, CutImage& out)
{
    const CutView view(camera, cuts);
    extract(buffer, view, settings.style(), out);
}

}  // namespace isocut
