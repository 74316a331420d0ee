#include "cut/cut_view.h"
#include "cut/depth_buffers.h"
#include "cut_testing.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <deque>

#include <bit>
#include <cmath>
#include <limits>

namespace isocut {
namespace {

using testing::orthoCamera;
using testing::perspectiveCamera;
constexpr float kInf = std::numeric_limits<float>::infinity();

CutPlane keep(glm::dvec3 p, glm::dvec3 n)
{
    return CutPlane{p, n, CutMode::Keep, 0, kAllSurfaces};
}
CutPlane carve(glm::dvec3 p, glm::dvec3 n, int region = 0)
{
    return CutPlane{p, n, CutMode::Carve, region, kAllSurfaces};
}

// The ray of a 1x1 perspective camera runs exactly along the view axis: from
// (0, 0, 10) along -z, so t is 10 - z.
RayCut axisRay(std::vector<CutPlane> planes)
{
    // A RayCut points into its CutView's tables (cut/ray_cut.h), so each view
    // lives as long as the test program (a deque never moves its elements).
    static std::deque<CutView> views;
    return views.emplace_back(perspectiveCamera(1, 1), CutSet(std::move(planes))).ray(0, 0);
}

TEST(CutSet, RefusesBadPlanesNamingTheIndex)
{
    auto message = [](std::vector<CutPlane> planes) {
        try {
            CutSet s(std::move(planes));
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const CutPlane good = keep({0, 0, 0}, {0, 0, 1});
    EXPECT_NE(message({good, keep({0, 0, 0}, {0, 0, 0})}).find("cut plane 1: normal is zero"),
              std::string::npos);
    EXPECT_NE(message({keep({0, 0, 0}, {NAN, 0, 1})}).find("cut plane 0: normal is not finite"),
              std::string::npos);
    EXPECT_NE(message({good, good, keep({0, 0, 0}, {1e308, 1e308, 0})}).find("cut plane 2"),
              std::string::npos);
    EXPECT_NE(message({keep({INFINITY, 0, 0}, {0, 0, 1})}).find("cut plane 0: point"), std::string::npos);
    CutPlane none = good;
    none.surfaces = 0;
    EXPECT_NE(message({good, none}).find("cut plane 1"), std::string::npos);
    EXPECT_THROW(surfaceMask(std::vector<int>{0, 64}), Error);
    EXPECT_THROW(surfaceMask(std::vector<int>{-1}), Error);
    EXPECT_EQ(surfaceMask(std::vector<int>{0, 2, 63}), SurfaceMask(5) | (SurfaceMask(1) << 63));
    // Normals are stored unit length.
    EXPECT_DOUBLE_EQ(CutSet({keep({0, 0, 0}, {0, 3, 4})}).planes()[0].normal.y, 0.6);
}

TEST(CutSet, GroupsSurfacesByThePlanesThatApply)
{
    CutPlane skin = keep({0, 0, 0}, {0, 0, 1});
    skin.surfaces = 1;  // surface 0 only
    const CutSet s({skin, keep({0, 0, 0}, {1, 0, 0})});
    EXPECT_EQ(s.groupCount(), 2);
    EXPECT_NE(s.groupOf(0), s.groupOf(1));
    for (int k = 2; k < 64; ++k) EXPECT_EQ(s.groupOf(k), s.groupOf(1));
    EXPECT_EQ(s.keepPlanes(s.groupOf(0)).size(), 2u);
    EXPECT_EQ(s.keepPlanes(s.groupOf(1)).size(), 1u);
    EXPECT_EQ(CutSet().groupCount(), 1);
    EXPECT_FALSE(CutSet().hasCarve());
}

TEST(RayCut, HandComputedKeepCases)
{
    // Facing along the ray (D·N > 0): keeps z <= 2, i.e. t >= 8.
    RayCut r = axisRay({keep({0, 0, 2}, {0, 0, -1})});
    EXPECT_EQ(r.near(0), 8.0f);
    EXPECT_EQ(r.far(0), kInf);
    // Facing against it: keeps z >= 2, t <= 8.
    r = axisRay({keep({0, 0, 2}, {0, 0, 1})});
    EXPECT_EQ(r.near(0), 0.0f);
    EXPECT_EQ(r.far(0), 8.0f);
    // Both, with a second near plane further on: the max and the min.
    r = axisRay({keep({0, 0, 2}, {0, 0, -1}), keep({0, 0, -1}, {0, 0, -2}), keep({0, 0, -3}, {0, 0, 1}),
                 keep({0, 0, -2}, {0, 0, 1})});
    EXPECT_EQ(r.near(0), 11.0f);
    EXPECT_EQ(r.far(0), 12.0f);
    // Parallel, the eye on the kept side: everything kept.
    r = axisRay({keep({-1, 0, 0}, {1, 0, 0})});
    EXPECT_EQ(r.near(0), 0.0f);
    EXPECT_EQ(r.far(0), kInf);
    // Parallel, the eye on the cut side: everything cut.
    r = axisRay({keep({1, 0, 0}, {1, 0, 0})});
    EXPECT_EQ(r.near(0), kInf);
    EXPECT_EQ(r.far(0), -kInf);
    for (float t : {0.0f, 1.0f, 1e30f, kInf}) EXPECT_FALSE(r.visible(t, 0));
    // Parallel through the eye: on the plane is kept.
    r = axisRay({keep({0, 0, 0}, {0, 1, 0})});
    EXPECT_TRUE(r.visible(5.0f, 0));
    // A plane through the eye.
    r = axisRay({keep({0, 0, 10}, {0, 0, -1})});
    EXPECT_EQ(r.near(0), 0.0f);
    EXPECT_TRUE(r.visible(0.0f, 0));
    r = axisRay({keep({0, 0, 10}, {0, 0, 1})});
    EXPECT_EQ(r.far(0), 0.0f);
    EXPECT_TRUE(r.visible(0.0f, 0));
    EXPECT_FALSE(r.visible(1e-6f, 0));
    // Behind the eye, facing along: keeps z <= 12, all of the ray.
    r = axisRay({keep({0, 0, 12}, {0, 0, -1})});
    EXPECT_EQ(r.near(0), 0.0f);
    EXPECT_EQ(r.far(0), kInf);
    // Behind the eye, facing against: keeps z >= 12, none of it.
    r = axisRay({keep({0, 0, 12}, {0, 0, 1})});
    EXPECT_EQ(r.far(0), -2.0f);
    EXPECT_FALSE(r.visible(0.0f, 0));
    // Empty kept region: z <= 2 and z >= 5.
    r = axisRay({keep({0, 0, 2}, {0, 0, -1}), keep({0, 0, 5}, {0, 0, 1})});
    EXPECT_GT(r.near(0), r.far(0));
    for (float t = 0.0f; t < 20.0f; t += 0.25f) EXPECT_FALSE(r.visible(t, 0)) << t;
    // A point exactly on the plane is kept; the float just in front is not.
    r = axisRay({keep({0, 0, 2}, {0, 0, -1}), keep({0, 0, 1}, {0, 0, 1})});
    EXPECT_TRUE(r.visible(8.0f, 0));
    EXPECT_TRUE(r.visible(9.0f, 0));
    EXPECT_FALSE(r.visible(std::nextafter(8.0f, 0.0f), 0));
    EXPECT_FALSE(r.visible(std::nextafter(9.0f, 10.0f), 0));
}

TEST(RayCut, HandComputedCarveCases)
{
    // A slab -1 < z < 1 carved: removes t in (9, 11), the faces kept.
    RayCut r = axisRay({carve({0, 0, 1}, {0, 0, 1}), carve({0, 0, -1}, {0, 0, -1})});
    ASSERT_EQ(r.removedCount(), 1);
    EXPECT_EQ(r.removed(0).t0, 9.0f);
    EXPECT_EQ(r.removed(0).t1, 11.0f);
    EXPECT_TRUE(r.visible(9.0f, 0));
    EXPECT_FALSE(r.visible(10.0f, 0));
    EXPECT_TRUE(r.visible(11.0f, 0));
    // A region the ray runs beside (parallel plane, eye outside it) removes nothing.
    r = axisRay({carve({0, 0, 1}, {0, 0, 1}), carve({-1, 0, 0}, {1, 0, 0})});
    for (float t = 0.0f; t < 20.0f; t += 0.5f) EXPECT_TRUE(r.visible(t, 0));
    // Parallel plane with the eye inside it: the other plane decides alone.
    r = axisRay({carve({0, 0, 1}, {0, 0, 1}), carve({1, 0, 0}, {1, 0, 0})});
    EXPECT_TRUE(r.visible(9.0f, 0));
    EXPECT_FALSE(r.visible(9.5f, 0));
    EXPECT_FALSE(r.visible(100.0f, 0));
    // Two regions: a union.
    r = axisRay({carve({0, 0, 1}, {0, 0, 1}, 0), carve({0, 0, 0}, {0, 0, -1}, 0),
                 carve({0, 0, -2}, {0, 0, 1}, 7), carve({0, 0, -3}, {0, 0, -1}, 7)});
    EXPECT_EQ(r.removedCount(), 2);
    EXPECT_FALSE(r.visible(9.5f, 0));
    EXPECT_TRUE(r.visible(11.0f, 0));
    EXPECT_FALSE(r.visible(12.5f, 0));
    EXPECT_TRUE(r.visible(14.0f, 0));
}

TEST(RayCut, OrthographicRaysAgreeWithTheGeometry)
{
    // Orthographic rays along -z from z = 10 through each pixel centre.
    const Camera cam = orthoCamera(8, 6, 4.0);
    const CutView view(cam, CutSet({keep({0, 0, 0}, {0.3, 0.2, -1.0})}));
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x) {
            const Ray r = view.rays().pixelRay(x, y);
            const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.2, -1.0));
            const double t = glm::dot(-r.origin, n) / glm::dot(r.dir, n);
            EXPECT_NEAR(view.ray(x, y).near(0), t, 1e-5 * t);
        }
}

TEST(RayCut, VisibleMatchesBruteForceOnRandomRays)
{
    std::mt19937 rng(2024);
    int checked = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const CutSet cuts = testing::randomCutSet(rng);
        const bool ortho = trial % 3 == 0;
        const Camera cam =
            ortho ? orthoCamera(9, 7, 3.0) : perspectiveCamera(9, 7, testing::randomUnit(rng) * 6.0, 40);
        const CutView view(cam, cuts);
        std::uniform_int_distribution<int> px(0, 8), py(0, 6), surface(0, 3);
        std::uniform_real_distribution<float> tt(0.0f, 14.0f);
        for (int k = 0; k < 40; ++k) {
            const int x = px(rng), y = py(rng);
            const RayCut rc = view.ray(x, y);
            const Ray ray = view.rays().pixelRay(x, y);
            for (int j = 0; j < 20; ++j) {
                const float t = tt(rng);
                const int s = surface(rng);
                bool margin;
                const bool expect =
                    testing::keptReference(cuts, ray.at(double(t)), s, 1e-4 * (1.0 + t), margin);
                if (margin) continue;
                ++checked;
                ASSERT_EQ(rc.visible(t, s), expect)
                    << "trial " << trial << " pixel " << x << "," << y << " t " << t;
            }
        }
    }
    EXPECT_GT(checked, 100000);
}

