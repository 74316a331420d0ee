// The paper's "cast buffer" (§4): one ray per pixel traced to the end of the
// volume, every hit kept in the intersection buffer with the channels the
// effects need (hitbuffer/hit_layout.h). After that, any cut is an image made
// by comparisons alone (extractImage), with no retracing until the camera
// moves; and extracting a cut equals casting that cut directly (castImage)
// pixel for pixel, because both go through the same CutShader.
#pragma once

#include "hitbuffer/hit_buffer.h"
#include "render/cast_image.h"
#include "shade/colour_map.h"

#include <glm/vec3.hpp>

#include <atomic>
#include <functional>
#include <memory>

namespace isocut {

struct BufferStats {
    CastStats cast;
    std::uint64_t droppedHits = 0;  // beyond maxHitsPerRay
};

// Every hit of every pixel's ray. options.cuts are ignored (the buffer is
// uncut); the layout follows options (relight → normals, several surfaces or
// caps → surface and crossing, texture → texture coordinate). Returns an
// empty buffer (0x0) when cancelled.
HitBuffer castBuffer(const RenderVolume& volume, const Camera& camera, const CastOptions& options,
                     BufferStats* stats = nullptr, const CastControl& control = {});

// Pixel (x, y)'s hits exactly as castBuffer's buffer holds them (read back
// through HitBuffer::hit: the layout's channels, the per-ray cap, depth
// order), from one ray: what the viewer picks from while its buffer is not
// cast yet. Microseconds.
std::vector<HitSample> castPixel(const RenderVolume& volume, const Camera& camera, const CastOptions& options,
                                 int x, int y);

struct ShadingSetup;

// Where density-coloured caps take the density at a cap's world point and
// the range they map it over, instead of the volume (its samples and
// RenderVolume::densityCapRange). Under mpirun a brick holds neither the
// whole range nor the voxels around every cap point of its rows: the ranks
// find both together (mpi/density_caps.h). `at` is called from extraction's
// threads at once, so it must be thread-safe and start no parallel work.
struct CapDensity {
    ValueRange range;
    std::function<float(const glm::dvec3& world)> at;
};

// Everything an extraction needs besides the buffer, the camera and the cuts:
// the prepared lights and the style (looks, effects, the density caps' colour
// map). A caller extracting many cuts with the same settings (a dragged cut,
// the cut sets of one scene) builds it once per change of settings, not per
// image. It refers to the volume, which must outlive it; immutable, shareable.
class ExtractSettings {
  public:
    ExtractSettings(const RenderVolume& volume, const CastOptions& options);
    // Density-coloured caps (options.caps, CapColour::Density) read through
    // caps; anything else as above.
    ExtractSettings(const RenderVolume& volume, const CastOptions& options, CapDensity caps);
    const ExtractStyle& style() const;
    HitLayout layout() const;  // the channels a buffer cast with these options has

  private:
    std::shared_ptr<const ShadingSetup> setup_;
};

// The image of cut set `cuts` from a buffer cast with `camera` and `options`
// (looks, background, lights for relighting and caps, effects), by depth
// comparisons only.
CutImage extractImage(const RenderVolume& volume, const HitBuffer& buffer, const Camera& camera,
                      const CutSet& cuts, const CastOptions& options);
// The same into out, reusing its memory (a frame loop: no allocation once the
// size is right).
void extractImage(const RenderVolume& volume, const HitBuffer& buffer, const Camera& camera,
                  const CutSet& cuts, const CastOptions& options, CutImage& out);
// The same with settings built beforehand.
void extractImage(const HitBuffer& buffer, const Camera& camera, const CutSet& cuts,
                  const ExtractSettings& settings, CutImage& out);
// Rows firstRow .. firstRow + band.height() - 1 of that image from a buffer of
// just those rows (a rank's band under mpirun; cut/extract.h extractRows).
void extractImageRows(const HitBuffer& band, int firstRow, const Camera& camera, const CutSet& cuts,
                      const ExtractSettings& settings, CutImage& out);

}  // namespace isocut
