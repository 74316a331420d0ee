// Clipping the mesh by a cut plane, against the geometry of the cut: only
// points on the kept side remain (within float rounding of the plane), the
// triangles that crossed the plane were split rather than dropped (points on
// the plane), and the kept area is the analytic spherical cap's.
#include "bench/datasets.h"
#include "bench/isosurface_mesh.h"
#include "bench/mesh_clip.h"
#include "render/render_volume.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace isocut {
namespace {

double area(const TriangleMesh& m)
{
    double s = 0;
    for (const auto& t : m.triangles) {
        const glm::dvec3 a(m.points[t[0]]), b(m.points[t[1]]), c(m.points[t[2]]);
        s += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return s;
}

TriangleMesh sphereMesh()
{
    const BenchDataset d = generatedDataset("sphere:res=48");  // radius 0.75 in [-1, 1]³
    return isosurfaceMesh(d.volume->density(), d.volume->surfaces()[0].threshold);
}

TEST(MeshClip, APlaneThroughASphereLeavesOnlyTheKeptSide)
{
    const TriangleMesh mesh = sphereMesh();
    CutPlane plane;
    plane.point = {0.1, -0.05, 0.2};
    plane.normal = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    const TriangleMesh kept = clipMesh(mesh, plane);
    ASSERT_GT(kept.triangles.size(), 0u);
    ASSERT_LT(kept.triangles.size(), mesh.triangles.size());

    const double eps = 1e-5;
    int onPlane = 0;
    for (const glm::vec3& p : kept.points) {
        const double d = glm::dot(glm::dvec3(p) - plane.point, plane.normal);
        EXPECT_GE(d, -eps);
        onPlane += std::abs(d) <= eps;
    }
    EXPECT_GT(onPlane, 20);  // the crossing triangles were cut along the plane
    std::vector<bool> used(kept.points.size(), false);
    for (const auto& t : kept.triangles)
        for (std::uint32_t i : t) {
            ASSERT_LT(i, kept.points.size());
            used[i] = true;
        }
    for (std::size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "point " << i << " is unused";

    // The cap kept: 2 pi r h, h = r - (signed distance of the centre, towards the dropped side).
    const double r = 0.75, c = glm::dot(-plane.point, plane.normal);  // the centre's distance, kept side +
    const double cap = 2.0 * M_PI * r * (r + c);
    EXPECT_NEAR(area(kept), cap, 0.01 * cap);
}

TEST(MeshClip, APlaneMissingTheMeshKeepsAllOrNothing)
{
    const TriangleMesh mesh = sphereMesh();
    CutPlane below;
    below.point = {0, 0, -0.9};
    below.normal = {0, 0, 1};
    EXPECT_EQ(clipMesh(mesh, below).triangles.size(), mesh.triangles.size());
    EXPECT_EQ(clipMesh(mesh, below).points.size(), mesh.points.size());
    CutPlane above;
    above.point = {0, 0, 0.9};
    above.normal = {0, 0, 1};
    EXPECT_TRUE(clipMesh(mesh, above).triangles.empty());
    EXPECT_TRUE(clipMesh(mesh, above).points.empty());
}

}  // namespace
}  // namespace isocut