TEST(RayCut, BoxCornerAndWedgeAgainstPointInRegion)
{
    std::mt19937 rng(5);
    // A box corner: x > 0, y > 0, z > 0 carved (three planes, normals pointing out of it).
    const CutSet corner(
        {carve({0, 0, 0}, {-1, 0, 0}), carve({0, 0, 0}, {0, -1, 0}), carve({0, 0, 0}, {0, 0, -1})});
    // A wedge: two planes through the y axis.
    const CutSet wedge({carve({0, 0, 0}, {-1, 0, 1}, 3), carve({0, 0, 0}, {-1, 0, -1}, 3)});
    for (const CutSet* cuts : {&corner, &wedge}) {
        const CutView view(perspectiveCamera(31, 29, {3.0, 4.0, 5.0}, 50), *cuts);
        int removed = 0;
        for (int y = 0; y < 29; ++y)
            for (int x = 0; x < 31; ++x) {
                const RayCut rc = view.ray(x, y);
                const Ray ray = view.rays().pixelRay(x, y);
                for (float t = 0.0f; t < 14.0f; t += 0.37f) {
                    const glm::dvec3 p = ray.at(double(t));
                    bool inside = true, margin = false;
                    for (const CutPlane& c : cuts->planes()) {
                        const double g = glm::dot(p - c.point, c.normal);
                        inside = inside && g < 0.0;
                        margin = margin || std::abs(g) < 1e-4;
                    }
                    if (margin) continue;
                    removed += inside;
                    ASSERT_EQ(rc.visible(t, 0), !inside) << x << "," << y << " t " << t;
                }
            }
        EXPECT_GT(removed, 100);  // the region really is in view
    }
}

