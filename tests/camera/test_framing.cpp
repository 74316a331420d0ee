#include "camera/camera.h"
#include "camera/fingerprint.h"
#include "camera/framing.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <functional>
#include <vector>

using namespace isocut;

namespace {

std::vector<glm::dvec3> corners(const WorldBox& b)
{
    std::vector<glm::dvec3> out;
    for (int c = 0; c < 8; ++c)
        out.emplace_back(c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z);
    return out;
}

void expectAllCornersInside(const Camera& c, const WorldBox& box)
{
    const RayGenerator gen(c);
    for (const glm::dvec3& p : corners(box)) {
        const auto px = gen.project(p);
        ASSERT_TRUE(px.has_value());
        EXPECT_GE(px->x, 0.0);
        EXPECT_LE(px->x, c.width);
        EXPECT_GE(px->y, 0.0);
        EXPECT_LE(px->y, c.height);
        if (c.projection == Projection::Orthographic) {
            // In front of the image plane, where the rays start.
            EXPECT_GT(glm::dot(p - c.eye, c.target - c.eye), 0.0);
        }
    }
}

// CThead's world box: 256 x 256 x 113 slices at spacing (1, 1, 2).
const WorldBox kHead{{0.0, 0.0, 0.0}, {255.0, 255.0, 224.0}};

}  // namespace

TEST(Framing, PutsEveryBoxCornerInsideTheImage)
{
    for (const Projection p : {Projection::Perspective, Projection::Orthographic})
        for (const auto& [w, h] : {std::pair{300, 300}, std::pair{640, 200}, std::pair{120, 500}})
            for (const glm::dvec3 from : {glm::dvec3(0, -1, 0), glm::dvec3(1, 1, 1), glm::dvec3(0, 0, -1)}) {
                Camera c;
                c.projection = p;
                c.up = {0.0, 0.0, -1.0};  // parallel to one of the directions: framing must cope
                c.width = w;
                c.height = h;
                const Camera framed = frameBox(c, kHead, from);
                SCOPED_TRACE(::testing::Message() << "proj " << int(p) << " " << w << "x" << h << " from "
                                                  << from.x << "," << from.y << "," << from.z);
                expectAllCornersInside(framed, kHead);
                // It looks at the centre from the requested side.
                EXPECT_NEAR(glm::length(framed.target - kHead.centre()), 0.0, 1e-9);
                EXPECT_NEAR(glm::dot(glm::normalize(framed.eye - framed.target), glm::normalize(from)), 1.0,
                            1e-12);
            }
}

TEST(Framing, IsTightWithinTheMargin)
{
    // The box must not come out tiny: with margin 1 the bounding sphere touches
    // the narrower image edge, so some corner projects near it.
    Camera c;
    c.width = c.height = 400;
    const WorldBox cube{{-1, -1, -1}, {1, 1, 1}};
    const Camera framed = frameBox(c, cube, {0, 0, 1}, 1.0);
    EXPECT_NEAR(framed.distance(), std::sqrt(3.0) / std::sin(glm::radians(15.0)), 1e-9);
}

TEST(Framing, OrbitKeepsTheDistanceToTarget)
{
    Camera c = frameBox(Camera{}, kHead, {0, -1, 0.3});
    c.up = {0.0, 0.0, -1.0};
    const double d = c.distance();
    Camera o = c;
    for (int i = 0; i < 50; ++i) {
        o = orbit(o, 13.0, 7.0);
        EXPECT_NEAR(o.distance(), d, 1e-9 * d);
        EXPECT_EQ(o.target, c.target);
    }
    // Pitch stops short of the pole instead of flipping over it.
    const glm::dvec3 up = glm::normalize(o.up);
    EXPECT_LT(glm::dot(glm::normalize(o.eye - o.target), up), std::cos(glm::radians(0.5)));
    EXPECT_NO_THROW(RayGenerator{o});
}

