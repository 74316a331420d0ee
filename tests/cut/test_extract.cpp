#include "cut/composite.h"
#include "cut/extract.h"
#include "cut_testing.h"
#include "hitbuffer/hit_buffer_builder.h"
#include "hitbuffer/hitbuffer_testing.h"

#include "shade/oct_normal.h"
#include "shade/pixel.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace isocut {
namespace {

using testing::orthoCamera;
using testing::perspectiveCamera;
using testing::PixelHits;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kI = std::uint32_t(Channel::Intensity), kN = std::uint32_t(Channel::Normal),
                        kS = std::uint32_t(Channel::SurfaceKind), kT = std::uint32_t(Channel::Texture);

HitBuffer bufferOf(int w, int h, HitLayout layout, const PixelHits& px)
{
    HitBufferBuilder builder(w, h, layout);
    auto chunk = builder.chunk();
    for (int p = 0; p < w * h; ++p) {
        chunk.beginPixel(p % w, p / w);
        for (const HitSample& s : px[std::size_t(p)]) chunk.add(s);
    }
    builder.submit(std::move(chunk));
    return builder.assemble();
}

// Random hits at depths where the random cuts (near the origin, eye ~10 away) fall.
PixelHits randomDepthHits(int w, int h, std::mt19937& rng, int surfaces)
{
    std::uniform_int_distribution<int> count(0, 5), byte(0, 255), surface(0, surfaces - 1);
    std::uniform_real_distribution<float> depth(3.0f, 16.0f);
    PixelHits px(std::size_t(w * h));
    for (auto& hits : px) {
        hits.resize(std::size_t(count(rng)));
        for (auto& s : hits) s = {depth(rng), std::uint8_t(byte(rng)), 0, surface(rng), Crossing::Enter, 0};
        std::sort(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.depth < b.depth; });
    }
    return px;
}

ExtractStyle lookStyle()
{
    ExtractStyle st;
    st.surfaces = {{{0.9f, 0.2f, 0.1f}, 0.5f},
                   {{0.1f, 0.8f, 0.2f}, 0.7f},
                   {{0.2f, 0.3f, 1.0f}, 0.3f},
                   {{1.0f, 1.0f, 0.0f}, 1.0f}};
    st.background = {10, 20, 30};
    st.depth = true;
    return st;
}

Rgb8 pixelOf(const CutImage& img, int x, int y)
{
    const std::uint8_t* p = img.colour.pixel(x, y);
    return {p[0], p[1], p[2]};
}

TEST(Extract, FirstVisibleHitEqualsBruteForceForRandomCuts)
{
    std::mt19937 rng(31);
    const ExtractStyle st = lookStyle();
    int partlyCut = 0;  // trials where the cut hid some first hits but not all
    for (int trial = 0; trial < 60; ++trial) {
        const int w = 17 + trial % 5, h = 11, surfaces = trial % 3 == 0 ? 1 : 4;
        const PixelHits px = randomDepthHits(w, h, rng, surfaces);
        const HitBuffer buf = bufferOf(w, h, HitLayout{surfaces > 1 ? kI | kS : kI}, px);
        // Keep-only sets take the near/far fast path; the others the general one.
        const CutSet cuts = testing::randomCutSet(rng, 6, trial % 2 == 1, trial % 4 == 3);
        const Camera cam = trial % 5 == 0 ? orthoCamera(w, h, 3.0)
                                          : perspectiveCamera(w, h, testing::randomUnit(rng) * 10.0);
        const CutView view(cam, cuts);
        const CutImage img = extract(buf, view, st);
        int shown = 0, firstHidden = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const RayCut rc = view.ray(x, y);
                Rgb8 want = st.background;
                float z = kInf;
                const auto& hits = px[std::size_t(y * w + x)];
                if (!hits.empty() && !rc.visible(hits[0].depth, hits[0].surface)) ++firstHidden;
                for (const HitSample& s : hits)
                    if (rc.visible(s.depth, s.surface)) {
                        want = shadePixel(st.surfaces[std::size_t(s.surface)].colour, s.intensity);
                        z = s.depth;
                        ++shown;
                        break;
                    }
                ASSERT_EQ(pixelOf(img, x, y), want) << "trial " << trial << " pixel " << x << "," << y;
                ASSERT_EQ(img.depth.at(x, y), z);
            }
        partlyCut += shown > 0 && firstHidden > 0;
    }
    EXPECT_GT(partlyCut, 20);
}

