#include "viewer/cut_editing.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

using namespace isocut;

namespace {

Camera frontCamera()
{
    Camera c;  // eye (0, 0, 5) looking at the origin, up +y
    c.width = 512;
    c.height = 512;
    return c;
}

// Signed distance of x from the plane along its unit normal.
double side(const CutPlaneSpec& p, const glm::dvec3& x)
{
    return glm::dot(x - p.point, glm::normalize(p.normal));
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-9)
{
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(CutEditing, PointOnRayThroughTheImageCentreReachesTheTarget)
{
    const Camera c = frontCamera();
    expectNear(pointOnRay(c, {256, 256}, 5.0), glm::dvec3(0.0), 1e-12);
    const glm::dvec3 p = pointOnRay(c, {0, 0}, 5.0);
    EXPECT_NEAR(glm::length(p - c.eye), 5.0, 1e-12);
    EXPECT_LT(p.x, 0);  // top-left corner: left and up
    EXPECT_GT(p.y, 0);
}

TEST(CutEditing, PlaneFacingTheViewerCutsAwayTheEyeSide)
{
    const Camera c = frontCamera();
    const CutPlaneSpec p = planeFacingViewer(c, {0.2, 0.1, 0.5});
    EXPECT_EQ(p.mode, CutPlaneSpec::Mode::Keep);
    expectNear(p.point, {0.2, 0.1, 0.5});
    expectNear(glm::normalize(p.normal), {0, 0, -1});
    EXPECT_LT(side(p, c.eye), 0);             // the eye's side is removed
    EXPECT_GT(side(p, {0.0, 0.0, -1.0}), 0);  // what lies behind is kept
}

TEST(CutEditing, AxisPlaneThroughTheBoxCentreKeepsTheFarHalf)
{
    Camera c = frontCamera();
    c.eye = {-4, 1, 3};
    const WorldBox box{{0, 0, 0}, {2, 4, 6}};
    for (int axis = 0; axis < 3; ++axis) {
        const CutPlaneSpec p = axisPlane(c, box, axis);
        expectNear(p.point, {1, 2, 3});
        EXPECT_EQ(std::abs(p.normal[axis]), 1.0);
        EXPECT_EQ(std::abs(p.normal[(axis + 1) % 3]) + std::abs(p.normal[(axis + 2) % 3]), 0.0);
        EXPECT_LE(side(p, c.eye), 0) << axis;  // never keeps the eye's half
    }
    EXPECT_EQ(axisPlane(c, box, 0).normal.x, 1.0);  // eye at x = -4 looks towards +x
}

TEST(CutEditing, DragAlongTheNormalFollowsTheCursor)
{
    const Camera c = frontCamera();
    CutPlaneSpec p;
    p.point = {0.1, 0.0, 0.0};
    p.normal = {2, 0, 0};  // not unit: the drag works on the unit normal
    const RayGenerator rays(c);
    const glm::dvec2 a = *rays.project(p.point);
    const glm::dvec2 b = *rays.project(p.point + glm::dvec3(0.3, 0, 0));
    EXPECT_NEAR(dragAlongNormal(c, p, a, b), 0.3, 1e-9);
    EXPECT_NEAR(dragAlongNormal(c, p, b, a), -0.3, 1e-9);
    // Motion across the normal's image moves nothing.
    EXPECT_NEAR(dragAlongNormal(c, p, a, a + glm::dvec2(0, 40)), 0.0, 1e-12);
    const CutPlaneSpec m = moved(p, 0.3);
    expectNear(m.point, {0.4, 0, 0});
    expectNear(m.normal, p.normal);
}

TEST(CutEditing, DragOfAPlaneSeenEndOnUsesTheVerticalMotion)
{
    const Camera c = frontCamera();
    CutPlaneSpec p;
    p.point = {0, 0, 0};
    p.normal = {0, 0, -1};  // away from the viewer
    const double pixel = 2.0 * 5.0 * std::tan(glm::radians(15.0)) / 512.0;
    EXPECT_NEAR(dragAlongNormal(c, p, {100, 100}, {130, 90}), 10 * pixel, 1e-12);  // up = away
    p.normal = {0, 0, 1};
    EXPECT_NEAR(dragAlongNormal(c, p, {100, 100}, {100, 90}), -10 * pixel, 1e-12);
}

TEST(CutEditing, ArcballTurnsTheNormalLikeTheBall)
{
    const Camera c = frontCamera();
    CutPlaneSpec p;
    p.point = {0, 0, 0};  // its image is the image centre (256, 256)
    p.normal = {0, 0, 1};
    const double r = 512.0 / 3.0;
    // From the ball's centre to 30 degrees right: a turn of 30 degrees about up.
    const CutPlaneSpec q = arcballRotate(c, p, {256, 256}, {256 + r * 0.5, 256});
    expectNear(q.normal, {0.5, 0, std::sqrt(0.75)});
    expectNear(q.point, p.point);
    // Upwards turns the normal towards +y.
    const CutPlaneSpec u = arcballRotate(c, p, {256, 256}, {256, 256 - r * 0.5});
    expectNear(u.normal, {0, 0.5, std::sqrt(0.75)});
    // Any drag keeps it unit length and a drag back returns it.
    CutPlaneSpec w = p;
    w.normal = {1, 2, 3};
    const CutPlaneSpec there = arcballRotate(c, w, {200, 300}, {330, 180});
    EXPECT_NEAR(glm::length(there.normal), 1.0, 1e-12);
    expectNear(arcballRotate(c, there, {330, 180}, {200, 300}).normal, glm::normalize(w.normal), 1e-9);
    // No motion, no turn.
    expectNear(arcballRotate(c, w, {10, 10}, {10, 10}).normal, glm::normalize(w.normal), 1e-12);
}

TEST(CutEditing, CarvedCornerRemovesTheOctantFacingTheEye)
{
    Camera c = frontCamera();
    c.eye = {3, 4, 5};
    std::vector<CutPlaneSpec> cuts(1);
    cuts[0].mode = CutPlaneSpec::Mode::Carve;
    cuts[0].region = 2;
    const auto planes = carvedCorner(c, {0, 0, 0}, cuts);
    ASSERT_EQ(planes.size(), 3u);
    auto removed = [&](const std::vector<CutPlaneSpec>& ps, glm::dvec3 x) {
        for (const auto& p : ps)
            if (!(side(p, x) < 0)) return false;
        return true;
    };
    for (const auto& p : planes) {
        EXPECT_EQ(p.mode, CutPlaneSpec::Mode::Carve);
        EXPECT_EQ(p.region, 3);  // a region of its own
    }
    EXPECT_TRUE(removed(planes, {0.5, 0.5, 0.5}));
    EXPECT_FALSE(removed(planes, {-0.5, 0.5, 0.5}));
    EXPECT_FALSE(removed(planes, {0.5, 0.5, -0.5}));
    EXPECT_EQ(carvedCorner(c, {0, 0, 0}, {})[0].region, 0);

    // A wedge drops the axis least facing the eye (x here).
    c.eye = {0.1, 4, 5};
    const auto wedge = carvedWedge(c, {0, 0, 0}, {});
    ASSERT_EQ(wedge.size(), 2u);
    EXPECT_TRUE(removed(wedge, {-0.5, 0.5, 0.5}));
    EXPECT_TRUE(removed(wedge, {0.5, 0.5, 0.5}));
    EXPECT_FALSE(removed(wedge, {0.5, -0.5, 0.5}));
}

TEST(CutEditing, ToggledModeGivesACarvedPlaneItsOwnRegion)
{
    std::vector<CutPlaneSpec> cuts(2);
    cuts[1].mode = CutPlaneSpec::Mode::Carve;
    cuts[1].region = 4;
    const CutPlaneSpec carved = toggledMode(cuts[0], cuts);
    EXPECT_EQ(carved.mode, CutPlaneSpec::Mode::Carve);
    EXPECT_EQ(carved.region, 5);
    const CutPlaneSpec kept = toggledMode(carved, cuts);
    EXPECT_EQ(kept.mode, CutPlaneSpec::Mode::Keep);
    EXPECT_EQ(kept.point, cuts[0].point);
}

TEST(CutEditing, DraggedLightTurnsAboutTheCameraAxes)
{
    const Camera c = frontCamera();
    LightSpec head;  // headlight: starts along the view direction (0, 0, -1)
    expectNear(*draggedLight(c, head, 0, 0).direction, {0, 0, -1});
    expectNear(*draggedLight(c, head, 180, 0, 0.5).direction, {-1, 0, 0});  // 90 degrees about +y
    const LightSpec down = draggedLight(c, head, 0, 90, 1.0);
    EXPECT_NEAR(glm::length(*down.direction), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(down.direction->y), 1.0, 1e-12);

    LightSpec point;
    point.type = LightSpec::Type::Point;
    point.position = glm::dvec3(0, 0, 3);
    const LightSpec moved = draggedLight(c, point, 37, -21);
    EXPECT_NEAR(glm::length(*moved.position - c.target), 3.0, 1e-12);
    EXPECT_GT(glm::length(*moved.position - *point.position), 0.1);
}
