// The slice against an independent resampling: the plane's pixel grid written
// out from the frame's documented formula, a trilinear interpolation of the
// grid's voxels written out here, and the generator's analytic field.
#include "viewer/slice.h"

#include "render/render_volume.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"
#include "support/test_support.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

using namespace isocut;

namespace {

PreparedScene sphere(const std::string& spec = "sphere:res=41x41x21")
{
    Scene s;
    s.volume.generate = spec;
    return prepareScene(s);
}

double trilinear(const openvdb::FloatGrid& g, const glm::dvec3& p)
{
    const auto acc = g.getConstAccessor();
    const glm::dvec3 f = glm::floor(p), u = p - f;
    double v = 0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        const double w = (dx ? u.x : 1 - u.x) * (dy ? u.y : 1 - u.y) * (dz ? u.z : 1 - u.z);
        v += w * double(acc.getValue(openvdb::Coord(int(f.x) + dx, int(f.y) + dy, int(f.z) + dz)));
    }
    return v;
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol)
{
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(Slice, AnAxialPlaneHasTheAxesAsItsFrame)
{
    CutPlaneSpec p;
    p.point = glm::dvec3(0, 0, 0.25);
    p.normal = glm::dvec3(0, 0, 2);
    WorldBox box;
    box.lo = glm::dvec3(-1);
    box.hi = glm::dvec3(1);
    const SliceFrame f = sliceFrame(p, box, 100);
    expectNear(f.u, {1, 0, 0}, 1e-15);
    expectNear(f.v, {0, 1, 0}, 1e-15);
    expectNear(f.centre, {0, 0, 0.25}, 1e-15);
    EXPECT_DOUBLE_EQ(f.half, 1.0);                    // the box's square cross-section
    expectNear(f.world(0, 0), {-1, 1, 0.25}, 1e-12);  // top-left corner
    expectNear(f.world(50, 50), {0, 0, 0.25}, 1e-12);
}

TEST(Slice, AnyPlanesFrameIsOrthonormalOnThePlaneAndInvertible)
{
    WorldBox box;
    box.lo = glm::dvec3(0, 0, 0);
    box.hi = glm::dvec3(255, 255, 224);
    for (const glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(0.3, -1, 0.2), glm::dvec3(0.99, 0.1, 0),
                               glm::dvec3(0, 0, -1), glm::dvec3(-1, -1, -1)}) {
        CutPlaneSpec p;
        p.point = glm::dvec3(100, 90, 80);
        p.normal = n;
        const SliceFrame f = sliceFrame(p, box, 64);
        EXPECT_NEAR(glm::length(f.u), 1.0, 1e-12);
        EXPECT_NEAR(glm::length(f.v), 1.0, 1e-12);
        EXPECT_NEAR(glm::dot(f.u, f.v), 0.0, 1e-12);
        expectNear(glm::cross(f.u, f.v), glm::normalize(n), 1e-12);
        EXPECT_NEAR(glm::dot(f.centre - p.point, glm::normalize(n)), 0.0, 1e-9);
        // Every box corner projects inside the image, one onto its edge.
        double edge = 0;
        for (int k = 0; k < 8; ++k) {
            const glm::dvec3 c((k & 1) ? 255 : 0, (k & 2) ? 255 : 0, (k & 4) ? 224 : 0);
            const glm::dvec2 q = f.pixel(c);
            EXPECT_GE(q.x, -1e-9);
            EXPECT_LE(q.x, 64 + 1e-9);
            EXPECT_GE(q.y, -1e-9);
            EXPECT_LE(q.y, 64 + 1e-9);
            edge = std::max({edge, std::abs(q.x - 32), std::abs(q.y - 32)});
        }
        EXPECT_NEAR(edge, 32.0, 1e-9);
        for (const glm::dvec2 q : {glm::dvec2(0.5, 0.5), glm::dvec2(10.25, 60), glm::dvec2(63.5, 2)}) {
            const glm::dvec3 w = f.world(q.x, q.y);
            EXPECT_NEAR(f.distance(w), 0.0, 1e-9);
            const glm::dvec2 back = f.pixel(w);
            EXPECT_NEAR(back.x, q.x, 1e-9);
            EXPECT_NEAR(back.y, q.y, 1e-9);
        }
    }
    CutPlaneSpec zero;
    zero.normal = glm::dvec3(0.0);
    EXPECT_THROW(sliceFrame(zero, box, 64), Error);
}

