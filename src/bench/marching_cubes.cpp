#include "bench/marching_cubes.h"

#include "render/render_volume.h"

#include <openvdb/tools/VolumeToMesh.h>

#include <chrono>

namespace isocut {

MeshStats meshIsosurface(const RenderVolume& volume, float isovalue)
{
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    const auto t0 = std::chrono::steady_clock::now();
    openvdb::tools::volumeToMesh(volume.density(), points, triangles, quads, double(isovalue), 0.0, false);
    MeshStats m;
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m.points = points.size();
    m.triangles = triangles.size();
    m.quads = quads.size();
    return m;
}

}  // namespace isocut