// The same hits with their offsets started just below 2^32, so that they wrap
// inside the buffer: what a buffer of more than 2^32 hits looks like to the
// row loops (hit_buffer.h). Every style must give the image the plain
// offsets give, on the fast paths and the general one.
HitBuffer wrapped(const HitBuffer& b, std::uint32_t origin)
{
    HitChannels c = b.channels();
    for (std::uint32_t& o : c.offsets) o += origin;
    return HitBuffer(b.width(), b.height(), b.layout(), std::move(c), b.droppedHits(), b.maxHitsPerRay());
}

TEST(Extract, OffsetsThatWrapPast32BitsGiveTheSameImages)
{
    std::mt19937 rng(77);
    for (int trial = 0; trial < 24; ++trial) {
        const int w = 13 + trial % 4, h = 9, surfaces = trial % 3 == 0 ? 1 : 3;
        PixelHits px = randomDepthHits(w, h, rng, surfaces);
        for (auto& hits : px)
            for (std::size_t i = 0; i < hits.size(); ++i)
                hits[i].crossing = i % 2 ? Crossing::Exit : Crossing::Enter;
        const HitBuffer plain = bufferOf(w, h, HitLayout{surfaces > 1 || trial % 2 ? kI | kS : kI}, px);
        // Wrap in the middle of the buffer, and right at its first hit.
        const std::uint32_t origin = trial % 2 ? 0u - std::uint32_t(plain.hitCount() / 2) : 0u - 1u;
        const HitBuffer wide = wrapped(plain, origin);
        ASSERT_TRUE(wide.wide());
        ASSERT_FALSE(plain.wide());
        for (std::size_t p = 0; p < plain.pixelCount(); ++p) {
            ASSERT_EQ(wide.begin(p), plain.begin(p));
            ASSERT_EQ(wide.count(p), plain.count(p));
        }
        ExtractStyle st = lookStyle();
        st.caps = plain.layout().has(Channel::SurfaceKind) && trial % 4 != 2;
        st.translucency = trial % 4 == 2;
        const BlinnPhong phong(Lighting{}, Material{});
        st.lighting = &phong;
        const CutSet cuts = testing::randomCutSet(rng, 4, trial % 2 == 1, trial % 3 == 2);
        const CutView view(perspectiveCamera(w, h, testing::randomUnit(rng) * 10.0), cuts);
        const CutImage a = extract(plain, view, st), b = extract(wide, view, st);
        EXPECT_EQ(a.colour.rgb, b.colour.rgb) << "trial " << trial;
        EXPECT_EQ(a.depth.data, b.depth.data) << "trial " << trial;
    }
}

TEST(Extract, UncutShowsEveryPixelsFirstHit)
{
    std::mt19937 rng(3);
    const PixelHits px = randomDepthHits(8, 8, rng, 1);
    const CutImage img =
        extract(bufferOf(8, 8, HitLayout{kI}, px), CutView(orthoCamera(8, 8), CutSet()), lookStyle());
    for (int p = 0; p < 64; ++p)
        EXPECT_EQ(img.depth.data[std::size_t(p)],
                  px[std::size_t(p)].empty() ? kInf : px[std::size_t(p)][0].depth);
}

