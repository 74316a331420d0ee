#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/probe.h"
#include "render/render_volume.h"
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace isocut;

namespace {

struct Generated {
    GeneratorSpec spec;
    std::shared_ptr<RenderVolume> volume;
};

Generated generated(const std::string& text, std::vector<float> Ts = {})
{
    Generated g{parseGeneratorSpec(text), nullptr};
    if (Ts.empty()) Ts.push_back(float(g.spec.threshold));
    g.volume = std::make_shared<RenderVolume>(makeDensityGrid(generate(g.spec)), Ts);
    return g;
}

Camera lookingDownZ(int size, double distance = 3.0)
{
    Camera c;
    c.eye = {0.1, -0.05, distance};
    c.target = {0, 0, 0};
    c.up = {0, 1, 0};
    c.fovYDegrees = 45;
    c.width = c.height = size;
    return c;
}

}  // namespace

// The depth image of the sampled sphere against the analytic sphere: the
// trilinear surface is within O(h^2) of it; the paper's linear span test adds
// its own error. Reports both; bounds them.
TEST(CastImage, SphereDepthAgreesWithTheAnalyticSphere)
{
    const Generated g = generated("sphere:res=64");
    const Camera cam = lookingDownZ(96);
    const RayGenerator rays(cam);
    for (const char* finder : {"exact", "linear", "sampled:4"}) {
        CastOptions o;
        o.finder = HitFinder::parse(finder);
        o.depth = true;
        o.shading = false;
        const CastImage img = castImage(*g.volume, cam, o);
        double maxErr = 0, sumSq = 0, maxRadial = 0;
        int both = 0, mismatch = 0;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const Ray r = rays.pixelRay(x, y);
                const Vec3d o3(r.origin.x, r.origin.y, r.origin.z), d3(r.dir.x, r.dir.y, r.dir.z);
                const double truth = firstCrossing(g.spec.field, o3, d3, 0.0, 10.0, g.spec.threshold);
                const float got = img.depth.at(x, y);
                if (std::isinf(truth) != std::isinf(got)) {
                    ++mismatch;  // only at the silhouette
                    continue;
                }
                if (std::isinf(truth)) continue;
                ++both;
                const double e = std::abs(double(got) - truth);
                maxErr = std::max(maxErr, e);
                sumSq += e * e;
                // Off the sphere, measured along its normal (depth errors grow
                // as 1/cos towards the silhouette; this does not).
                const Vec3d p = o3 + d3 * double(got);
                maxRadial = std::max(maxRadial, std::abs(p.length() - 0.75));
            }
        const double rms = std::sqrt(sumSq / both);
        std::printf(
            "[ sphere depth, %-9s ] depth rms %.2e max %.2e, off-sphere max %.2e world units (voxel %.3f) "
            "over %d pixels; %d silhouette pixels differ\n",
            finder, rms, maxErr, maxRadial, 2.0 / 63, both, mismatch);
        EXPECT_GT(both, 2000);
        EXPECT_LT(mismatch, 40) << finder;
        EXPECT_LT(maxErr, 1e-2) << finder;
        EXPECT_LT(maxRadial, std::string(finder) == "linear" ? 1e-3 : 5e-4) << finder;
        EXPECT_LT(rms, 1e-3) << finder;
    }
}

TEST(CastImage, BothTraversalsRenderTheSameImage)
{
    const Generated g = generated("noise:res=40,seed=4", {0.45f, 0.6f});
    const Camera cam = lookingDownZ(64, 2.0);
    CastOptions o;
    o.depth = o.hitCount = true;
    o.looks = {{Rgb{1, 0.5f, 0.2f}, 1}, {Rgb{0.2f, 0.6f, 1}, 1}};
    for (const char* finder : {"exact", "linear"}) {
        o.finder = HitFinder::parse(finder);
        o.traversal = TraversalKind::Flat;
        const CastImage a = castImage(*g.volume, cam, o);
        o.traversal = TraversalKind::Hierarchical;
        const CastImage b = castImage(*g.volume, cam, o);
        EXPECT_EQ(a.colour, b.colour) << finder;
        EXPECT_EQ(a.depth.data, b.depth.data) << finder;
        EXPECT_EQ(a.hitCount.data, b.hitCount.data) << finder;
        EXPECT_GT(a.stats.hits, 1000u);
        EXPECT_EQ(a.stats.traversal.overruns + b.stats.traversal.overruns, 0u);
    }
}

TEST(CastImage, HitCountsEqualProbeHitsAlongTheSameRays)
{
    const Generated g = generated("torus:res=48");
    Camera cam = lookingDownZ(32, 2.5);
    cam.eye = {2.5, 0.05, 0.1};  // from the side: through both sides of the ring
    cam.up = {0, 0, 1};
    CastOptions o;
    o.hitCount = true;
    const CastImage img = castImage(*g.volume, cam, o);
    const RayGenerator gen(cam);
    std::vector<IndexRay> rays;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const Ray r = toIndexSpace(gen.pixelRay(x, y), g.volume->worldToIndex());
            rays.push_back({{r.origin.x, r.origin.y, r.origin.z}, {r.dir.x, r.dir.y, r.dir.z}});
        }
    const auto hits = probeRays(*g.volume, rays, {});
    std::vector<float> counts(rays.size(), 0.f);
    for (const auto& h : hits) counts[h.ray] += 1;
    EXPECT_EQ(img.hitCount.data, counts);
    int four = 0;  // a ray down through both sides of the ring's tube
    for (float c : counts) four += c == 4;
    EXPECT_GT(four, 0);
}