TEST(RayCut, PerSurfaceCutsLeaveOtherSurfacesAlone)
{
    CutPlane skin = keep({0, 0, 2}, {0, 0, -1});
    skin.surfaces = surfaceMask(std::vector<int>{0});
    CutPlane carveBone = carve({0, 0, -1}, {0, 0, 1});
    carveBone.surfaces = surfaceMask(std::vector<int>{1});
    const RayCut r = axisRay({skin, carveBone});
    EXPECT_FALSE(r.visible(5.0f, 0));
    EXPECT_TRUE(r.visible(5.0f, 1));
    EXPECT_TRUE(r.visible(5.0f, 2));
    EXPECT_TRUE(r.visible(12.0f, 0));
    EXPECT_FALSE(r.visible(12.0f, 1));  // z = -2 is in the bone's carved half-space
    EXPECT_TRUE(r.visible(12.0f, 2));
}

TEST(RayCut, NoNaNForRandomAndNearParallelPlanes)
{
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 60; ++trial) {
        const Camera cam = trial % 2 ? orthoCamera(23, 17) : perspectiveCamera(23, 17, {0.0, 0.0, 10.0}, 60);
        const RayGenerator gen(cam);
        std::vector<CutPlane> planes;
        for (int k = 0; k < 6; ++k) {
            // A normal perpendicular to some pixel's ray, give or take a hair.
            const glm::dvec3 d = gen.pixelRay(int(k * 3 % 23), int(k * 5 % 17)).dir;
            glm::dvec3 n = glm::cross(d, testing::randomUnit(rng));
            const double eps[] = {0.0, 1e-12, 1e-9, 1e-7, 1e-6, 1e-3};
            n = glm::normalize(n) + eps[k] * d;
            const glm::dvec3 p = k == 0 ? cam.eye : glm::dvec3(u(rng), u(rng), u(rng));
            planes.push_back({p, n, k % 2 ? CutMode::Carve : CutMode::Keep, k % 3, kAllSurfaces});
        }
        const CutView view(cam, CutSet(planes));
        CutView::Row row;
        for (int y = 0; y < 17; ++y) {
            view.evaluateRow(y, row);
            for (int x = 0; x < 23; ++x) {
                const RayCut rc = row.at(x);
                ASSERT_FALSE(std::isnan(rc.near(0)) || std::isnan(rc.far(0))) << trial;
                for (int i = 0; i < rc.removedCount(); ++i)
                    ASSERT_FALSE(std::isnan(rc.removed(i).t0) || std::isnan(rc.removed(i).t1)) << trial;
                for (int k = 0; k < 6; ++k) ASSERT_FALSE(std::isnan(view.crossing(k, x, y).t));
            }
        }
    }
}

