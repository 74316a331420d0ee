// The invariant of the paper's §4, held for isocut's extensions too: for any
// cut, the image extracted from the intersection buffer equals the image cast
// with that cut directly — the same pixels, the same colours.
#include "hitbuffer/ibuf_file.h"
#include "image/image_compare.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "render/scene_setup.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"
#include "volume/open_volume.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

using namespace isocut;

namespace {

std::shared_ptr<RenderVolume> generated(const std::string& spec, std::vector<float> Ts)
{
    return std::make_shared<RenderVolume>(makeDensityGrid(generate(parseGeneratorSpec(spec))), Ts);
}

Camera view(int w, int h, glm::dvec3 eye, glm::dvec3 target = {0, 0, 0}, glm::dvec3 up = {0, 0, 1})
{
    Camera c;
    c.eye = eye;
    c.target = target;
    c.up = up;
    c.fovYDegrees = 40;
    c.width = w;
    c.height = h;
    return c;
}

CutSet randomCuts(std::mt19937& rng, glm::dvec3 centre, double scale, int surfaces)
{
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> count(1, 4), mode(0, 2), region(0, 1), surf(0, (1 << surfaces) - 1);
    std::vector<CutPlane> planes;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
        CutPlane p;
        p.point = centre + scale * glm::dvec3(u(rng), u(rng), u(rng)) * 0.5;
        p.normal = {u(rng), u(rng), u(rng)};
        if (glm::length(p.normal) < 0.1) p.normal = {0, 0, 1};
        p.mode = mode(rng) == 0 ? CutMode::Keep : CutMode::Carve;
        p.region = region(rng);
        if (surfaces > 1 && mode(rng) == 0) {
            const int m = surf(rng);
            if (m != 0) p.surfaces = SurfaceMask(m);
        }
        planes.push_back(p);
    }
    return CutSet(planes);
}

void expectSame(const Rgb8Image& a, const Rgb8Image& b, const std::string& what)
{
    const ImageDifference d = compareImages(a, b);
    EXPECT_TRUE(d.identical()) << what << ": " << d.pixelsOverTolerance << " pixels differ, max "
                               << d.maxAbsAll();
}

}  // namespace

TEST(CastBuffer, ExtractionEqualsDirectCastForRandomCuts)
{
    const auto vol = generated("nested:res=64", {0.0f});
    const auto vol2 = generated("noise:res=40,seed=2", {0.45f, 0.6f});
    std::mt19937 rng(17);
    struct Case {
        std::shared_ptr<RenderVolume> volume;
        Camera camera;
        glm::dvec3 centre;
        double scale;
    };
    const std::vector<Case> cases = {
        {vol, view(64, 48, {0.4, -2.8, 1.2}), {0, 0, 0}, 1.6},
        {vol2, view(48, 48, {2.2, -1.4, 1.6}), {0, 0, 0}, 1.6},
        // The eye inside the solids: each ray's first crossing of a shell is an
        // exit, which a direct cast with caps must trace to before it stops.
        {vol, view(48, 48, {0.05, -0.1, 0.08}, {0.3, 1.0, 0.2}), {0.2, 0.5, 0.1}, 1.0},
        {vol2, view(48, 48, {0.1, 0.2, -0.1}, {0.8, -0.5, 0.3}), {0.3, 0, 0}, 1.2},
    };
    for (const Case& c : cases)
        for (const char* finder : {"exact", "linear"})
            for (int effects = 0; effects < 4; ++effects) {
                CastOptions o;
                o.finder = HitFinder::parse(finder);
                o.depth = true;
                o.caps = effects & 1;
                o.translucency = effects == 2;
                o.relight = effects == 3;
                o.looks = {{Rgb{0.9f, 0.6f, 0.4f}, 0.6f}, {Rgb{0.3f, 0.7f, 0.9f}, 0.8f}};
                const HitBuffer buffer = castBuffer(*c.volume, c.camera, o);
                ASSERT_GT(buffer.hitCount(), 100u);
                for (int k = 0; k < 6; ++k) {
                    const CutSet cuts = randomCuts(rng, c.centre, c.scale, int(c.volume->surfaceCount()));
                    CastOptions direct = o;
                    direct.cuts = cuts;
                    const CastImage cast = castImage(*c.volume, c.camera, direct);
                    const CutImage fromBuffer = extractImage(*c.volume, buffer, c.camera, cuts, o);
                    const std::string what = std::string(finder) + " effects " + std::to_string(effects) +
                                             " cut " + std::to_string(k);
                    expectSame(cast.colour, fromBuffer.colour, what);
                    EXPECT_EQ(cast.depth.data, fromBuffer.depth.data) << what;
                }
            }
}

