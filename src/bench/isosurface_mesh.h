// The mesh route's mesh: the isosurface a user would extract instead of
// rendering the volume directly — OpenVDB's tools::volumeToMesh at the
// isovalue (no adaptivity), in world space through the grid's transform,
// its quads split into two triangles each (Embree is handed triangles), as an
// indexed triangle list. Unlike isocut's surfaces, which stay open where they
// leave the volume's domain, volumeToMesh closes a surface against the
// background outside the active voxels; where a solid touches the domain's
// faces (CThead's neck) the mesh has a lid there that isocut does not draw.
#pragma once

#include <glm/vec3.hpp>
#include <openvdb/openvdb.h>

#include <array>
#include <cstdint>
#include <vector>

namespace isocut {

struct TriangleMesh {
    std::vector<glm::vec3> points;                        // world space
    std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into points

    std::size_t bytes() const { return points.size() * sizeof(glm::vec3) + triangles.size() * 12; }
};

TriangleMesh isosurfaceMesh(const openvdb::FloatGrid& density, float isovalue);

}  // namespace isocut
