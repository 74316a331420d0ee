#include "render/cast_image.h"

#include "cut/cut_view.h"
#include "render/hit_samples.h"
#include "render/index_ray.h"
#include "render/ray_tracer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <limits>

namespace isocut {

TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested)
{
    return requested == TraversalKind::Auto ? volume.autoTraversal() : requested;
}

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& o)
{
    const auto start = std::chrono::steady_clock::now();
    const TraversalKind kind = resolveTraversal(volume, o.traversal);
    const CutView view(camera, o.cuts);
    const ShadingSetup setup(volume, o);
    const CutShader shader(view, setup.style, setup.layout);
    const bool firstOnly = shader.stopsAtFirstKeptHit();

    const int width = camera.width, height = camera.height;
    CastImage img;
    img.colour = Rgb8Image(width, height);
    if (o.depth) img.depth = FloatImage::depth(width, height);
    if (o.hitCount) img.hitCount = FloatImage::hitCounts(width, height);

    struct Tally {
        std::uint64_t hits = 0, normals = 0, textureLookups = 0;
        TraversalCounters counters;
        std::vector<HitSample> samples;
    };
    tbb::enumerable_thread_specific<Tally> tallies;

    withFinder(o.finder, [&](const auto& finder) {
        using FinderT = std::decay_t<decltype(finder)>;
        tbb::enumerable_thread_specific<RayTracer<FinderT>> tracers(
            [&] { return RayTracer<FinderT>(volume, kind, finder); });
        tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 16, 0, width, 16), [&](const auto& r) {
            auto& tracer = tracers.local();
            Tally& tally = tallies.local();
            SampleMaker maker(volume, o, setup, tracer.samples());
            for (int y = r.rows().begin(); y != r.rows().end(); ++y)
                for (int x = r.cols().begin(); x != r.cols().end(); ++x) {
                    const Ray world = view.rays().pixelRay(x, y);
                    const IndexRay ray = indexRay(world, volume.worldToIndex());
                    const RayCut cut = view.ray(x, y);
                    tally.samples.clear();
                    std::uint32_t count = 0;
                    bool found = false;
                    tally.counters += tracer.trace(ray, [&](const SurfaceHit& h) {
                        if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                        ++count;
                        if (!firstOnly) {
                            tally.samples.push_back(maker.make(h, world.dir));
                            return true;
                        }
                        if (!found && cut.visible(float(h.t), h.surface)) {
                            tally.samples.push_back(maker.make(h, world.dir));
                            found = true;
                        }
                        // Past the last depth any cut keeps, nothing more can show.
                        return o.hitCount || (!found && !(float(h.t) > cut.end()));
                    });
                    const CutShader::Pixel px = shader.shade(tally.samples, cut, x, y);
                    std::uint8_t* p = img.colour.pixel(x, y);
                    p[0] = px.colour.r;
                    p[1] = px.colour.g;
                    p[2] = px.colour.b;
                    if (o.depth) img.depth.at(x, y) = px.depth;
                    if (o.hitCount) img.hitCount.at(x, y) = float(count);
                    tally.hits += o.hitCount ? count : tally.samples.size();
                }
            tally.normals += maker.normals;
            tally.textureLookups += maker.textureLookups;
        });
    });

    img.stats.rays = std::uint64_t(width) * std::uint64_t(height);
    img.stats.traversalUsed = kind;
    for (const Tally& t : tallies) {
        img.stats.hits += t.hits;
        img.stats.normals += t.normals;
        img.stats.textureLookups += t.textureLookups;
        img.stats.traversal += t.counters;
    }
    img.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return img;
}

}  // namespace isocut