TEST(CastImage, EffectsNotAskedForCostNothing)
{
    const Generated g = generated("sphere:res=32");
    const Camera cam = lookingDownZ(48);
    CastOptions o;
    o.shading = false;
    o.looks = {{Rgb{0.2f, 0.4f, 0.6f}, 1}};
    const CastImage flat = castImage(*g.volume, cam, o);
    EXPECT_EQ(flat.stats.normals, 0u);
    EXPECT_EQ(flat.stats.textureLookups, 0u);
    EXPECT_GT(flat.stats.hits, 0u);
    // Unshaded pixels are exactly the surface colour.
    const std::uint8_t* centre = flat.colour.pixel(24, 24);
    EXPECT_EQ(centre[0], 51);
    EXPECT_EQ(centre[1], 102);
    EXPECT_EQ(centre[2], 153);
    // The first hit stops the ray when no hit count is asked for.
    CastOptions counting = o;
    counting.hitCount = true;
    const CastImage all = castImage(*g.volume, cam, counting);
    EXPECT_EQ(all.stats.hits, 2 * flat.stats.hits);  // in and out of the sphere
    EXPECT_LT(flat.stats.traversal.cubesVisited, all.stats.traversal.cubesVisited);

    o.shading = true;
    const CastImage shaded = castImage(*g.volume, cam, o);
    EXPECT_EQ(shaded.stats.normals, shaded.stats.hits);
    EXPECT_NE(shaded.colour, flat.colour);
}

TEST(CastImage, TextureColoursTheSurface)
{
    const Generated g = generated("sphere:res=32");
    // Texture: the density itself through a colour map.
    CastOptions o;
    o.shading = false;
    TextureMap t;
    t.samples = &g.volume->samples();
    t.worldToIndex = g.volume->worldToIndex();
    t.map = ColourMapId::Gray;
    t.lo = -1;
    t.hi = 1;
    o.texture = t;
    const CastImage img = castImage(*g.volume, lookingDownZ(32), o);
    EXPECT_EQ(img.stats.textureLookups, img.stats.hits);
    // On the surface the density is T = 0: mid-grey.
    const std::uint8_t* p = img.colour.pixel(16, 16);
    EXPECT_NEAR(p[0], 128, 2);
    EXPECT_EQ(p[0], p[1]);
}

TEST(CastImage, AnisotropicSpacingRendersUndistorted)
{
    // The same sphere sampled with spacing (1,1,2) and half the z resolution
    // must give (nearly) the same depth image as the isotropic one.
    const Generated iso = generated("sphere:res=65");
    const Generated aniso = generated("sphere:res=65x65x33");
    const Camera cam = lookingDownZ(48);
    CastOptions o;
    o.depth = true;
    o.shading = false;
    Camera side = cam;
    side.eye = {3.0, 0.1, 0.05};
    side.up = {0, 0, 1};
    for (const Camera& c : {cam, side}) {
        const CastImage a = castImage(*iso.volume, c, o), b = castImage(*aniso.volume, c, o);
        double maxErr = 0;
        int differ = 0;
        for (std::size_t i = 0; i < a.depth.data.size(); ++i) {
            if (std::isinf(a.depth.data[i]) != std::isinf(b.depth.data[i])) {
                ++differ;
                continue;
            }
            if (!std::isinf(a.depth.data[i]))
                maxErr = std::max(maxErr, double(std::abs(a.depth.data[i] - b.depth.data[i])));
        }
        EXPECT_LT(differ, 30);
        EXPECT_LT(maxErr, 0.01);
    }
}

// The footprint that decides an image's packets: neighbouring pixels' rays
// a pixel's world width apart, in voxels (an orthographic view, whose rays
// are parallel, against the camera's view width and the grid's voxel size);
// above kPacketFootprint the cast image goes one ray at a time, and the
// buffer of the same view still in packets.
TEST(CastImage, ImagesGoInPacketsOnlyWherePixelsAreSmallAgainstTheCubes)
{
    const Generated g = generated("sphere:res=33");
    const glm::dvec3 column = glm::dvec3(g.volume->indexToWorld()[0]);
    const double voxel = glm::length(column);
    CastOptions o;
    o.finder = HitFinder::parse("exact");
    for (const double cubesAPixel : {1.3, 0.9, 0.6, 0.3}) {
        Camera cam = lookingDownZ(16);
        cam.projection = Projection::Orthographic;
        cam.viewWidth = 2.2;
        cam.width = cam.height = int(std::lround(cam.viewWidth / (cubesAPixel * voxel)));
        const double expected = cam.viewWidth / cam.width / voxel;
        EXPECT_NEAR(pixelFootprint(*g.volume, cam), expected, 1e-9 * expected) << cam.width;
        const CastImage img = castImage(*g.volume, cam, o);
        EXPECT_EQ(img.stats.traversal.packetRays > 0, expected <= kPacketFootprint) << expected;
        EXPECT_EQ(castsImageInPackets(*g.volume, cam, o), expected <= kPacketFootprint) << expected;
        EXPECT_TRUE(castsInPackets(*g.volume, o));
        BufferStats b;
        (void)castBuffer(*g.volume, cam, o, &b);
        EXPECT_GT(b.cast.traversal.packetRays, 0u) << expected;
    }
}

