#include "camera/turntable.h"

#include "util/error.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace isocut;

namespace {

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-12)
{
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

Camera sideCamera()
{
    Camera c;
    c.eye = glm::dvec3(3, 1, 2);  // target (1, 1, 0), up +z
    c.target = glm::dvec3(1, 1, 0);
    c.up = glm::dvec3(0, 0, 1);
    return c;
}

}  // namespace

TEST(Turntable, FrameZeroIsTheCameraAndAQuarterTurnsCounterClockwise)
{
    const Camera c = sideCamera();
    EXPECT_EQ(turntableFrame(c, {0, 0, 1}, 0, 8), c);
    const Camera q = turntableFrame(c, {0, 0, 2}, 2, 8);  // 90 degrees about +z
    expectNear(q.eye, {1, 3, 2});                         // +x side -> +y side
    expectNear(q.target, c.target);
    expectNear(q.up, {0, 0, 1});
    const Camera h = turntableFrame(c, {0, 0, 1}, 4, 8);
    expectNear(h.eye, {-1, 1, 2});
    EXPECT_EQ(h.fovYDegrees, c.fovYDegrees);
    EXPECT_EQ(h.width, c.width);
}

TEST(Turntable, TurnsTheUpVectorWithTheEyeAndKeepsTheDistance)
{
    Camera c = sideCamera();
    c.up = glm::dvec3(0, 1, 1);
    for (int k = 0; k < 7; ++k) {
        const Camera f = turntableFrame(c, {1, 2, 3}, k, 7);
        EXPECT_NEAR(glm::distance(f.eye, f.target), glm::distance(c.eye, c.target), 1e-12);
        // The angle between the view and up stays: the whole camera turned rigidly.
        EXPECT_NEAR(glm::dot(glm::normalize(f.target - f.eye), glm::normalize(f.up)),
                    glm::dot(glm::normalize(c.target - c.eye), glm::normalize(c.up)), 1e-12);
    }
}

TEST(Turntable, AxesAndBadInput)
{
    const Camera c = sideCamera();
    expectNear(turntableAxis(c, "up"), c.up);
    expectNear(turntableAxis(c, "y"), {0, 1, 0});
    EXPECT_THROW(turntableAxis(c, "w"), Error);
    EXPECT_THROW(turntableFrame(c, {0, 0, 1}, 0, 0), Error);
    EXPECT_THROW(turntableFrame(c, {0, 0, 1}, 3, 3), Error);
    EXPECT_THROW(turntableFrame(c, {0, 0, 0}, 1, 3), Error);
}