TEST(Framing, OrbitYawTurnsAboutUp)
{
    Camera c;
    c.eye = {0.0, 0.0, 5.0};
    c.target = {0.0, 0.0, 0.0};
    c.up = {0.0, 1.0, 0.0};
    const Camera o = orbit(c, 90.0, 0.0);
    // Counter-clockwise seen from +y: +z goes to +x.
    EXPECT_NEAR(o.eye.x, 5.0, 1e-12);
    EXPECT_NEAR(o.eye.z, 0.0, 1e-12);
    const Camera p = orbit(c, 0.0, 30.0);
    EXPECT_NEAR(p.eye.y, 5.0 * std::sin(glm::radians(30.0)), 1e-12);
}

TEST(Framing, ZoomDolliesAlongTheViewLine)
{
    Camera c;
    c.eye = {1.0, 2.0, 9.0};
    c.target = {1.0, 2.0, 1.0};
    const Camera z = zoom(c, 0.5);
    EXPECT_NEAR(z.distance(), 4.0, 1e-12);
    EXPECT_EQ(z.target, c.target);
    EXPECT_NEAR(glm::dot(glm::normalize(z.target - z.eye), glm::normalize(c.target - c.eye)), 1.0, 1e-15);
    c.projection = Projection::Orthographic;
    c.viewWidth = 6.0;
    EXPECT_NEAR(zoom(c, 0.5).viewWidth, 3.0, 1e-15);
    EXPECT_THROW(zoom(c, 0.0), Error);
}

TEST(Framing, PanMovesTheTargetDepthWithTheMouse)
{
    for (const Projection p : {Projection::Perspective, Projection::Orthographic}) {
        Camera c;
        c.projection = p;
        c.eye = {3.0, -2.0, 8.0};
        c.target = {0.5, 0.5, 0.0};
        c.width = 320;
        c.height = 240;
        const auto before = RayGenerator(c).project(c.target);
        const Camera moved = pan(c, 25.0, -10.0);
        const auto after = RayGenerator(moved).project(c.target);
        ASSERT_TRUE(before && after);
        EXPECT_NEAR(after->x - before->x, 25.0, 1e-9);
        EXPECT_NEAR(after->y - before->y, -10.0, 1e-9);
        EXPECT_NEAR(moved.distance(), c.distance(), 1e-12);
    }
}

TEST(Fingerprint, ChangesWhenAnyParameterChanges)
{
    const Camera base;
    const std::uint64_t f0 = fingerprint(base);
    EXPECT_EQ(fingerprint(Camera{}), f0);

    const std::vector<std::function<void(Camera&)>> changes = {
        [](Camera& c) { c.projection = Projection::Orthographic; },
        [](Camera& c) { c.eye.x += 1e-9; },
        [](Camera& c) { c.eye.y += 1.0; },
        [](Camera& c) { c.eye.z += 1.0; },
        [](Camera& c) { c.target.x += 1.0; },
        [](Camera& c) { c.target.y += 1.0; },
        [](Camera& c) { c.target.z += 1.0; },
        [](Camera& c) { c.up.x += 0.1; },
        [](Camera& c) { c.up.y += 0.1; },
        [](Camera& c) { c.up.z += 0.1; },
        [](Camera& c) { c.fovYDegrees += 1.0; },
        [](Camera& c) { c.viewWidth += 1.0; },
        [](Camera& c) { c.width += 1; },
        [](Camera& c) { c.height += 1; },
        [](Camera& c) { std::swap(c.eye, c.target); },
    };
    std::vector<std::uint64_t> seen{f0};
    for (std::size_t i = 0; i < changes.size(); ++i) {
        Camera c = base;
        changes[i](c);
        const std::uint64_t f = fingerprint(c);
        for (const std::uint64_t s : seen) EXPECT_NE(f, s) << "change " << i;
        seen.push_back(f);
    }
    // Swapping width and height must not collide.
    Camera wide = base;
    wide.width = 640;
    wide.height = 480;
    Camera tall = base;
    tall.width = 480;
    tall.height = 640;
    EXPECT_NE(fingerprint(wide), fingerprint(tall));
}
