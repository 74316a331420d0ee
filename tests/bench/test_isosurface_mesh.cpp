// The mesh route's mesh against the surface it meshes: every point of
// volumeToMesh's mesh of a generated sphere lies on the analytic sphere, to
// within the linear interpolation along a cube edge, and every index is valid.
#include "bench/datasets.h"
#include "bench/isosurface_mesh.h"
#include "render/render_volume.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace isocut {
namespace {

TEST(IsosurfaceMesh, SpherePointsLieOnTheSphereAndQuadsAreSplit)
{
    const BenchDataset d = generatedDataset("sphere:res=48");  // radius 0.75 in [-1, 1]³
    const float T = d.volume->surfaces()[0].threshold;
    const TriangleMesh m = isosurfaceMesh(d.volume->density(), T);
    ASSERT_GT(m.triangles.size(), 1000u);
    const double voxel = 2.0 / 47.0;
    for (const glm::vec3& p : m.points) EXPECT_NEAR(glm::length(glm::dvec3(p)), 0.75 - T, 0.05 * voxel);
    for (const auto& t : m.triangles)
        for (std::uint32_t i : t) ASSERT_LT(i, m.points.size());
    // Closed, so its area is the sphere's (the chords lie a little inside).
    double area = 0;
    for (const auto& t : m.triangles) {
        const glm::dvec3 a(m.points[t[0]]), b(m.points[t[1]]), c(m.points[t[2]]);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    EXPECT_NEAR(area, 4.0 * M_PI * 0.75 * 0.75, 0.01 * 4.0 * M_PI * 0.75 * 0.75);
}

}  // namespace
}  // namespace isocut
