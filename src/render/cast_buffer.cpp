#include "render/cast_buffer.h"

#include "cut/cut_view.h"
#include "hitbuffer/hit_buffer_builder.h"
#include "render/hit_samples.h"
#include "render/ray_loop.h"

#include <array>
#include <chrono>
#include <vector>

namespace isocut {

HitBuffer castBuffer(const RenderVolume& volume, const Camera& camera, const CastOptions& o,
                     BufferStats* stats, const CastControl& control)
{
    const TraversalKind kind =
        resolveTraversal(volume, o.traversal, castsInPackets(volume, o) ? RayHits::InPackets : RayHits::All);
    const ShadingSetup setup(volume, o);
    HitBufferBuilder builder(camera.width, camera.height, setup.layout, o.maxHitsPerRay);
    const PixelRays source(volume, camera, o.rayBounds);
    CastStats cast;
    const bool done = runRayLoop(
        volume, kind, o.finder, source, control, cast, [&](auto& tracer, CastTally& tally, auto&& rays) {
            SampleMaker maker(volume, o, setup, tracer.samples());
            HitBufferBuilder::Chunk chunk = builder.chunk();
            tracer.setLanes(o.spanLanes);
            tracer.setPackets(o.packets);
            if (!tracer.packetsApply()) {
                rays([&](const LoopRay& r) {
                    chunk.beginPixel(r.x, r.y);
                    tally.counters += tracer.traceAll(r.index, r.depths, [&](const SurfaceHit& h) {
                        if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                        chunk.add(maker.make(h, r.world.dir));
                        ++tally.hits;
                        return true;
                    });
                });
            } else {
                // A packet's hits come ray by ray interleaved: each ray's are
                // kept, in its order, until the packet ends.
                std::array<std::vector<HitSample>, RayPacket::kMax> hits;
                forEachPacket(
                    rays, [&](const LoopRay& r) { chunk.beginPixel(r.x, r.y); },
                    [&](const RayPacket& p) {
                        for (int i = 0; i < p.n; ++i) hits[std::size_t(i)].clear();
                        tally.counters += tracer.tracePacket(
                            p.index.data(), p.depths.data(), p.n, [&](int i, const SurfaceHit& h) {
                                if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                                hits[std::size_t(i)].push_back(
                                    maker.make(h, p.rays[std::size_t(i)]->world.dir));
                                return true;
                            });
                        for (int i = 0; i < p.n; ++i) {
                            chunk.beginPixel(p.rays[std::size_t(i)]->x, p.rays[std::size_t(i)]->y);
                            for (const HitSample& s : hits[std::size_t(i)]) chunk.add(s);
                            tally.hits += hits[std::size_t(i)].size();
                        }
                    });
            }
            builder.submit(std::move(chunk));
            tally.normals += maker.normals;
            tally.textureLookups += maker.textureLookups;
        });
    if (!done) return HitBuffer();

    const auto assembleStart = std::chrono::steady_clock::now();
    HitBuffer buffer = builder.assemble();
    if (stats) {
        *stats = BufferStats{};
        stats->cast = cast;
        stats->cast.seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - assembleStart).count();
        stats->droppedHits = buffer.droppedHits();
    }
    return buffer;
}

std::vector<HitSample> castPixel(const RenderVolume& volume, const Camera& camera, const CastOptions& o,
                                 int x, int y)
{
    if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) return {};
    const TraversalKind kind = resolveTraversal(volume, o.traversal, RayHits::All);
    const ShadingSetup setup(volume, o);
    // A one-pixel buffer, so the cap, the order and the channels are the builder's.
    HitBufferBuilder builder(1, 1, setup.layout, o.maxHitsPerRay);
    HitBufferBuilder::Chunk chunk = builder.chunk();
    chunk.beginPixel(0, 0);
    // No ray bounds: they change no hit, and would be set up for the whole camera.
    const LoopRay r = PixelRays(volume, camera, false).at(x, y);
    withFinder(o.finder, [&](const auto& f) {
        RayTracer<std::decay_t<decltype(f)>> tracer(volume, kind, f);
        SampleMaker maker(volume, o, setup, tracer.samples());
        tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
            if (h.kind != HitKind::Touch) chunk.add(maker.make(h, r.world.dir));
            return true;
        });
    });
    builder.submit(std::move(chunk));
    const HitBuffer one = builder.assemble();
    std::vector<HitSample> hits;
    for (HitOffset i = 0; i < one.hitCount(); ++i) hits.push_back(one.hit(i));
    return hits;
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

ExtractSettings::ExtractSettings(const RenderVolume& volume, const CastOptions& options, CapDensity caps)
    : setup_(std::make_shared<const ShadingSetup>(volume, options, &caps))
{
}

const ExtractStyle& ExtractSettings::style() const
{
    return setup_->style;
}

HitLayout ExtractSettings::layout() const
{
    return setup_->layout;
}

void extractImage(const HitBuffer& buffer, const Camera& camera, const CutSet& cuts,
                  const ExtractSettings& settings, CutImage& out)
{
    const CutView view(camera, cuts);
    extract(buffer, view, settings.style(), out);
}

void extractImageRows(const HitBuffer& band, int firstRow, const Camera& camera, const CutSet& cuts,
                      const ExtractSettings& settings, CutImage& out)
{
    const CutView view(camera, cuts);
    extractRows(band, firstRow, view, settings.style(), out);
}

}  // namespace isocut
