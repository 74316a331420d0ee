// Probe mode: rays given in index space (one per line, "ox oy oz dx dy dz"),
// every hit of every ray listed — for tests and for users who script. t is in
// index-space units of the given (unnormalised) direction.
#pragma once

#include "intersect/hit_finder.h"
#include "render/render_settings.h"
#include "traverse/ray.h"

#include <filesystem>
#include <span>
#include <vector>

namespace isocut {

class RenderVolume;

struct ProbeHit {
    std::size_t ray = 0;
    double t = 0;
    openvdb::math::Vec3d point;   // index space
    openvdb::math::Vec3d normal;  // index space, unit, outward (towards lower values)
    int surface = 0;
};

struct ProbeOptions {
    HitFinder finder;
    TraversalKind traversal = TraversalKind::Flat;
    NormalMethod normals = NormalMethod::Paper;
};

// Every hit of every ray, rays in order, hits by t. Parallel over rays.
std::vector<ProbeHit> probeRays(const RenderVolume& volume, std::span<const IndexRay> rays,
                                const ProbeOptions& options);

// Reads a ray file: blank lines and lines starting with '#' are skipped; any
// other line must hold six finite numbers with a non-zero direction. Throws
// isocut::Error naming the file and line otherwise.
std::vector<IndexRay> readRayFile(const std::filesystem::path& path);

// CSV with header "ray,t,x,y,z,nx,ny,nz,surface", written atomically.
void writeProbeCsv(const std::filesystem::path& path, const std::vector<ProbeHit>& hits);

}  // namespace isocut
