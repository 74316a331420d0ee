// Extraction: an image of a cut made from the intersection buffer alone, by
// comparisons (paper §4), with what the paper suggests and goes no further:
//
//  - First valid hit: each pixel shows its first hit that the cut keeps
//    (cut/ray_cut.h), as shadePixel(surface colour, I) (shade/pixel.h), or the
//    background.
//  - Translucency: front-to-back compositing (cut/composite.h) over the kept
//    hits with each surface's opacity, stopping once the ray is opaque.
//  - Caps: where a cut face (a near plane, or the far face of a carved region)
//    lies inside a solid, the face is drawn there: coloured by the surface, or
//    by capColour (e.g. the density, one trilinear lookup at the point), and
//    shaded with the plane's normal. Inside means the surface's last crossing
//    before the face was an Enter (hit crossings, hitbuffer/hit_layout.h); with
//    no crossing before it, that its next crossing is an Exit (the eye is
//    inside). Touches are skipped. A cap at the same depth as a hit is drawn
//    in front of it, judged by the crossings strictly before that depth.
//  - Relighting: with stored normals, I is recomputed with the given lights,
//    so moving a light re-shades from the buffer.
//  - Texture: with a texture channel, the colour map of the stored coordinate
//    replaces the surface colour.
//
// Only what is asked for is computed: without caps no crossings are looked at,
// without translucency each pixel stops at its first kept hit. The common case
// (cuts that apply to every surface, no carving) runs on the near/far rows
// directly.
#pragma once

#include "cut/cut_view.h"
#include "hitbuffer/hit_buffer.h"
#include "image/float_image.h"
#include "image/rgb8_image.h"
#include "shade/blinn_phong.h"
#include "shade/colour_map.h"
#include "shade/rgb.h"

#include <glm/vec3.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace isocut {

struct SurfaceLook {
    Rgb colour{0.9f, 0.85f, 0.75f};
    float opacity = 1.0f;  // used with translucency only
};

struct ExtractStyle {
    std::vector<SurfaceLook> surfaces{SurfaceLook{}};  // by surface id; ids beyond read as SurfaceLook{}
    Rgb8 background{0, 0, 0};
    bool translucency = false;
    bool caps = false;
    // The cap colour at a world point of a surface's solid; empty = the
    // surface's colour. Called from several threads at once.
    std::function<Rgb(const glm::dvec3& point, int surface)> capColour;
    // Shades caps (with the plane's normal) and, with relight, every hit.
    const BlinnPhong* lighting = nullptr;
    bool relight = false;                // needs the buffer's normal channel
    std::optional<ColourMapId> texture;  // needs the buffer's texture channel
    bool depth = false;                  // also fill the depth image (Z; +inf = background)
};

struct CutImage {
    Rgb8Image colour;
    FloatImage depth;  // empty unless ExtractStyle::depth
};

// Throws isocut::Error when the buffer and the view differ in size, or the
// style asks for what the buffer lacks (caps without hit crossings, relight
// without normals or lighting, a texture without its channel, shading without
// intensities). The out overload reuses out's memory (a viewer's frame loop).
CutImage extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style);
void extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style, CutImage& out);

}  // namespace isocut
