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
// Only what is asked for is computed: without caps no crossings are looked at
// (with caps, only on rays that meet a cut face), without translucency each
// pixel stops at its first kept hit or cap. The common cases run on the
// near/far rows directly: cuts that apply to every surface with plain
// colours, and those of keep planes only with caps.
#pragma once

#include "cut/cut_view.h"
#include "hitbuffer/hit_buffer.h"
#include "image/float_image.h"
#include "image/rgb8_image.h"
#include "shade/blinn_phong.h"
#include "shade/colour_map.h"
#include "shade/rgb.h"

#include <glm/vec3.hpp>

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace isocut {

class ShadeTable;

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
    // surface's colour. Called from several threads at once, inside
    // extract()'s parallel rows: it must not start parallel (TBB) work.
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

// One pixel as extract() makes it, from that pixel's hits in depth order. A
// renderer casting a cut directly hands each ray's hits to shade(), so casting
// and extracting run the same code on the same stored values and agree pixel
// for pixel. The hits are read as the buffer of `layout` would return them:
// surface and crossing only with the surfaceKind channel (else surface 0,
// Enter), and so on. It keeps references to view and style, which must
// outlive it. Immutable; share it between threads.
class CutShader {
  public:
    // Throws isocut::Error as extract() does when the style asks for what the
    // layout lacks.
    CutShader(const CutView& view, const ExtractStyle& style, HitLayout layout);

    struct Pixel {
        Rgb8 colour;
        float depth;  // of the shown hit or cap; +inf = background
    };
    Pixel shade(std::span<const HitSample> hits, int x, int y) const
    {
        return shade(hits, view_.ray(x, y), x, y);
    }
    Pixel shade(std::span<const HitSample> hits, const RayCut& cut, int x, int y) const;

    // Without caps or translucency a pixel is decided by its first kept hit,
    // so a renderer may stop tracing a ray there.
    bool stopsAtFirstKeptHit() const { return !composite_; }

    // How much of a ray a renderer casting the cut directly must trace for
    // this pixel (with caps or translucency; else stopsAtFirstKeptHit):
    //  - FirstKept: the ray has no cut face, so no cap can be drawn and, opaque,
    //    the pixel is its first kept hit;
    //  - UntilCrossed: opaque caps on a ray with a cut face: the hits up to its
    //    first kept hit (or past cut.end()) and at least one crossing of every
    //    surface, since which solids hold the eye is read from each surface's
    //    first crossing;
    //  - All: translucency.
    // Hits that are not visible() are never shown, only counted as crossings.
    enum class Trace { FirstKept, UntilCrossed, All };
    Trace traceFor(const RayCut& cut) const;

    const CutView& view() const { return view_; }
    const ExtractStyle& style() const { return style_; }

  private:
    friend void extractRows(const HitBuffer&, int, const CutView&, const ExtractStyle&, CutImage&);
    template <class Hits> Pixel shadeHits(const Hits& hits, const RayCut& cut, int x, int y) const;
    template <class Hits> Pixel firstKept(const Hits& hits, const RayCut& cut, int x, int y) const;
    template <bool kTranslucent, class Hits>
    Pixel compositeHits(const Hits& hits, const RayCut& cut, int x, int y) const;
    // The cap of `surface` on a cut face at depth t made by one of `planes`.
    Rgb8 capColour(const std::vector<int>& planes, float t, int surface, float rayLength, int x, int y) const;
    // A row of caps for one surface group, keep planes only, opaque surfaces.
    void capsRow(const HitBuffer& buffer, const CutView::Row& row, int y, int viewY, std::uint8_t* rgb,
                 float* z, const ShadeTable& shade) const;
    template <class Hits> Rgb8 colourOf(const Hits& hits, int i, int x, int y) const;
    template <class Hits> [[gnu::noinline]] Rgb8 effectColourOf(const Hits& hits, int i, int x, int y) const;

    const CutView& view_;
    const ExtractStyle& style_;
    HitLayout layout_;
    std::array<Rgb8, kMaxSurfaces> colour_{};
    std::array<float, kMaxSurfaces> opacity_{};
    bool plain_;      // colour = surface colour x stored intensity
    bool composite_;  // caps or translucency
};

// Throws isocut::Error when the buffer and the view differ in size, or the
// style asks for what the buffer lacks (caps without hit crossings, relight
// without normals or lighting, a texture without its channel, shading without
// intensities). The out overload reuses out's memory (a viewer's frame loop).
CutImage extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style);
void extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style, CutImage& out);

// Rows firstRow .. firstRow + buffer.height() - 1 of the view's image from a
// buffer that holds just those rows (a band of the distributed merge,
// distrib/brick_merge.h): out is buffer.height() rows tall, and each row is
// the whole image's row from extract(), bit for bit, since every pixel is
// decided by its own hits and ray. Throws as extract() does, and when the
// band does not lie in the view.
void extractRows(const HitBuffer& buffer, int firstRow, const CutView& view, const ExtractStyle& style,
                 CutImage& out);

}  // namespace isocut