TEST(Extract, CompositesFrontToBackInDepthOrder)
{
    ExtractStyle st = lookStyle();
    st.translucency = true;
    const CutView view(orthoCamera(1, 1), CutSet());
    auto one = [&](std::vector<HitSample> hits) {
        return pixelOf(extract(bufferOf(1, 1, HitLayout{kI | kS}, {hits}), view, st), 0, 0);
    };
    const HitSample red{5.0f, 200, 0, 0}, green{6.0f, 150, 0, 1}, blue{7.0f, 255, 0, 2},
        opaque{8.0f, 100, 0, 3};
    FrontToBack ref;
    ref.add(shadePixel(st.surfaces[0].colour, 200), 0.5f);
    ref.add(shadePixel(st.surfaces[1].colour, 150), 0.7f);
    ref.add(shadePixel(st.surfaces[2].colour, 255), 0.3f);
    EXPECT_EQ(one({red, green, blue}), ref.over(st.background));
    // Red in front of green is not green in front of red.
    HitSample red2 = red, green2 = green;
    red2.depth = 6.0f;
    green2.depth = 5.0f;
    EXPECT_NE(one({green2, red2, blue}), one({red, green, blue}));
    // An opaque surface ends the ray: what lies behind it cannot show.
    const Rgb8 front = one({red, opaque});
    EXPECT_EQ(one({red, opaque, green2 = {9.0f, 255, 0, 1}}), front);
    FrontToBack ref2;
    ref2.add(shadePixel(st.surfaces[0].colour, 200), 0.5f);
    ref2.add(shadePixel(st.surfaces[3].colour, 100), 1.0f);
    EXPECT_TRUE(ref2.opaque());
    EXPECT_EQ(front, ref2.over(st.background));
    // Cut hits are skipped: a near plane at t = 5.5 removes red.
    const CutView cutView(orthoCamera(1, 1),
                          CutSet({{{0, 0, 4.5}, {0, 0, -1}, CutMode::Keep, 0, kAllSurfaces}}));
    FrontToBack ref3;
    ref3.add(shadePixel(st.surfaces[1].colour, 150), 0.7f);
    ref3.add(shadePixel(st.surfaces[2].colour, 255), 0.3f);
    EXPECT_EQ(pixelOf(extract(bufferOf(1, 1, HitLayout{kI | kS}, {{red, green, blue}}), cutView, st), 0, 0),
              ref3.over(st.background));
}

// Two concentric spheres (outer surface 0, radius 1; inner surface 1, radius
// 0.5) seen along -z by an orthographic camera; every ray's hits as an exact
// finder reports them: enter outer, enter inner, exit inner, exit outer.
PixelHits nestedSpheres(const CutView& view, int w, int h)
{
    PixelHits px(std::size_t(w * h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Ray r = view.rays().pixelRay(x, y);
            const double rr = r.origin.x * r.origin.x + r.origin.y * r.origin.y;
            auto& hits = px[std::size_t(y * w + x)];
            for (double R : {1.0, 0.5})
                if (rr < R * R) {
                    const double half = std::sqrt(R * R - rr);
                    const int s = R == 1.0 ? 0 : 1;
                    hits.push_back({float(10.0 - half), 77, 0, s, Crossing::Enter});
                    hits.push_back({float(10.0 + half), 77, 0, s, Crossing::Exit});
                }
            std::sort(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.depth < b.depth; });
        }
    return px;
}