// castPixel, the viewer's pick before the buffer exists: one ray's hits,
// bit for bit the buffer's for that pixel, with every channel and the cap.
TEST(CastBuffer, OnePixelsCastHoldsThatPixelsHitsOfTheBuffer)
{
    const auto vol = generated("noise:res=40,seed=2", {0.45f, 0.6f});
    const Camera cam = view(24, 20, {2.2, -1.4, 1.6});
    for (int effects = 0; effects < 3; ++effects) {
        CastOptions o;
        o.finder = HitFinder::parse(effects == 1 ? "exact" : "linear");
        o.caps = effects != 0;
        o.relight = effects == 2;
        o.maxHitsPerRay = effects == 1 ? 3 : 0;
        const HitBuffer b = castBuffer(*vol, cam, o);
        std::size_t hits = 0;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const std::size_t p = std::size_t(y) * std::size_t(cam.width) + std::size_t(x);
                std::vector<HitSample> want;
                for (HitOffset i = b.begin(p); i < b.end(p); ++i) want.push_back(b.hit(i));
                ASSERT_EQ(castPixel(*vol, cam, o, x, y), want)
                    << "effects " << effects << " pixel " << x << "," << y;
                hits += want.size();
            }
        EXPECT_GT(hits, 200u);
    }
    EXPECT_TRUE(castPixel(*vol, cam, {}, cam.width, 0).empty());  // outside the image
}

TEST(CastBuffer, HoldsEveryHitAndTheChannelsTheEffectsNeed)
{
    const auto vol = generated("nested:res=48", {0.0f});
    const Camera cam = view(40, 30, {0.3, -2.5, 0.8});
    CastOptions o;
    o.hitCount = true;
    const CastImage counts = castImage(*vol, cam, o);
    BufferStats stats;
    const HitBuffer buffer = castBuffer(*vol, cam, o, &stats);
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x)
            ASSERT_EQ(float(buffer.count(std::size_t(y) * cam.width + x)), counts.hitCount.at(x, y));
    // Nested spheres: rays through the middle cross six surfaces.
    EXPECT_EQ(buffer.count(std::size_t(cam.height / 2) * cam.width + cam.width / 2), 6u);
    EXPECT_EQ(stats.cast.hits, buffer.hitCount());
    EXPECT_EQ(buffer.bytesPerHit(), 5);  // depth + intensity: the paper's buffer
    EXPECT_EQ(stats.cast.normals, buffer.hitCount());

    o.shading = false;
    BufferStats bare;
    const HitBuffer unshaded = castBuffer(*vol, cam, o, &bare);
    EXPECT_EQ(bare.cast.normals, 0u);
    o.shading = true;
    o.relight = true;
    EXPECT_EQ(castBuffer(*vol, cam, o).bytesPerHit(), 8);  // depth + octahedral normal
    o.relight = false;
    o.caps = true;
    EXPECT_EQ(castBuffer(*vol, cam, o).bytesPerHit(), 6);  // + surface and crossing
    o.caps = false;
    o.maxHitsPerRay = 2;
    BufferStats capped;
    const HitBuffer few = castBuffer(*vol, cam, o, &capped);
    EXPECT_GT(capped.droppedHits, 0u);
    EXPECT_EQ(few.hitCount() + capped.droppedHits, buffer.hitCount());
}