// Packets of 4x4 rays swept together (CastOptions::packets) against one ray
// at a time: the same colours, depths and hit counts, bit for bit, from
// cameras whose packets meet the volume's cubes from every side, in
// perspective and parallel, with and without a cut; on one surface and on
// several (their cubes shared or not, thresholds close together, masks that
// follow the corners and masks read from a converted file); with each
// finder, the volumes taking the slower finders in turn.
TEST(CastImage, PacketsGiveTheImageOfOneRayAtATime)
{
    std::vector<std::pair<std::string, std::shared_ptr<RenderVolume>>> volumes;
    for (const char* spec : {"noise:res=40,seed=4", "torus:res=48", "sphere:res=33", "noise:res=24,seed=11"})
        volumes.emplace_back(spec, generated(spec).volume);
    volumes.emplace_back("noise:res=40,seed=4 at 0.45, 0.6",
                         generated("noise:res=40,seed=4", {0.45f, 0.6f}).volume);
    volumes.emplace_back("noise:res=24,seed=11 at three close thresholds",
                         generated("noise:res=24,seed=11", {0.5f, 0.5f + 0x1p-12f, 0.53f}).volume);
    {
        ConvertedVolume cv;
        cv.density = makeDensityGrid(generate(parseGeneratorSpec("sphere:res=33")));
        const std::vector<float> Ts = {-0.05f, 0.05f};  // two spheres, one inside the other
        cv.masks = classifyTransverse(*cv.density, Ts);
        auto fromFile = std::make_shared<RenderVolume>(cv, Ts);
        ASSERT_FALSE(fromFile->masksFollowCorners());
        volumes.emplace_back("sphere:res=33, masks from a converted file", fromFile);
    }
    // Under a sanitizer (whose checks need the code run, not every case):
    // two of the views, among them the axis-aligned one, and one finder a
    // volume.
    std::vector<glm::dvec3> eyes = {{1.9, -2.7, 1.3}, {0.0, 2.5, 0.0}};
    if (!isocut::testing::kUnderSanitizer) eyes.insert(eyes.end(), {{0.1, -0.05, 3.0}, {-2.2, 0.3, -1.1}});
    for (std::size_t v = 0; v < volumes.size(); ++v) {
        const auto& [spec, volume] = volumes[v];
        const char* slower = v % 2 ? "exact" : "sampled:4";
        std::vector<const char*> finders = {slower};
        if (!isocut::testing::kUnderSanitizer || v % 3 == 0) finders.insert(finders.begin(), "linear");
        for (const char* finder : finders)
            for (const glm::dvec3& eye : eyes)
                for (bool parallel : {false, true})
                    for (bool cut : {false, true}) {
                        Camera cam = lookingDownZ(91, 3.0);  // pixels under kPacketFootprint cubes
                        cam.eye = eye;
                        cam.up = std::abs(eye.y) > 2 ? glm::dvec3{0, 0, 1} : glm::dvec3{0, 1, 0};
                        if (parallel) {
                            cam.projection = Projection::Orthographic;
                            cam.viewWidth = 2.2;
                        }
                        CastOptions packets;
                        packets.finder = HitFinder::parse(finder);
                        packets.traversal = TraversalKind::Flat;
                        packets.depth = true;
                        packets.hitCount = cut;  // hit counts walk every ray to its end
                        if (cut) packets.cuts = CutSet({CutPlane{{0.05, 0.1, 0.0}, {0.3, -0.2, 1.0}}});
                        CastOptions single = packets;
                        single.packets = false;
                        const CastImage a = castImage(*volume, cam, packets),
                                        b = castImage(*volume, cam, single);
                        const std::string what = spec + " " + finder +
                                                 (parallel ? " parallel" : " perspective") +
                                                 (cut ? " cut" : "") + " eye " + std::to_string(eye.x);
                        EXPECT_GT(a.stats.traversal.packetRays, a.stats.rays / 8) << what;
                        EXPECT_EQ(b.stats.traversal.packetRays, 0u) << what;
                        EXPECT_GT(a.stats.hits, 200u) << what;
                        EXPECT_EQ(a.colour, b.colour) << what;
                        EXPECT_EQ(a.depth.data, b.depth.data) << what;
                        EXPECT_EQ(a.hitCount.data, b.hitCount.data) << what;
                        EXPECT_EQ(a.stats.hits, b.stats.hits) << what;
                    }
    }
}
