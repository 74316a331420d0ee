#include "bench/cast_timing.h"

#include "render/render_volume.h"

namespace isocut {

CastOptions paperCast(const std::string& finder, TraversalKind t)
{
    CastOptions o;
    o.finder = HitFinder::parse(finder);
    o.traversal = t;
    o.normals = NormalMethod::Paper;
    o.shading = true;
    return o;
}

std::function<void()> caster(const RenderVolume& volume, const Camera& camera, CastOptions options,
                             CastStats* last)
{
    return [&volume, camera, options = std::move(options), last] {
        CastImage img = castImage(volume, camera, options);
        if (last) *last = img.stats;
    };
}

}  // namespace isocut