TEST(Slice, WithAViewTheSliceIsOrientedAsTheCameraSeesThePlane)
{
    WorldBox box;
    box.lo = glm::dvec3(-1);
    box.hi = glm::dvec3(1);
    Camera cam;  // from -y looking +y, up -z (CThead's scene)
    cam.eye = glm::dvec3(0, -5, 0);
    cam.target = glm::dvec3(0.0);
    cam.up = glm::dvec3(0, 0, -1);
    const CameraBasis b = basisOf(cam);
    CutPlaneSpec p;
    p.normal = glm::dvec3(0, 1, 0.2);  // nearly facing the camera
    const SliceFrame f = sliceFrame(p, box, 64, &cam);
    EXPECT_NEAR(glm::dot(f.u, b.right), 1.0, 1e-12);  // the plane is tilted about x only
    EXPECT_GT(glm::dot(f.v, b.up), 0.9);
    EXPECT_NEAR(glm::dot(f.u, f.v), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.u, f.normal), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.v, f.normal), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(glm::dot(glm::cross(f.u, f.v), f.normal)), 1.0, 1e-12);
    // A world point right of another in the 3D image is right of it in the slice.
    const RayGenerator rays(cam);
    const glm::dvec3 a(0.3, 0, 0.1), c(-0.4, 0, 0.1);
    EXPECT_EQ(rays.project(a)->x > rays.project(c)->x, f.pixel(a).x > f.pixel(c).x);
    // A plane seen edge-on keeps the camera's up; one whose normal is the
    // camera's up takes the axis rule.
    CutPlaneSpec side;
    side.normal = glm::dvec3(1, 0, 0);
    const SliceFrame g = sliceFrame(side, box, 64, &cam);
    EXPECT_NEAR(glm::dot(g.v, b.up), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(glm::cross(g.u, g.v) - g.normal), 0.0, 1e-12);
    CutPlaneSpec flat;
    flat.normal = glm::dvec3(0, 0, 1);
    EXPECT_EQ(sliceFrame(flat, box, 64, &cam), sliceFrame(flat, box, 64));
}

TEST(Slice, EqualsAnIndependentResamplingOfTheDensity)
{
    // Spacing 1:1:2 and a tilted plane: every pixel against the documented
    // formula and a trilinear written out here, NaN exactly outside the grid.
    const PreparedScene ps = sphere();
    const RenderVolume& vol = *ps.volume;
    CutPlaneSpec p;
    p.point = glm::dvec3(0.1, -0.2, 0.05);
    p.normal = glm::dvec3(0.3, 0.5, 1.0);
    const int n = 96;
    const SliceFrame f = sliceFrame(p, vol.worldBox(), n);
    std::vector<float> got;
    SliceSampler(vol).sample(f, got);
    ASSERT_EQ(got.size(), std::size_t(n * n));
    std::size_t inside = 0, outside = 0;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const double s = double(n);
            const glm::dvec3 w = f.centre + f.u * (f.half * (2.0 * (x + 0.5) / s - 1.0)) +
                                 f.v * (f.half * (1.0 - 2.0 * (y + 0.5) / s));
            // Index space by hand: the lattice starts at -1, steps 0.05, 0.05, 0.1.
            const glm::dvec3 i((w.x + 1) / 0.05, (w.y + 1) / 0.05, (w.z + 1) / 0.1);
            const float g = got[std::size_t(y * n + x)];
            const bool in = i.x >= 0 && i.y >= 0 && i.z >= 0 && i.x <= 40 && i.y <= 40 && i.z <= 20;
            // Points within rounding of the box's faces may go either way.
            const bool edge = std::min({i.x, i.y, i.z, 40 - i.x, 40 - i.y, 20 - i.z}) > -1e-9 &&
                              std::min({i.x, i.y, i.z, 40 - i.x, 40 - i.y, 20 - i.z}) < 1e-9;
            if (edge) continue;
            SCOPED_TRACE(::testing::Message() << "pixel " << x << "," << y);
            if (!in) {
                EXPECT_TRUE(std::isnan(g));
                ++outside;
                continue;
            }
            ASSERT_FALSE(std::isnan(g));
            EXPECT_NEAR(g, trilinear(vol.density(), i), 1e-5);
            EXPECT_NEAR(g, 0.75 - glm::length(w), 0.02);  // the analytic field, r - |p|
            ++inside;
        }
    EXPECT_GT(inside, std::size_t(n * n / 4));
    EXPECT_GT(outside, std::size_t(n * n / 10));
}

