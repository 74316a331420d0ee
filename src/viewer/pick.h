// "What is here?": what one pixel of the viewer shows, read back from the
// intersection buffer the image was extracted from, with no ray traced. The
// pixel's hits go through the same CutShader the extraction uses, so the pick
// names exactly what is drawn there: a surface's hit (its id, entering or
// leaving the solid) or a cap (the cut plane whose face it is and the solid it
// caps, the innermost one the ray is in there, as the extraction colours it).
// Its world point is the pixel's camera ray at the shown depth; the index point
// is that through the volume's world->index transform, and the density there
// is trilinear in the density grid (OpenVDB's BoxSampler; outside the domain
// it reads the grid's background value). A pick costs the pixel's hits
// and a few planes, microseconds, so the viewer picks on every mouse move.
#pragma once

#include "camera/camera.h"
#include "cut/extract.h"
#include "hitbuffer/hit_buffer.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace isocut {

class RenderVolume;

struct Pick {
    enum class What { Nothing, Surface, Cap };
    What what = What::Nothing;
    int x = -1, y = -1;                                    // the buffer pixel
    float depth = std::numeric_limits<float>::infinity();  // as stored (Surface) or as cut (Cap)
    int surface = -1;                     // Surface: the hit's surface; Cap: the solid the cap shows
    Crossing crossing = Crossing::Enter;  // Surface: into or out of its solid, when known:
    bool crossingKnown = false;           // the buffer keeps crossings (several surfaces or caps)
    int plane = -1;                       // Cap: the plane's index in the cut set
    std::uint64_t inside = 0;             // bit s: the point lies in surface s's solid (needs crossings)
    glm::dvec3 world{0.0}, index{0.0};
    double density = 0.0;
};

// The pick at buffer pixel (x, y) of buffer, cast with camera, as shader (over a
// CutView of that camera and the shown cut set) draws it. (x, y) outside the
// buffer picks Nothing.
Pick pickPixel(const HitBuffer& buffer, const CutShader& shader, const Camera& camera,
               const RenderVolume& volume, int x, int y);

// The same from pixel (x, y)'s hits given directly, as the buffer would hold
// them (render/cast_buffer.h castPixel: while the viewer shows an image pass,
// whose buffer is not cast yet); crossings: the hits carry surface and crossing.
Pick pickHits(std::span<const HitSample> hits, bool crossings, const CutShader& shader, const Camera& camera,
              const RenderVolume& volume, int x, int y);

// The buffer pixel under continuous image position p (pixels of the view's
// image, (0, 0) its top-left corner) when the buffer covers that image at its
// own size (a preview's buffer is smaller); nothing outside the image.
std::optional<glm::ivec2> bufferPixel(glm::dvec2 p, int viewWidth, int viewHeight, int bufferWidth,
                                      int bufferHeight);

// Trilinear density at an index-space point (the reference a pick's density
// is, exposed for the slice and the measurements).
double densityAt(const RenderVolume& volume, const glm::dvec3& index);

// One line for the panel, a script log and the tests: what, where, how dense,
// how deep, with surface names where given (else "surface N").
std::string describe(const Pick& pick, const std::vector<std::string>& surfaceNames);

}  // namespace isocut