bool sameBits(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

TEST(CutView, RowsEqualSinglePixelEvaluationBitwise)
{
    std::mt19937 rng(17);
    for (int trial = 0; trial < 80; ++trial) {
        const CutSet cuts = testing::randomCutSet(rng, 7);
        const int w = 13 + trial % 7, h = 5;
        const Camera cam =
            trial % 4 == 0 ? orthoCamera(w, h) : perspectiveCamera(w, h, testing::randomUnit(rng) * 5.0);
        const CutView view(cam, cuts);
        CutView::Row row;
        for (int y = 0; y < h; ++y) {
            view.evaluateRow(y, row);
            for (int x = 0; x < w; ++x) {
                const RayCut a = row.at(x), b = view.ray(x, y);
                ASSERT_EQ(a.groupCount(), b.groupCount());
                ASSERT_EQ(a.removedCount(), b.removedCount());
                for (int g = 0; g < a.groupCount(); ++g) {
                    ASSERT_TRUE(sameBits(a.near(g), b.near(g))) << trial << " " << x << "," << y;
                    ASSERT_TRUE(sameBits(a.far(g), b.far(g))) << trial << " " << x << "," << y;
                }
                for (int i = 0; i < a.removedCount(); ++i) {
                    ASSERT_TRUE(sameBits(a.removed(i).t0, b.removed(i).t0));
                    ASSERT_TRUE(sameBits(a.removed(i).t1, b.removed(i).t1));
                }
                ASSERT_TRUE(sameBits(a.end(), b.end()));
                // The carried ray length gives the same crossings, and a ray
                // equal to the camera's to float precision.
                ASSERT_TRUE(sameBits(a.length(), b.length()));
                for (int k = 0; k < int(cuts.planes().size()); ++k) {
                    const CutView::Crossing c = view.crossing(k, x, y),
                                            d = view.crossing(k, x, y, a.length());
                    ASSERT_TRUE(sameBits(c.t, d.t) && c.parallel == d.parallel && c.facing == d.facing);
                }
                if (!cuts.empty()) {
                    const Ray fast = view.pixelRay(x, y, a.length()), exact = view.rays().pixelRay(x, y);
                    EXPECT_LT(glm::length(fast.dir - exact.dir), 1e-6);
                    EXPECT_LT(glm::length(fast.origin - exact.origin),
                              1e-6 * (1.0 + glm::length(exact.origin)));
                }
            }
        }
    }
}

}  // namespace
}  // namespace isocut