TEST(Slice, ColoursByTheWindowAndDrawsContoursWhereTheThresholdIsCrossed)
{
    const PreparedScene ps = sphere("sphere:res=65");
    const RenderVolume& vol = *ps.volume;
    CutPlaneSpec p;  // z = 0 through the centre
    const int n = 128;
    const SliceFrame f = sliceFrame(p, vol.worldBox(), n);
    std::vector<float> d;
    SliceSampler(vol).sample(f, d);
    SliceLook look;
    look.map = ColourMapId::Gray;
    look.window = {-0.25f, 0.75f};
    look.thresholds = {0.0f};
    look.contourColours = {Rgb8{255, 0, 0}};
    Rgb8Image im;
    colourSlice(d, n, look, im);
    ASSERT_EQ(im.width, n);
    std::size_t contour = 0;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const std::uint8_t* q = im.pixel(x, y);
            const float v = d[std::size_t(y * n + x)];
            const bool red = q[0] == 255 && q[1] == 0 && q[2] == 0;
            if (red) {
                ++contour;
                EXPECT_NEAR(glm::length(f.world(x + 0.5, y + 0.5)), 0.75, 1.5 * 2 * f.half / n);
            } else if (v == v) {
                const int want = int(std::lround(std::clamp((v + 0.25f) / 1.0f, 0.0f, 1.0f) * 255.0f));
                EXPECT_NEAR(q[0], want, 1) << x << "," << y;  // gray: r = g = b = entry
                EXPECT_EQ(q[0], q[2]);
            } else {
                EXPECT_EQ(q[0], look.background.r);
            }
        }
    // About the circle's circumference in pixels, 2 pi 0.75 / pixel size.
    const double circumference = 2 * 3.14159265 * 0.75 / (2 * f.half / n);
    EXPECT_GT(double(contour), 0.8 * circumference);
    EXPECT_LT(double(contour), 2.5 * circumference);
}

TEST(Slice, A512SliceSamplesEveryPixel)
{
    // Issue 17's budget: a slice update in <= 16 ms at 512^2 on two cores.
    const PreparedScene ps = sphere("sphere:res=128");
    const SliceSampler sampler(*ps.volume);
    CutPlaneSpec p;
    p.normal = glm::dvec3(0.2, 0.4, 1.0);
    std::vector<float> d;
    std::vector<double> ms;
    for (int i = 0; i < 12; ++i) {
        p.point = glm::dvec3(0, 0, -0.5 + 0.08 * i);
        const SliceFrame f = sliceFrame(p, ps.volume->worldBox(), 512);
        const auto t0 = std::chrono::steady_clock::now();
        sampler.sample(f, d);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("slice 512x512: median %.2f ms, max %.2f ms\n", ms[ms.size() / 2], ms.back());
    // Printed for the record only: speed is shown by bench-slice
    // (BENCHMARKS.md), never asserted by a test.
    EXPECT_EQ(d.size(), std::size_t(512) * 512);  // size 512 a side
}
