#include "view_properties.h"

#include "cut/cut_view.h"
#include "cut/depth_buffers.h"
#include "render/cast_image.h"
#include "render/ray_tracer.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"

#include <glm/geometric.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

namespace isocut::robustness {
namespace {

IndexRay indexRay(const RenderVolume& vol, const Ray& world)
{
    const Ray r = toIndexSpace(world, vol.worldToIndex());
    return IndexRay{{r.origin.x, r.origin.y, r.origin.z}, {r.dir.x, r.dir.y, r.dir.z}};
}

std::string hex3(const glm::dvec3& v)
{
    char buf[100];
    std::snprintf(buf, sizeof buf, "(%a, %a, %a)", v.x, v.y, v.z);
    return buf;
}

std::string pixel(int x, int y)
{
    return " at pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

}  // namespace

std::string describe(const Camera& c)
{
    std::ostringstream s;
    s << (c.projection == Projection::Perspective ? "perspective" : "orthographic") << " eye " << hex3(c.eye)
      << " target " << hex3(c.target) << " up " << hex3(c.up) << " fov " << c.fovYDegrees << " width "
      << c.viewWidth << " " << c.width << "x" << c.height;
    return s.str();
}

std::string describe(const std::vector<CutPlane>& planes)
{
    std::ostringstream s;
    for (const CutPlane& p : planes)
        s << "\n  " << (p.mode == CutMode::Keep ? "keep" : "carve") << " region " << p.region << " point "
          << hex3(p.point) << " normal " << hex3(p.normal) << " surfaces 0x" << std::hex << p.surfaces
          << std::dec;
    return s.str();
}

std::string checkCastImage(const HardField& field, const Camera& camera, ViewStats& stats)
{
    const RenderVolume vol(makeDensityGrid(field.volume), field.thresholds);
    const RayGenerator rays(camera);
    const std::string where = " (field " + field.name + ", camera " + describe(camera) + ")";
    for (const char* finderName : {"exact", "linear", "sampled:4"}) {
        for (TraversalKind kind : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
            CastOptions o;
            o.finder = HitFinder::parse(finderName);
            o.traversal = kind;
            o.depth = o.hitCount = true;
            o.shading = true;
            const CastImage img = castImage(vol, camera, o);
            std::string error;
            withFinder(o.finder, [&](auto& finder) {
                using F = std::decay_t<decltype(finder)>;
                RayTracer<F> tracer(vol, kind, finder);
                for (int y = 0; y < camera.height && error.empty(); ++y)
                    for (int x = 0; x < camera.width && error.empty(); ++x) {
                        const IndexRay r = indexRay(vol, rays.pixelRay(x, y));
                        double first = std::numeric_limits<double>::infinity();
                        std::uint32_t count = 0;
                        const TraversalCounters c = tracer.trace(r, [&](const SurfaceHit& h) {
                            if (h.kind == HitKind::Touch) return true;
                            if (count++ == 0) first = h.t;
                            return true;
                        });
                        ++stats.rays;
                        stats.hits += count;
                        const float d = img.depth.at(x, y);
                        if (c.overruns)
                            error = "overrun";
                        else if (std::isnan(d) || d == -std::numeric_limits<float>::infinity())
                            error = "depth is NaN or -inf";
                        else if (d != float(first))
                            error = "depth " + std::to_string(d) + " is not the first crossing " +
                                    std::to_string(first);
                        else if (img.hitCount.at(x, y) != float(count))
                            error = "hit count " + std::to_string(img.hitCount.at(x, y)) + " is not " +
                                    std::to_string(count);
                        if (!error.empty()) error += pixel(x, y);
                    }
            });
            if (!error.empty()) return std::string("castImage ") + finderName + ": " + error + where;
        }
    }
    return "";
}

std::string checkCut(const HardField& field, const Camera& camera, const std::vector<CutPlane>& planes,
                     ViewStats& stats)
{
    const RenderVolume vol(makeDensityGrid(field.volume), field.thresholds);
    const CutSet cuts(planes);
    const CutView view(camera, cuts);
    const CutDepthBuffers buffers(view);
    const RayGenerator& rays = view.rays();
    RayTracer<ExactFinder> tracer(vol, TraversalKind::Flat, ExactFinder{});
    const std::string where =
        "\n(field " + field.name + ", camera " + describe(camera) + ", cuts:" + describe(planes) + ")";
    const auto notNan = [](float v) { return !std::isnan(v); };
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            const RayCut rc = view.ray(x, y);
            const RayCut rb = buffers.at(x, y);
            for (int g = 0; g < rc.groupCount(); ++g) {
                if (!notNan(rc.near(g)) || !notNan(rc.far(g)))
                    return "cut near/far is NaN" + pixel(x, y) + where;
                if (std::bit_cast<std::uint32_t>(rc.near(g)) != std::bit_cast<std::uint32_t>(rb.near(g)) ||
                    std::bit_cast<std::uint32_t>(rc.far(g)) != std::bit_cast<std::uint32_t>(rb.far(g)) ||
                    buffers.near(g, x, y) != rc.near(g))
                    return "CutDepthBuffers differ from CutView::ray" + pixel(x, y) + where;
            }
            for (int i = 0; i < rc.removedCount(); ++i)
                if (!notNan(rc.removed(i).t0) || !notNan(rc.removed(i).t1))
                    return "carved interval is NaN" + pixel(x, y) + where;

            const Ray world = rays.pixelRay(x, y);
            std::string error;
            tracer.trace(indexRay(vol, world), [&](const SurfaceHit& h) {
                if (h.kind == HitKind::Touch) return true;
                ++stats.hits;
                const glm::dvec3 X = world.at(h.t);
                const double tol = 1e-5 * (1.0 + std::fabs(h.t));
                const SurfaceMask bit = SurfaceMask(1) << h.surface;
                bool clearlyKept = true, clearlyCut = false;
                std::map<int, std::pair<bool, bool>>
                    regions;  // region → (all clearly inside, all inside + tol)
                for (const CutPlane& p : cuts.planes()) {
                    if (!(p.surfaces & bit)) continue;
                    const double s = glm::dot(X - p.point, p.normal);
                    if (p.mode == CutMode::Keep) {
                        if (!(s > tol)) clearlyKept = false;
                        if (s < -tol) clearlyCut = true;
                    } else {
                        auto [it, fresh] = regions.try_emplace(p.region, true, true);
                        it->second.first = it->second.first && s < -tol;
                        it->second.second = it->second.second && s < tol;
                    }
                }
                for (const auto& [id, r] : regions) {
                    if (r.first) clearlyCut = true;
                    if (r.second) clearlyKept = false;
                }
                const bool shown = rc.visible(float(h.t), h.surface);
                (shown ? stats.shown : stats.hidden) += 1;
                if (shown && clearlyCut) error = "a hit outside the kept region is shown";
                if (!shown && clearlyKept) error = "a hit inside the kept region is hidden";
                if (!error.empty()) {
                    char buf[200];
                    std::snprintf(buf, sizeof buf, " (t = %a, surface %d, world point ", h.t, h.surface);
                    error += buf + hex3(X) + ")" + pixel(x, y) + where;
                    return false;
                }
                return true;
            });
            ++stats.rays;
            if (!error.empty()) return error;
        }
    return "";
}

}  // namespace isocut::robustness
