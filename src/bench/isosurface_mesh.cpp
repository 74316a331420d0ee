#include "bench/isosurface_mesh.h"

#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isocut {

TriangleMesh isosurfaceMesh(const openvdb::FloatGrid& density, float isovalue)
{
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(density, points, triangles, quads, double(isovalue), 0.0, false);

    TriangleMesh m;
    m.points.resize(points.size());
    m.triangles.resize(triangles.size() + 2 * quads.size());
    // The copies run in parallel like volumeToMesh itself: a user's mesher
    // would hand its buffers over at this speed or better.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            m.points[i] = glm::vec3(points[i].x(), points[i].y(), points[i].z());
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            m.triangles[i] = {triangles[i].x(), triangles[i].y(), triangles[i].z()};
    });
    const std::size_t base = triangles.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, quads.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const openvdb::Vec4I& q = quads[i];
            m.triangles[base + 2 * i] = {q[0], q[1], q[2]};
            m.triangles[base + 2 * i + 1] = {q[0], q[2], q[3]};
        }
    });
    return m;
}

}  // namespace isocut
