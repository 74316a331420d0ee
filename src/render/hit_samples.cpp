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

ShadingSetup::ShadingSetup(const RenderVolume& volume, const CastOptions& o, const CapDensity* caps)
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
        const ColourMapId map = o.texture ? o.texture->map : ColourMapId::Gray;
        if (caps) {
            style.capColour = [range = caps->range, at = caps->at, map](const glm::dvec3& p, int) {
                return colourMap(map, range, at(p));
            };
        } else {
            // The cut face coloured by the density there: one trilinear
            // lookup. The range is the volume's, found once
            // (RenderVolume::densityCapRange).
            const RenderVolume* v = &volume;
            const ValueRange range = volume.densityCapRange();
            style.capColour = [v, range, map](const glm::dvec3& p, int) {
                return colourMap(map, range, v->densityAt(p));
            };
        }
    }
}

}  // namespace isocut
