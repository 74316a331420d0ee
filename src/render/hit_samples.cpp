#include "render/hit_samples.h"

#include <algorithm>
#include <vector>

namespace isocut {

HitLayout layoutFor(const CastOptions& o, std::size_t surfaceCount)
{
    HitLayout l{0};
    // Intensity is the paper's channel; with relighting the normal replaces it.
    if (!o.relight) l.channels |= std::uint32_t(Channel::Intensity);
    if (o.relight) l.channels |= std::uint32_t(Channel::Normal);
    if (surfaceCount > 1 || o.caps) l.channels |= std::uint32_t(Channel::SurfaceKind);
    if (o.texture) l.channels |= std::uint32_t(Channel::Texture);
    return l;
}

ShadingSetup::ShadingSetup(const RenderVolume& volume, const CastOptions& o)
    : phong(o.lighting, o.material), layout(layoutFor(o, volume.surfaceCount()))
{
    style.surfaces = o.looks;
    style.background = o.background;
    style.translucency = o.translucency;
    style.caps = o.caps;
    style.lighting = &phong;
    style.relight = o.relight;
    if (o.texture) style.texture = o.texture->map;
    style.depth = o.depth;
    if (o.caps && o.capColour == CapColour::Density) {
        // The cut face coloured by the density there: one trilinear lookup.
        const TreeSamples* samples = &volume.samples();
        const glm::dmat4 toIndex = volume.worldToIndex();
        // The range is the volume's, found once (RenderVolume::densityCapRange).
        const ValueRange range = volume.densityCapRange();
        const ColourMapId map = o.texture ? o.texture->map : ColourMapId::Gray;
        style.capColour = [samples, toIndex, range, map](const glm::dvec3& p, int) {
            const glm::dvec3 q(toIndex * glm::dvec4(p, 1.0));
            return colourMap(map, range, samples->trilinear(q.x, q.y, q.z));
        };
    }
}

}  // namespace isocut
