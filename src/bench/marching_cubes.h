// The mesh-based comparison in the paper's Table 1. The paper timed 1987's
// marching cubes; what runs here is OpenVDB's tools::volumeToMesh — a modern,
// multithreaded, adaptive-capable mesher that shares edge vertices and emits
// quads and triangles — at the same isovalue, so the column is "what a mesh
// costs today", not a rerun of Lorensen & Cline. Mesh size counts what an
// indexed mesh stores: float xyz per point, 32-bit indices per polygon.
#pragma once

#include <cstdint>

namespace isocut {

struct MeshStats {
    double seconds = 0;
    std::uint64_t points = 0, triangles = 0, quads = 0;
    std::uint64_t bytes() const { return points * 12 + triangles * 12 + quads * 16; }
    // Triangles a renderer would draw (quads split in two).
    std::uint64_t triangleCount() const { return triangles + 2 * quads; }
};

class RenderVolume;

// Meshes the volume's density at isovalue (no adaptivity), timed.
MeshStats meshIsosurface(const RenderVolume& volume, float isovalue);

}  // namespace isocut