TEST(CastBuffer, SavedBufferReopensWithoutACast)
{
    const auto vol = generated("torus:res=40", {0.0f});
    const Camera cam = view(32, 32, {0.2, -2.4, 1.5});
    CastOptions o;
    const HitBuffer buffer = castBuffer(*vol, cam, o);
    const auto dir = isocut::testing::scratchDir();
    saveHitBuffer(dir / "view.ibuf", buffer, 42);
    const HitBuffer back = loadHitBuffer(dir / "view.ibuf", 42);
    const CutSet cuts({CutPlane{{0, 0, 0}, {1, 0, 0}}});
    expectSame(extractImage(*vol, buffer, cam, cuts, o).colour, extractImage(*vol, back, cam, cuts, o).colour,
               "reloaded");
    EXPECT_THROW(loadHitBuffer(dir / "view.ibuf", 43), Error);
}

TEST(CastBuffer, CancelledCastReturnsNothing)
{
    const auto vol = generated("sphere:res=32", {0.0f});
    std::atomic<bool> cancel{true};
    CastControl control;
    control.cancel = &cancel;
    const HitBuffer b = castBuffer(*vol, view(64, 64, {0, -3, 0}), {}, nullptr, control);
    EXPECT_EQ(b.width(), 0);
    cancel = false;
    // Not synchronised: castBuffer calls progress one tile at a time, in order
    // (a race or a reordering here fails under scripts/tsan.sh).
    std::vector<double> reported;
    control.progress = [&](double f) { reported.push_back(f); };
    EXPECT_EQ(castBuffer(*vol, view(64, 64, {0, -3, 0}), {}, nullptr, control).width(), 64);
    ASSERT_FALSE(reported.empty());
    // Strictly increasing: no two calls report the same tile count.
    EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end(), std::less_equal<double>()));
    EXPECT_DOUBLE_EQ(reported.back(), 1.0);
}

TEST(CastBuffer, CTheadExtractionEqualsDirectCast)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    VolumeRequest req;
    req.path = vols / "CThead" / "CThead";
    const auto vol = std::make_shared<RenderVolume>(openVolume(req), std::vector<float>{600.f, 1250.f});
    const Camera cam = view(64, 64, {128, -300, 113}, {128, 128, 113}, {0, 0, -1});
    std::mt19937 rng(5);
    for (const char* finder : {"exact", "linear"}) {
        CastOptions o;
        o.finder = HitFinder::parse(finder);
        o.caps = true;
        o.looks = {{Rgb{0.9f, 0.7f, 0.6f}, 1}, {Rgb{1, 1, 0.9f}, 1}};
        const HitBuffer buffer = castBuffer(*vol, cam, o);
        for (int k = 0; k < 4; ++k) {
            const CutSet cuts = randomCuts(rng, {128, 128, 113}, 200, 2);
            CastOptions direct = o;
            direct.cuts = cuts;
            expectSame(castImage(*vol, cam, direct).colour, extractImage(*vol, buffer, cam, cuts, o).colour,
                       std::string("CThead ") + finder);
        }
    }
}

namespace {

// Every channel of two buffers, bit for bit.
void expectSameBuffers(const HitBuffer& a, const HitBuffer& b, const std::string& what)
{
    ASSERT_EQ(a.hitCount(), b.hitCount()) << what;
    const auto same = [&](auto x, auto y, const char* channel) {
        ASSERT_EQ(x.size(), y.size()) << what << " " << channel;
        EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin(),
                               [](auto p, auto q) { return std::memcmp(&p, &q, sizeof p) == 0; }))
            << what << " " << channel;
    };
    same(a.offsets(), b.offsets(), "offsets");
    same(a.depth(), b.depth(), "depth");
    same(a.intensity(), b.intensity(), "intensity");
    same(a.normal(), b.normal(), "normal");
    same(a.surfaceKind(), b.surfaceKind(), "surface and crossing");
}

}  // namespace