namespace isocut {
namespace {

TEST(CutDepthBuffers, EqualSinglePixelEvaluationBitwise)
{
    std::mt19937 rng(23);
    for (int trial = 0; trial < 30; ++trial) {
        const CutSet cuts = testing::randomCutSet(rng, 6);
        const int w = 21, h = 9 + trial % 4;
        const CutView view(testing::perspectiveCamera(w, h, testing::randomUnit(rng) * 8.0), cuts);
        const CutDepthBuffers buffers(view);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const RayCut a = buffers.at(x, y), b = view.ray(x, y);
                for (int g = 0; g < a.groupCount(); ++g) {
                    ASSERT_TRUE(sameBits(a.near(g), b.near(g)));
                    ASSERT_TRUE(sameBits(a.far(g), b.far(g)));
                    ASSERT_TRUE(sameBits(buffers.near(g, x, y), b.near(g)));
                }
                ASSERT_EQ(a.removedCount(), b.removedCount());
                for (int i = 0; i < a.removedCount(); ++i) {
                    ASSERT_TRUE(sameBits(a.removed(i).t0, b.removed(i).t0));
                    ASSERT_TRUE(sameBits(a.removed(i).t1, b.removed(i).t1));
                    ASSERT_EQ(a.removed(i).groups, b.removed(i).groups);
                }
                ASSERT_TRUE(sameBits(a.length(), b.length()));
            }
    }
}

}  // namespace
}  // namespace isocut
