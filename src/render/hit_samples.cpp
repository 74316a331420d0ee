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
        const DenseSamples* samples = &volume.samples();
        const glm::dmat4 toIndex = volume.worldToIndex();
        // From the threshold to the 99th percentile of the values above it, so
        // a few bright outliers do not darken the whole face.
        const float lo = volume.surfaces().front().threshold;
        std::vector<float> above;
        const std::size_t stride = std::max<std::size_t>(1, samples->values.size() / 1000000);
        for (std::size_t i = 0; i < samples->values.size(); i += stride)
            if (samples->values[i] > lo) above.push_back(samples->values[i]);
        float hi = lo + 1;
        if (!above.empty()) {
            auto nth = above.begin() + std::ptrdiff_t(above.size() * 99 / 100);
            std::nth_element(above.begin(), nth, above.end());
            hi = std::max(hi, *nth);
        }
        const ColourMapId map = o.texture ? o.texture->map : ColourMapId::Gray;
        style.capColour = [samples, toIndex, lo, hi, map](const glm::dvec3& p, int) {
            const glm::dvec3 q(toIndex * glm::dvec4(p, 1.0));
            return colourMap(map, ValueRange{lo, hi}, samples->trilinear(q.x, q.y, q.z));
        };
    }
}

}  // namespace isocut
