#include "bench/first_cube_walk.h"

#include "render/cast_image.h"
#include "render/ray_loop.h"

#include <limits>

namespace isocut {

namespace {

// A finder that reports the span's entry as a hit in the first cube it is
// given: the walk stops there.
struct FirstCubeFinder {
    void beginRay() {}
    CubeHits find(const CubeCorners&, const CubeRay& r, double)
    {
        CubeHits h;
        h.push({r.tIn, openvdb::math::Vec3d(0.0), HitKind::Enter});
        return h;
    }
};

// Each pixel's first hit through finder, by depth, and nothing else.
template <class FinderT>
FloatImage walk(const RenderVolume& volume, const Camera& camera, TraversalKind traversal,
                const FinderT& finder)
{
    const TraversalKind kind = resolveTraversal(volume, traversal, RayHits::First);
    FloatImage depth = FloatImage::depth(camera.width, camera.height);
    const PixelRays source(volume, camera);
    CastStats stats;
    (void)runRayLoopWith(
        volume, kind, finder, source, CastControl{}, stats, [&](auto& tracer, CastTally& tally, auto&& rays) {
            rays([&](const LoopRay& r) {
                float t = std::numeric_limits<float>::infinity();
                if (!r.culled())
                    tally.counters += tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
                        if (h.kind == HitKind::Touch) return true;  // as castImage: no show
                        t = float(h.t);
                        return false;
                    });
                depth.at(r.x, r.y) = t;
            });
        });
    return depth;
}

}  // namespace

FloatImage walkToFirstCube(const RenderVolume& volume, const Camera& camera, TraversalKind traversal)
{
    return walk(volume, camera, traversal, FirstCubeFinder{});
}

FloatImage walkToFirstHit(const RenderVolume& volume, const Camera& camera, const HitFinder& finder,
                          TraversalKind traversal)
{
    return withFinder(finder, [&](const auto& f) { return walk(volume, camera, traversal, f); });
}

}  // namespace isocut