TEST(Extract, CapsAppearExactlyWhereParitySaysOnNestedSpheres)
{
    const int w = 48, h = 48;
    const BlinnPhong lighting(Lighting{}, Material{});
    ExtractStyle st = lookStyle();
    st.caps = true;
    st.lighting = &lighting;
    // Keep z <= 0.1 (the near face a little in front of the centre).
    const CutView view(orthoCamera(w, h, 2.4),
                       CutSet({{{0, 0, 0.1}, {0, 0, -1}, CutMode::Keep, 0, kAllSurfaces}}));
    const PixelHits px = nestedSpheres(view, w, h);
    const CutImage img = extract(bufferOf(w, h, HitLayout{kI | kS}, px), view, st);
    const float q = lighting.intensity({0, 0, 0.1f}, {0, 0, 1}, {0, 0, 1});
    int outerCaps = 0, innerCaps = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const RayCut rc = view.ray(x, y);
            const float nearT = rc.near(0);
            // Parity per surface from the hit list: Enter - Exit before the face.
            int in[2] = {0, 0};
            const HitSample* firstKept = nullptr;
            for (const HitSample& s : px[std::size_t(y * w + x)]) {
                if (s.depth < nearT)
                    in[s.surface] += s.crossing == Crossing::Enter ? 1 : -1;
                else if (!firstKept)
                    firstKept = &s;
            }
            Rgb8 want = st.background;
            float z = kInf;
            if (in[1] % 2) {
                want = shadePixel(st.surfaces[1].colour, quantizeIntensity(q));
                z = nearT;
                ++innerCaps;
            } else if (in[0] % 2) {
                want = shadePixel(st.surfaces[0].colour, quantizeIntensity(q));
                z = nearT;
                ++outerCaps;
            } else if (firstKept) {
                want = shadePixel(st.surfaces[std::size_t(firstKept->surface)].colour, firstKept->intensity);
                z = firstKept->depth;
            }
            ASSERT_EQ(pixelOf(img, x, y), want) << x << "," << y;
            ASSERT_EQ(img.depth.at(x, y), z) << x << "," << y;
            // And geometrically: a cap of the inner sphere inside radius ~0.49 of the axis.
            const Ray r = view.rays().pixelRay(x, y);
            const double rad = std::hypot(r.origin.x, r.origin.y);
            if (rad < 0.48) {
                EXPECT_EQ(want, shadePixel(st.surfaces[1].colour, quantizeIntensity(q)));
            }
            if (rad > 0.51 && rad < 0.99) {
                EXPECT_EQ(want, shadePixel(st.surfaces[0].colour, quantizeIntensity(q)));
            }
        }
    EXPECT_GT(innerCaps, 100);
    EXPECT_GT(outerCaps, 300);

    // Without caps the same cut shows the inner sphere's far side and the
    // outer sphere's inside instead.
    st.caps = false;
    const CutImage plain = extract(bufferOf(w, h, HitLayout{kI | kS}, px), view, st);
    EXPECT_NE(pixelOf(plain, w / 2, h / 2), pixelOf(img, w / 2, h / 2));
}

TEST(Extract, CapColourCallbackAndCarvedFaces)
{
    const int w = 40, h = 40;
    const BlinnPhong lighting(Lighting{}, Material{});
    ExtractStyle st = lookStyle();
    st.caps = true;
    st.lighting = &lighting;
    st.capColour = [](const glm::dvec3& p, int) { return Rgb{float(p.x > 0 ? 1 : 0), 0.0f, 1.0f}; };
    // Carve the slab z > -0.2 within |x| < ... : a region z > -0.2 (one plane).
    const CutView view(orthoCamera(w, h, 2.4),
                       CutSet({{{0, 0, -0.2}, {0, 0, -1}, CutMode::Carve, 0, kAllSurfaces}}));
    const PixelHits px = nestedSpheres(view, w, h);
    const CutImage img = extract(bufferOf(w, h, HitLayout{kI | kS}, px), view, st);
    const Rgb8 right = pixelOf(img, w - 12, h / 2), left = pixelOf(img, 11, h / 2);
    EXPECT_GT(right.r, 100);  // the callback's colour, at the carved region's far face
    EXPECT_EQ(left.r, 0);
    EXPECT_GT(left.b, 100);
    EXPECT_EQ(img.depth.at(w - 12, h / 2), 10.2f);
}

