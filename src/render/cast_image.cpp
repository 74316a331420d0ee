#include "render/cast_image.h"

#include "render/hit_shading.h"
#include "render/ray_tracer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <limits>

namespace isocut {

namespace {

void setPixel(Rgb8Image& img, int x, int y, Rgb8 c)
{
    std::uint8_t* p = img.pixel(x, y);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
}

}  // namespace

TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested)
{
    if (requested != TraversalKind::Auto) return requested;
    // The hierarchical traversal pays off when most 8^3 blocks of the domain
    // are empty: rays then skip whole nodes instead of stepping every cube.
    const auto dims = volume.unionBits().dims();
    const double blocks = std::max(1.0, double(dims[0]) * dims[1] * dims[2] / 512.0);
    const double occupied = double(volume.unionMask().tree().leafCount()) / blocks;
    return occupied < 0.25 ? TraversalKind::Hierarchical : TraversalKind::Flat;
}

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& o)
{
    const auto start = std::chrono::steady_clock::now();
    const RayGenerator rays(camera);
    const BlinnPhong shader(o.lighting, o.material);
    const TraversalKind kind = resolveTraversal(volume, o.traversal);

    const int width = camera.width, height = camera.height;
    CastImage img;
    img.colour = Rgb8Image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) setPixel(img.colour, x, y, o.background);
    if (o.depth) img.depth = FloatImage::depth(width, height);
    if (o.hitCount) img.hitCount = FloatImage::hitCounts(width, height);

    struct Tally {
        std::uint64_t hits = 0, normals = 0, textureLookups = 0;
        TraversalCounters counters;
    };
    tbb::enumerable_thread_specific<Tally> tallies;

    withFinder(o.finder, [&](const auto& finder) {
        using FinderT = std::decay_t<decltype(finder)>;
        tbb::enumerable_thread_specific<RayTracer<FinderT>> tracers(
            [&] { return RayTracer<FinderT>(volume, kind, finder); });
        tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 16, 0, width, 16), [&](const auto& r) {
            auto& tracer = tracers.local();
            Tally& tally = tallies.local();
            for (int y = r.rows().begin(); y != r.rows().end(); ++y)
                for (int x = r.cols().begin(); x != r.cols().end(); ++x) {
                    const Ray world = rays.pixelRay(x, y);
                    const Ray index = toIndexSpace(world, volume.worldToIndex());
                    const IndexRay ray{{index.origin.x, index.origin.y, index.origin.z},
                                       {index.dir.x, index.dir.y, index.dir.z}};
                    SurfaceHit first;
                    bool found = false;
                    std::uint32_t count = 0;
                    tally.counters += tracer.trace(ray, [&](const SurfaceHit& h) {
                        if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                        ++count;
                        if (!found) {
                            first = h;
                            found = true;
                        }
                        return o.hitCount;
                    });
                    if (o.hitCount) img.hitCount.at(x, y) = float(count);
                    if (!found) continue;
                    tally.hits += o.hitCount ? count : 1;
                    if (o.depth) img.depth.at(x, y) = float(first.t);
                    const glm::dvec3 pos = worldPoint(volume, first);
                    const Rgb colour = hitColour(o, first, pos);
                    tally.textureLookups += o.texture ? 1 : 0;
                    std::uint8_t q = 255;
                    if (o.shading) {
                        q = hitIntensity(shader, pos, worldNormal(volume, o.normals, first, world.dir),
                                         world.dir);
                        ++tally.normals;
                    }
                    setPixel(img.colour, x, y, shadePixel(colour, q));
                }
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
