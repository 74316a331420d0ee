#include "bench/mesh_clip.h"

#include <glm/geometric.hpp>

namespace isocut {

TriangleMesh clipMesh(const TriangleMesh& mesh, const CutPlane& keep)
{
    const glm::dvec3 n = glm::normalize(keep.normal);
    const double offset = glm::dot(n, keep.point);
    // Signed distances in double: a vertex on the plane (distance 0) is kept,
    // as isocut keeps a hit on it.
    std::vector<double> dist(mesh.points.size());
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        dist[i] = glm::dot(n, glm::dvec3(mesh.points[i])) - offset;

    TriangleMesh out;
    constexpr std::uint32_t kUnused = ~std::uint32_t(0);
    std::vector<std::uint32_t> remap(mesh.points.size(), kUnused);
    auto keptPoint = [&](std::uint32_t i) {
        if (remap[i] == kUnused) {
            remap[i] = std::uint32_t(out.points.size());
            out.points.push_back(mesh.points[i]);
        }
        return remap[i];
    };
    auto planePoint = [&](std::uint32_t a, std::uint32_t b) {
        // a kept, b not: the point where the edge meets the plane, from a.
        const double s = dist[a] / (dist[a] - dist[b]);
        const glm::dvec3 pa(mesh.points[a]), pb(mesh.points[b]);
        out.points.push_back(glm::vec3(pa + s * (pb - pa)));
        return std::uint32_t(out.points.size() - 1);
    };

    out.triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        const bool in[3] = {dist[t[0]] >= 0.0, dist[t[1]] >= 0.0, dist[t[2]] >= 0.0};
        const int count = int(in[0]) + int(in[1]) + int(in[2]);
        if (count == 0) continue;
        if (count == 3) {
            out.triangles.push_back({keptPoint(t[0]), keptPoint(t[1]), keptPoint(t[2])});
            continue;
        }
        // Walk the triangle's edges in order, keeping its winding.
        std::uint32_t poly[4];
        int m = 0;
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = t[std::size_t(e)], b = t[std::size_t((e + 1) % 3)];
            const bool ia = in[e], ib = in[(e + 1) % 3];
            if (ia) poly[m++] = keptPoint(a);
            if (ia != ib) poly[m++] = ia ? planePoint(a, b) : planePoint(b, a);
        }
        out.triangles.push_back({poly[0], poly[1], poly[2]});
        if (m == 4) out.triangles.push_back({poly[0], poly[2], poly[3]});
    }
    return out;
}

}  // namespace isocut
