#include "viewer/pick.h"

#include "render/render_volume.h"

#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <cstdio>

namespace isocut {

namespace {

std::string surfaceName(int s, const std::vector<std::string>& names)
{
    if (s >= 0 && std::size_t(s) < names.size() && !names[std::size_t(s)].empty())
        return names[std::size_t(s)];
    return "surface " + std::to_string(s);
}

}  // namespace

std::optional<glm::ivec2> bufferPixel(glm::dvec2 p, int viewWidth, int viewHeight, int bufferWidth,
                                      int bufferHeight)
{
    if (!(p.x >= 0 && p.y >= 0 && p.x < viewWidth && p.y < viewHeight) || bufferWidth <= 0 ||
        bufferHeight <= 0)
        return std::nullopt;
    const int x = std::min(bufferWidth - 1, int(p.x * bufferWidth / viewWidth));
    const int y = std::min(bufferHeight - 1, int(p.y * bufferHeight / viewHeight));
    return glm::ivec2(x, y);
}

double densityAt(const RenderVolume& volume, const glm::dvec3& index)
{
    const openvdb::FloatGrid& g = volume.density();
    return double(openvdb::tools::BoxSampler::sample(g.tree(), openvdb::Vec3R(index.x, index.y, index.z)));
}

Pick pickPixel(const HitBuffer& buffer, const CutShader& shader, const Camera& camera,
               const RenderVolume& volume, int x, int y)
{
    if (x < 0 || y < 0 || x >= buffer.width() || y >= buffer.height()) return Pick{};
    const std::size_t pixel = std::size_t(y) * std::size_t(buffer.width()) + std::size_t(x);
    std::vector<HitSample> hits;
    hits.reserve(buffer.count(pixel));
    for (HitOffset i = buffer.begin(pixel); i < buffer.end(pixel); ++i) hits.push_back(buffer.hit(i));
    return pickHits(hits, buffer.layout().has(Channel::SurfaceKind), shader, camera, volume, x, y);
}

Pick pickHits(std::span<const HitSample> hits, bool crossings, const CutShader& shader, const Camera& camera,
              const RenderVolume& volume, int x, int y)
{
    Pick p;
    if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) return p;
    p.x = x;
    p.y = y;
    const CutView& view = shader.view();
    const RayCut cut = view.ray(x, y);
    const float d = shader.shade(hits, cut, x, y).depth;
    if (!std::isfinite(d)) return p;
    p.depth = d;
    p.crossingKnown = crossings;

    // The solids around the eye, then each hit strictly before d: the state the
    // extraction draws a cap at d with (cut/extract.h). Innermost last.
    std::vector<int> stack;
    auto remove = [&](int s) { std::erase(stack, s); };
    if (crossings) {
        std::uint64_t seen = 0;
        for (const HitSample& h : hits) {
            if (h.crossing == Crossing::Touch || ((seen >> h.surface) & 1u)) continue;
            seen |= std::uint64_t(1) << h.surface;
            if (h.crossing == Crossing::Exit) stack.push_back(h.surface);
        }
        for (const HitSample& h : hits) {
            if (!(h.depth < d)) break;
            if (h.crossing == Crossing::Enter) {
                remove(h.surface);
                stack.push_back(h.surface);
            } else if (h.crossing == Crossing::Exit) {
                remove(h.surface);
            }
        }
        for (int s : stack) p.inside |= std::uint64_t(1) << s;
    }

    // A cap: the style draws caps, a plane crosses the ray exactly at d and a
    // solid the ray is in there is visible at d (a cap is drawn in front of a
    // hit at the same depth).
    bool cap = false;
    if (shader.style().caps && crossings) {
        const auto& planes = view.cuts().planes();
        for (int k = 0; k < int(planes.size()) && !cap; ++k) {
            const CutView::Crossing c = view.crossing(k, x, y, cut.length());
            if (c.parallel || c.t != d) continue;
            for (auto it = stack.rbegin(); it != stack.rend(); ++it)
                if (cut.visible(d, *it)) {
                    cap = true;
                    p.what = Pick::What::Cap;
                    p.plane = k;
                    p.surface = *it;
                    break;
                }
        }
    }
    if (!cap) {
        for (const HitSample& h : hits)
            if (h.depth == d && h.crossing != Crossing::Touch && cut.visible(d, h.surface)) {
                p.what = Pick::What::Surface;
                p.surface = h.surface;
                p.crossing = h.crossing;
                break;
            }
        if (p.what == Pick::What::Nothing) return p;
    }
    const Ray r = RayGenerator(camera).pixelRay(x, y);
    p.world = r.at(double(d));
    p.index = glm::dvec3(volume.worldToIndex() * glm::dvec4(p.world, 1.0));
    p.density = densityAt(volume, p.index);
    return p;
}

std::string describe(const Pick& p, const std::vector<std::string>& names)
{
    if (p.what == Pick::What::Nothing) return "nothing";
    char buf[512];
    std::string what;
    if (p.what == Pick::What::Surface)
        what = surfaceName(p.surface, names) + (!p.crossingKnown               ? ""
                                                : p.crossing == Crossing::Exit ? " (leaving)"
                                                                               : " (entering)");
    else
        what = "cap of " + surfaceName(p.surface, names) + " on cut " + std::to_string(p.plane);
    std::snprintf(buf, sizeof buf, "world %.6g %.6g %.6g  index %.6g %.6g %.6g  density %.6g  depth %.6g",
                  p.world.x, p.world.y, p.world.z, p.index.x, p.index.y, p.index.z, p.density,
                  double(p.depth));
    return what + "  " + buf;
}

}  // namespace isocut
