// The walk to each ray's first transverse cube (first_cube_walk.h): against a
// brute-force scan of every transverse cube's box, against the other
// traversal, and below every finder's first hit; and the walk to the first
// hit against the cast image's depth.
#include "bench/first_cube_walk.h"
#include "camera/camera.h"
#include "render/cast_image.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace isocut {
namespace {

Camera obliqueCamera(int size)
{
    Camera c;
    c.eye = {1.7, -1.1, 2.3};
    c.target = {0.05, 0.02, -0.03};
    c.up = {0, 1, 0};
    c.fovYDegrees = 40;
    c.width = c.height = size;
    return c;
}

RenderVolume generatedVolume(const std::string& text)
{
    const GeneratorSpec spec = parseGeneratorSpec(text);
    return RenderVolume(makeDensityGrid(generate(spec)), {float(spec.threshold)});
}

// Entry and exit of the ray through cube c's box [c, c + 1]³ (index space), by
// slabs in double precision; entry > exit where it misses.
std::pair<double, double> slabs(const glm::dvec3& o, const glm::dvec3& d, const openvdb::Coord& c)
{
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] < c[a] || o[a] > c[a] + 1) return {1, 0};
            continue;
        }
        const double u = (c[a] - o[a]) / d[a], v = (c[a] + 1 - o[a]) / d[a];
        t0 = std::max(t0, std::min(u, v));
        t1 = std::min(t1, std::max(u, v));
    }
    return {t0, t1};
}

TEST(FirstCubeWalk, MeetsTheFirstTransverseCubeABruteForceScanFinds)
{
    const RenderVolume volume = generatedVolume("sphere:res=24");
    const Camera cam = obliqueCamera(40);
    const FloatImage walk = walkToFirstCube(volume, cam, TraversalKind::Flat);
    const RayGenerator gen(cam);
    const glm::dmat4& m = volume.worldToIndex();
    const auto& mask = volume.surfaces().front().mask->tree();
    int met = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const Ray w = gen.pixelRay(x, y);
            const glm::dvec3 o(m * glm::dvec4(w.origin, 1.0)), d(m * glm::dvec4(w.dir, 0.0));
            // The first cube the ray passes through with some length, and the
            // first it touches at all (an edge or a corner grazed).
            double strict = std::numeric_limits<double>::infinity(), loose = strict;
            for (auto it = mask.cbeginValueOn(); it; ++it) {
                const auto [t0, t1] = slabs(o, d, it.getCoord());
                if (t1 - t0 > 1e-7) strict = std::min(strict, t0);
                if (t1 >= t0 - 1e-9) loose = std::min(loose, t0);
            }
            const double t = walk.at(x, y);
            if (std::isinf(strict)) {
                EXPECT_TRUE(std::isinf(t) || t >= loose - 1e-6) << x << "," << y;
                continue;
            }
            ++met;
            ASSERT_TRUE(std::isfinite(t)) << x << "," << y << ": the scan meets a cube at " << strict;
            EXPECT_LE(t, strict + 1e-5) << x << "," << y;
            EXPECT_GE(t, loose - 1e-5) << x << "," << y;
        }
    EXPECT_GT(met, cam.width * cam.height / 4);  // the sphere fills much of the view
}

TEST(FirstCubeWalk, BothTraversalsAgreeAndNoFinderHitsBeforeIt)
{
    const RenderVolume volume = generatedVolume("noise:res=40,seed=3");
    const Camera cam = obliqueCamera(64);
    const FloatImage flat = walkToFirstCube(volume, cam, TraversalKind::Flat);
    const FloatImage tree = walkToFirstCube(volume, cam, TraversalKind::Hierarchical);
    for (const char* finder : {"linear", "exact"}) {
        CastOptions o;
        o.finder = HitFinder::parse(finder);
        o.shading = false;
        o.depth = true;
        const CastImage img = castImage(volume, cam, o);
        int hits = 0;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const float w = flat.at(x, y);
                ASSERT_EQ(std::bit_cast<std::uint32_t>(w), std::bit_cast<std::uint32_t>(tree.at(x, y)))
                    << x << "," << y;
                const float c = img.depth.at(x, y);
                if (std::isinf(c)) continue;
                ++hits;
                ASSERT_TRUE(std::isfinite(w)) << finder << " hits at " << c << " at " << x << "," << y;
                EXPECT_LE(w, c) << finder << " at " << x << "," << y;
            }
        EXPECT_GT(hits, 100) << finder;
    }
}

// The walk to the first hit is the cast image's depth without the cast's
// machinery: the same hit, bit for bit, for every finder and both traversals.
TEST(FirstCubeWalk, TheFirstHitIsTheCastImagesDepth)
{
    const RenderVolume volume = generatedVolume("torus:res=48");
    const Camera cam = obliqueCamera(56);
    for (const char* finder : {"linear", "exact", "sampled:3"})
        for (TraversalKind traversal : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
            CastOptions o;
            o.finder = HitFinder::parse(finder);
            o.traversal = traversal;
            o.shading = false;
            o.depth = true;
            const CastImage img = castImage(volume, cam, o);
            const FloatImage walk = walkToFirstHit(volume, cam, o.finder, traversal);
            int hits = 0;
            for (int y = 0; y < cam.height; ++y)
                for (int x = 0; x < cam.width; ++x) {
                    const float c = img.depth.at(x, y), w = walk.at(x, y);
                    hits += std::isfinite(c) ? 1 : 0;
                    ASSERT_EQ(std::bit_cast<std::uint32_t>(c), std::bit_cast<std::uint32_t>(w))
                        << finder << " at " << x << "," << y << ": cast " << c << ", walk " << w;
                }
            EXPECT_GT(hits, 200) << finder;
        }
}

}  // namespace
}  // namespace isocut
