#include "render/scene_overrides.h"

#include "render/render_settings.h"
#include "scene/palette.h"
#include "util/error.h"
#include "util/limits.h"

#include <cstdio>
#include <filesystem>

namespace isocut {

std::array<int, 2> parseImageSize(const std::string& text)
{
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 1 ||
        h < 1 || w > 16384 || h > 16384)
        throw Error("--size '" + text + "': expected WxH with 1 <= W, H <= 16384, e.g. 300x300");
    return {w, h};
}

void applyOverrides(Scene& scene, const SceneOverrides& o)
{
    if (!o.volume.empty() && !o.generate.empty()) throw Error("give --volume or --generate, not both");
    if (!o.volume.empty()) {
        scene.volume = VolumeSpec{};
        scene.volume.path = std::filesystem::absolute(o.volume);
    }
    if (!o.generate.empty()) {
        scene.volume = VolumeSpec{};
        scene.volume.generate = o.generate;
    }
    if (!o.grid.empty()) scene.volume.grid = o.grid;
    if (!o.format.empty()) scene.volume.format = o.format;
    if (!o.series.empty()) scene.volume.series = o.series;
    if (o.frame) scene.volume.frame = o.frame;
    if (o.keepTilt) scene.volume.keepTilt = true;
    if (!o.thresholds.empty()) {
        checkSurfaceCount(o.thresholds.size(), "-T");
        std::vector<SurfaceSpec> surfaces;
        for (std::size_t s = 0; s < o.thresholds.size(); ++s) {
            SurfaceSpec spec = s < scene.surfaces.size() ? scene.surfaces[s] : SurfaceSpec{};
            if (s >= scene.surfaces.size()) spec.color = surfaceColour(s);
            spec.threshold = o.thresholds[s];
            surfaces.push_back(spec);
        }
        scene.surfaces = surfaces;
    }
    if (!o.finder.empty()) scene.hitFinder = parseHitFinderSpec(o.finder);
    if (!o.traversal.empty()) {
        const TraversalKind k = parseTraversal(o.traversal);
        scene.traversal = k == TraversalKind::Flat           ? Scene::Traversal::Flat
                          : k == TraversalKind::Hierarchical ? Scene::Traversal::Hdda
                                                             : Scene::Traversal::Auto;
    }
    if (!o.normals.empty())
        scene.normals = parseNormalMethod(o.normals) == NormalMethod::Paper ? Scene::Normals::Paper
                                                                            : Scene::Normals::Analytic;
    if (!o.size.empty()) {
        const auto [w, h] = parseImageSize(o.size);
        scene.camera.width = w;
        scene.camera.height = h;
    }
    if (o.noShading) scene.effects.shading = false;
}

}  // namespace isocut