TEST(Extract, CapWhenTheEyeIsInsideTheSolid)
{
    // One ray whose first crossing is an Exit: the eye is in the solid, so the
    // near face in front of that exit is a cap.
    const BlinnPhong lighting(Lighting{}, Material{});
    ExtractStyle st = lookStyle();
    st.caps = true;
    st.lighting = &lighting;
    const CutView view(orthoCamera(1, 1), CutSet({{{0, 0, 5}, {0, 0, -1}, CutMode::Keep, 0, kAllSurfaces}}));
    const HitSample exit{7.0f, 50, 0, 2, Crossing::Exit};
    const CutImage img = extract(bufferOf(1, 1, HitLayout{kI | kS}, {{exit}}), view, st);
    EXPECT_EQ(img.depth.at(0, 0), 5.0f);
    EXPECT_NE(pixelOf(img, 0, 0), shadePixel(st.surfaces[2].colour, 50));
    // A touch does not count as a crossing.
    const HitSample touch{4.0f, 50, 0, 2, Crossing::Touch};
    const CutImage img2 = extract(bufferOf(1, 1, HitLayout{kI | kS}, {{touch, exit}}), view, st);
    EXPECT_EQ(img2.depth.at(0, 0), 5.0f);
}

TEST(Extract, RelightsFromStoredNormals)
{
    const CutView view(perspectiveCamera(6, 5), CutSet());
    PixelHits px(30);
    std::mt19937 rng(8);
    for (int p = 0; p < 30; ++p)
        px[std::size_t(p)] = {{9.0f + 0.01f * p, 0, encodeOctNormal(glm::vec3(testing::randomUnit(rng))), 0}};
    const HitBuffer buf = bufferOf(6, 5, HitLayout{kN}, px);
    ExtractStyle st = lookStyle();
    st.relight = true;
    Lighting a, b;
    a.lights = {Light::directional({1, 0, 0})};
    b.lights = {Light::directional({0, 1, 0})};
    const BlinnPhong la(a, Material{}), lb(b, Material{});
    st.lighting = &la;
    const CutImage ia = extract(buf, view, st);
    st.lighting = &lb;
    const CutImage ib = extract(buf, view, st);
    EXPECT_NE(ia.colour, ib.colour);  // moving the light re-shades
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 6; ++x) {
            const HitSample& s = px[std::size_t(y * 6 + x)][0];
            const Ray r = view.rays().pixelRay(x, y);
            const float i =
                la.intensity(glm::vec3(r.at(double(s.depth))), decodeOctNormal(s.normal), glm::vec3(-r.dir));
            EXPECT_EQ(pixelOf(ia, x, y), shadePixel(st.surfaces[0].colour, quantizeIntensity(i)));
        }
}

TEST(Extract, TextureColoursReplaceTheSurfaceColour)
{
    const CutView view(orthoCamera(4, 1), CutSet());
    PixelHits px(4);
    for (int x = 0; x < 4; ++x)
        px[std::size_t(x)] = {{5.0f, 200, 0, 0, Crossing::Enter, quantizeUnit16(x / 3.0f)}};
    ExtractStyle st = lookStyle();
    st.texture = ColourMapId::Viridis;
    const CutImage img = extract(bufferOf(4, 1, HitLayout{kI | kT}, px), view, st);
    for (int x = 0; x < 4; ++x)
        EXPECT_EQ(pixelOf(img, x, 0),
                  shadePixel(colourMap(ColourMapId::Viridis, dequantizeUnit16(px[std::size_t(x)][0].texture)),
                             200));
}

TEST(Extract, RefusesWhatTheBufferCannotGive)
{
    const CutView view(orthoCamera(2, 2), CutSet());
    const HitBuffer plain = bufferOf(2, 2, HitLayout{kI}, PixelHits(4, {{1.0f}}));
    const BlinnPhong lighting(Lighting{}, Material{});
    ExtractStyle st;
    EXPECT_THROW(extract(plain, CutView(orthoCamera(3, 2), CutSet()), st), Error);
    st.caps = true;
    st.lighting = &lighting;
    EXPECT_THROW(extract(plain, view, st), Error);  // no crossings
    st = {};
    st.relight = true;
    st.lighting = &lighting;
    EXPECT_THROW(extract(plain, view, st), Error);  // no normals
    st = {};
    st.texture = ColourMapId::Gray;
    EXPECT_THROW(extract(plain, view, st), Error);
    st = {};
    EXPECT_THROW(extract(bufferOf(2, 2, HitLayout{kN}, PixelHits(4, {{1.0f}})), view, st),
                 Error);  // no intensity
    EXPECT_NO_THROW(extract(plain, view, st));
}

