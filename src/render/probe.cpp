#include "render/probe.h"

#include "intersect/normals.h"
#include "render/cast_image.h"
#include "render/hit_normal.h"
#include "render/ray_loop.h"
#include "util/atomic_file.h"
#include "util/error.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace isocut {

std::vector<ProbeHit> probeRays(const RenderVolume& volume, std::span<const IndexRay> rays,
                                const ProbeOptions& options)
{
    // Auto as every caster resolves it: a probe wants every hit.
    const TraversalKind kind = resolveTraversal(volume, options.traversal, RayHits::All);
    std::vector<std::vector<ProbeHit>> perRay(rays.size());
    CastStats stats;
    runRayLoop(
        volume, kind, options.finder, ListedRays(rays), {}, stats,
        [&](auto& tracer, CastTally& tally, auto&& tileRays) {
            tileRays([&](const LoopRay& r) {
                const std::size_t i = std::size_t(r.x);
                tally.counters += tracer.traceAll(r.index, r.depths, [&](const SurfaceHit& h) {
                    const openvdb::math::Vec3d g = indexGradient(tracer.samples(), options.normals, h);
                    perRay[i].push_back({i, h.t, h.indexPoint(), surfaceNormal(g, r.index.dir), h.surface});
                    ++tally.hits;
                    return true;
                });
            });
        });
    std::vector<ProbeHit> out;
    for (auto& v : perRay) out.insert(out.end(), v.begin(), v.end());
    return out;
}

std::vector<IndexRay> readRayFile(const std::filesystem::path& path)
{
    std::ifstream in(path);
    if (!in) throw Error("'" + path.string() + "': cannot open ray file");
    std::vector<IndexRay> rays;
    std::string line;
    for (int lineNo = 1; std::getline(in, line); ++lineNo) {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream ls(line);
        double v[6];
        int n = 0;
        while (n < 6 && ls >> v[n]) ++n;
        std::string extra;
        if (n != 6 || (ls >> extra))
            throw Error(path.string() + ":" + std::to_string(lineNo) +
                        ": expected six numbers 'ox oy oz dx dy dz', got '" + line + "'");
        for (double x : v)
            if (!std::isfinite(x))
                throw Error(path.string() + ":" + std::to_string(lineNo) + ": non-finite number in '" + line +
                            "'");
        if (v[3] == 0 && v[4] == 0 && v[5] == 0)
            throw Error(path.string() + ":" + std::to_string(lineNo) + ": the direction is zero");
        rays.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}});
    }
    return rays;
}

void writeProbeCsv(const std::filesystem::path& path, const std::vector<ProbeHit>& hits)
{
    writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "w");
        if (!f) throw Error("cannot write '" + path.string() + "'");
        std::fprintf(f, "ray,t,x,y,z,nx,ny,nz,surface\n");
        for (const ProbeHit& h : hits)
            std::fprintf(f, "%zu,%.17g,%.17g,%.17g,%.17g,%.9g,%.9g,%.9g,%d\n", h.ray, h.t, h.point.x(),
                         h.point.y(), h.point.z(), h.normal.x(), h.normal.y(), h.normal.z(), h.surface);
        if (std::fclose(f) != 0) throw Error("cannot write '" + path.string() + "'");
    });
}

}  // namespace isocut