// The span tests in lanes (CastOptions::spanLanes, intersect/linear_lanes.h)
// against one span at a time, as each is walked: the same buffer, every
// channel, both traversals, with and without stored normals; several
// surfaces take the one-span path either way.
TEST(CastBuffer, SpanLanesGiveTheBufferOfOneSpanAtATime)
{
    struct Case {
        const char* spec;
        int surfaces;
    };
    for (const Case& c : {Case{"noise:res=40,seed=9", 1}, Case{"torus:res=48", 1}, Case{"sphere:res=33", 1},
                          Case{"noise:res=32,seed=2", 2}}) {
        const double T = parseGeneratorSpec(c.spec).threshold;
        std::vector<float> Ts{float(T)};
        if (c.surfaces == 2) Ts.push_back(float(T) + 0.1f);
        const auto vol = generated(c.spec, Ts);
        const Camera cam = view(72, 64, {1.9, -2.7, 1.3});
        for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical})
            for (bool relight : {false, true}) {
                CastOptions lanes;
                lanes.finder = HitFinder::parse("linear");
                lanes.traversal = t;
                lanes.relight = relight;
                lanes.packets = false;  // traceAll's lanes, not the packets' (tested below)
                CastOptions single = lanes;
                single.spanLanes = false;
                const HitBuffer a = castBuffer(*vol, cam, lanes), b = castBuffer(*vol, cam, single);
                EXPECT_GT(a.hitCount(), 500u) << c.spec;
                expectSameBuffers(a, b, std::string(c.spec) + (relight ? " relit" : ""));
            }
    }
}

TEST(CastBuffer, SpanLanesOnCThead)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    VolumeRequest req;
    req.path = vols / "CThead" / "CThead";
    const auto vol = std::make_shared<RenderVolume>(openVolume(req), std::vector<float>{600.f});
    const Camera cam = view(160, 160, {128, -300, 113}, {128, 128, 113}, {0, 0, -1});
    CastOptions lanes;
    lanes.finder = HitFinder::parse("linear");
    lanes.packets = false;  // traceAll's lanes, not the packets'
    CastOptions single = lanes;
    single.spanLanes = false;
    const HitBuffer a = castBuffer(*vol, cam, lanes);
    EXPECT_GT(a.hitCount(), 20000u);
    expectSameBuffers(a, castBuffer(*vol, cam, single), "CThead skin");
}

// Packets of 4x4 rays swept together (CastOptions::packets) against one ray
// at a time, every hit of every ray: the same buffers, every channel, on
// one surface and on several, with each finder.
TEST(CastBuffer, PacketsGiveTheBufferOfOneRayAtATime)
{
    for (const char* spec :
         {"noise:res=40,seed=9", "torus:res=48", "sphere:res=33", "noise:res=40,seed=9 at 0.4, 0.5, 0.6"}) {
        const std::string text(spec);
        const std::size_t at = text.find(" at ");
        const std::vector<float> Ts = at == std::string::npos
                                          ? std::vector<float>{float(parseGeneratorSpec(spec).threshold)}
                                          : std::vector<float>{0.4f, 0.5f, 0.6f};
        const auto vol = generated(text.substr(0, at), Ts);
        // Under a sanitizer, the sampled finder (the exact one's path) is left out.
        std::vector<const char*> finders = {"linear", "exact"};
        if (!isocut::testing::kUnderSanitizer) finders.push_back("sampled:4");
        for (const char* finder : finders)
            for (const glm::dvec3 eye : {glm::dvec3{1.9, -2.7, 1.3}, glm::dvec3{-0.4, 0.2, -3.1}})
                for (bool relight : {false, true}) {
                    const Camera cam = view(72, 64, eye);
                    CastOptions packets;
                    packets.finder = HitFinder::parse(finder);
                    packets.traversal = TraversalKind::Flat;
                    packets.relight = relight;
                    CastOptions single = packets;
                    single.packets = false;
                    BufferStats sa, sb;
                    const HitBuffer a = castBuffer(*vol, cam, packets, &sa),
                                    b = castBuffer(*vol, cam, single, &sb);
                    const std::string what = std::string(spec) + " " + finder + (relight ? " relit" : "");
                    EXPECT_GT(a.hitCount(), 500u) << what;
                    EXPECT_GT(sa.cast.traversal.packetRays, sa.cast.rays / 8) << what;
                    EXPECT_EQ(sb.cast.traversal.packetRays, 0u) << what;
                    expectSameBuffers(a, b, what);
                }
    }
}