TEST(Extract, ReusesTheOutputImage)
{
    const CutView view(orthoCamera(5, 4), CutSet());
    std::mt19937 rng(1);
    const HitBuffer buf = bufferOf(5, 4, HitLayout{kI}, randomDepthHits(5, 4, rng, 1));
    CutImage out;
    extract(buf, view, lookStyle(), out);
    const auto* data = out.colour.rgb.data();
    extract(buf, view, lookStyle(), out);
    EXPECT_EQ(out.colour.rgb.data(), data);
    EXPECT_EQ(out.colour, extract(buf, view, lookStyle()).colour);
}

}  // namespace
}  // namespace isocut

namespace isocut {
namespace {

// What a renderer casting a cut directly does: hand each ray's hits to the
// shader (stopping at the first kept one when the shader says it may). It must
// equal the extraction for every effect.
TEST(Extract, EqualsTheDirectCastPathForEveryEffect)
{
    std::mt19937 rng(77);
    const BlinnPhong lighting(Lighting{}, Material{});
    int capsOnKeepOnlyCuts = 0;  // cap pixels of one-group keep-only sets (their own row loop)
    for (int trial = 0; trial < 96; ++trial) {
        const int w = 15, h = 9;
        ExtractStyle st = lookStyle();
        st.lighting = &lighting;
        st.caps = trial % 4 == 1 || trial % 4 == 3;
        st.translucency = trial % 4 >= 2;
        st.relight = trial % 3 == 1;
        if (trial % 5 == 2) st.texture = ColourMapId::Hot;
        HitLayout layout{std::uint32_t(st.relight ? kN : kI) | kS | (st.texture ? kT : 0u)};
        PixelHits px = randomDepthHits(w, h, rng, 4);
        std::uniform_int_distribution<int> crossing(0, 2);
        std::uniform_int_distribution<std::uint32_t> word;
        for (auto& hits : px)
            for (auto& s : hits) {
                s.crossing = Crossing(crossing(rng));
                s.normal = encodeOctNormal(glm::vec3(testing::randomUnit(rng)));
                s.texture = std::uint16_t(word(rng));
            }
        const HitBuffer buf = bufferOf(w, h, layout, px);
        // Half the sets keep-only for all surfaces: the paper's cut, which
        // extraction runs on its own row loops (with caps too).
        const bool keepOnly = trial % 8 >= 4;
        const CutSet cuts = testing::randomCutSet(rng, 6, !keepOnly, !keepOnly);
        const CutView view(perspectiveCamera(w, h, testing::randomUnit(rng) * 10.0), cuts);
        const CutImage img = extract(buf, view, st);
        const CutShader shader(view, st, layout);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                std::vector<HitSample> ray = px[std::size_t(y * w + x)];
                if (shader.stopsAtFirstKeptHit()) {
                    const RayCut rc = view.ray(x, y);
                    auto kept = std::find_if(ray.begin(), ray.end(), [&](const HitSample& s) {
                        return rc.visible(s.depth, s.surface);
                    });
                    if (kept != ray.end()) ray.erase(kept + 1, ray.end());
                }
                const CutShader::Pixel p = shader.shade(ray, x, y);
                ASSERT_EQ(pixelOf(img, x, y), p.colour) << "trial " << trial << " pixel " << x << "," << y;
                ASSERT_EQ(img.depth.at(x, y), p.depth) << "trial " << trial;
                const RayCut rc = view.ray(x, y);
                if (st.caps && keepOnly && !cuts.empty() && p.depth == rc.near(0)) ++capsOnKeepOnlyCuts;
            }
    }
    EXPECT_GT(capsOnKeepOnlyCuts, 100);
}

}  // namespace
}  // namespace isocut
