#include "camera/camera.h"
#include "camera/ray.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

using namespace isocut;

namespace {

Camera perspective(int w, int h)
{
    Camera c;
    c.eye = {1.0, 2.0, 10.0};
    c.target = {1.0, 2.0, 0.0};
    c.up = {0.0, 1.0, 0.0};
    c.fovYDegrees = 40.0;
    c.width = w;
    c.height = h;
    return c;
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol)
{
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(Camera, CentrePixelRayPointsAtTarget)
{
    // An odd size has a pixel whose centre is the image centre.
    Camera c = perspective(101, 61);
    c.eye = {3.0, -4.0, 7.0};
    c.target = {-2.0, 5.0, 1.0};
    const RayGenerator gen(c);
    const Ray r = gen.pixelRay(50, 30);
    expectNear(r.origin, c.eye, 1e-12);
    expectNear(r.dir, glm::normalize(c.target - c.eye), 1e-12);
    // The target is at depth = its distance from the eye.
    expectNear(r.at(c.distance()), c.target, 1e-9);
}

TEST(Camera, DirectionsAreUnitLength)
{
    Camera c = perspective(64, 48);
    const RayGenerator gen(c);
    for (int y = 0; y < 48; y += 7)
        for (int x = 0; x < 64; x += 5) EXPECT_NEAR(glm::length(gen.pixelRay(x, y).dir), 1.0, 1e-12);
    c.projection = Projection::Orthographic;
    const RayGenerator ortho(c);
    EXPECT_NEAR(glm::length(ortho.pixelRay(3, 9).dir), 1.0, 1e-12);
}

TEST(Camera, ImageEdgesAreAtHalfFieldOfView)
{
    const Camera c = perspective(200, 100);
    const RayGenerator gen(c);
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    const double halfY = glm::radians(c.fovYDegrees) / 2;
    const double halfX = std::atan(std::tan(halfY) * c.aspect());
    // Top and bottom edge midpoints: ±fov/2 vertically.
    EXPECT_NEAR(angleBetween(gen.imageRay(100, 0).dir, f), halfY, 1e-12);
    EXPECT_NEAR(angleBetween(gen.imageRay(100, 100).dir, f), halfY, 1e-12);
    EXPECT_GT(gen.imageRay(100, 0).dir.y, 0.0);
    EXPECT_LT(gen.imageRay(100, 100).dir.y, 0.0);
    // Left and right edges: the horizontal half angle follows from the aspect.
    EXPECT_NEAR(angleBetween(gen.imageRay(0, 50).dir, f), halfX, 1e-12);
    EXPECT_NEAR(angleBetween(gen.imageRay(200, 50).dir, f), halfX, 1e-12);

    // The corner pixel's centre sits half a pixel inside both edges.
    const Ray corner = gen.pixelRay(0, 0);
    const glm::dvec3 d = corner.dir / glm::dot(corner.dir, f);  // on the plane at depth 1
    EXPECT_NEAR(d.y, std::tan(halfY) * (1.0 - 1.0 / 100), 1e-12);
    EXPECT_NEAR(-d.x, std::tan(halfX) * (1.0 - 1.0 / 200), 1e-12);
}

TEST(Camera, RowZeroIsTheTop)
{
    const Camera c = perspective(32, 32);
    const RayGenerator gen(c);
    // up is +y: the top row looks upwards, the bottom row downwards.
    EXPECT_GT(gen.pixelRay(16, 0).dir.y, 0.0);
    EXPECT_LT(gen.pixelRay(16, 31).dir.y, 0.0);
    // Column 0 is on the left: right = forward x up = +x here.
    EXPECT_LT(gen.pixelRay(0, 16).dir.x, 0.0);
    EXPECT_GT(gen.pixelRay(31, 16).dir.x, 0.0);
}

TEST(Camera, OrthographicRaysAreParallelAndStartOnTheImagePlane)
{
    Camera c = perspective(40, 20);
    c.projection = Projection::Orthographic;
    c.viewWidth = 8.0;
    const RayGenerator gen(c);
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    const Ray a = gen.pixelRay(0, 0), b = gen.pixelRay(39, 19);
    expectNear(a.dir, f, 1e-15);
    expectNear(b.dir, f, 1e-15);
    EXPECT_NEAR(glm::dot(a.origin - c.eye, f), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(b.origin - c.eye, f), 0.0, 1e-12);
    // The image edges span view width x (view width / aspect).
    expectNear(gen.imageRay(0, 0).origin, c.eye + glm::dvec3(-4.0, 2.0, 0.0), 1e-12);
    expectNear(gen.imageRay(40, 20).origin, c.eye + glm::dvec3(4.0, -2.0, 0.0), 1e-12);
    // Adjacent pixel centres are one pixel (8/40 world units) apart.
    EXPECT_NEAR(glm::length(gen.pixelRay(1, 0).origin - a.origin), 0.2, 1e-12);
}

TEST(Camera, ProjectInvertsImageRay)
{
    for (const Projection p : {Projection::Perspective, Projection::Orthographic}) {
        Camera c = perspective(90, 70);
        c.projection = p;
        c.eye = {5.0, 1.0, -3.0};
        c.up = {0.2, 1.0, 0.1};
        const RayGenerator gen(c);
        for (const glm::dvec2 px : {glm::dvec2(0.5, 0.5), glm::dvec2(80.25, 13.5), glm::dvec2(45, 35)}) {
            const auto back = gen.project(gen.imageRay(px.x, px.y).at(7.5));
            ASSERT_TRUE(back.has_value());
            EXPECT_NEAR(back->x, px.x, 1e-9);
            EXPECT_NEAR(back->y, px.y, 1e-9);
        }
        // Behind the eye does not project.
        EXPECT_FALSE(gen.project(c.eye - 3.0 * (c.target - c.eye)).has_value());
    }
}

TEST(Camera, IndexSpaceRayKeepsWorldDistance)
{
    // CThead-like anisotropic voxels: spacing (1, 1, 2), offset origin.
    const glm::dmat4 indexToWorld =
        glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-10.0, 4.0, 2.5)), glm::dvec3(1.0, 1.0, 2.0));
    const glm::dmat4 worldToIndex = glm::inverse(indexToWorld);

    Camera c = perspective(33, 17);
    c.eye = {120.0, -300.0, 100.0};
    c.target = {128.0, 128.0, 112.0};
    c.up = {0.0, 0.0, -1.0};
    const RayGenerator gen(c);
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{16, 8}, std::pair{32, 3}}) {
        const Ray world = gen.pixelRay(x, y);
        const Ray index = toIndexSpace(world, worldToIndex);
        for (const double t : {0.0, 1.0, 37.5, 512.25}) {
            const glm::dvec3 viaWorld(worldToIndex * glm::dvec4(world.at(t), 1.0));
            expectNear(index.at(t), viaWorld, 1e-9);
        }
        // Not renormalised: z steps are half as long in index units.
        EXPECT_NEAR(index.dir.z, world.dir.z / 2.0, 1e-15);
        EXPECT_NE(glm::length(index.dir), 1.0);
    }
}

TEST(Camera, RejectsCamerasThatCannotMakeRays)
{
    Camera c = perspective(10, 10);
    c.target = c.eye;
    EXPECT_THROW(RayGenerator{c}, Error);
    c = perspective(10, 10);
    c.up = c.target - c.eye;
    EXPECT_THROW(RayGenerator{c}, Error);
    c = perspective(10, 10);
    c.fovYDegrees = 180.0;
    EXPECT_THROW(RayGenerator{c}, Error);
    c = perspective(0, 10);
    EXPECT_THROW(RayGenerator{c}, Error);
    c = perspective(10, 10);
    c.projection = Projection::Orthographic;
    c.viewWidth = 0.0;
    EXPECT_THROW(RayGenerator{c}, Error);
    try {
        c = perspective(10, 10);
        c.up = {0, 0, 0};
        RayGenerator{c};
        FAIL() << "zero up accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("up"), std::string::npos) << e.what();
    }
}
