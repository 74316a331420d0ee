// The paper's "cast image": one ray per pixel, stopped at the first hit the
// cut keeps, shaded there. Cut planes given here are applied while casting,
// which is what extraction from the intersection buffer (cast_buffer.h) must
// reproduce exactly — and does, because both hand each pixel's hits to the
// same CutShader (cut/extract.h) built from the same options.
//
// Only the effects asked for are computed: without shading no normal is ever
// evaluated; without a texture no texture sample is taken; without caps or
// translucency the ray stops at its first kept hit (unless hit counts are
// asked for).
#pragma once

#include "camera/camera.h"
#include "cut/cut_set.h"
#include "cut/extract.h"
#include "image/float_image.h"
#include "image/rgb8_image.h"
#include "render/render_settings.h"
#include "shade/colour_map.h"
#include "shade/light.h"
#include "shade/rgb.h"
#include "traverse/traversal_counters.h"

#include <glm/mat4x4.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace isocut {

class RenderVolume;
class TreeSamples;

// A second field mapped onto the surfaces through a colour map (the paper's
// temperature on a pressure surface): sampled trilinearly at the hit's world
// point, in the texture grid's own index space.
struct TextureMap {
    const TreeSamples* samples = nullptr;
    glm::dmat4 worldToIndex{1.0};
    ColourMapId map{};
    float lo = 0, hi = 1;
};

enum class CapColour { Surface, Density };

struct CastOptions {
    HitFinder finder;
    TraversalKind traversal = TraversalKind::Auto;
    NormalMethod normals = NormalMethod::Paper;
    bool shading = true;  // false: no normals, pixels in the flat surface colour
    Lighting lighting;
    Material material;
    std::vector<SurfaceLook> looks;  // per surface; missing entries use SurfaceLook{}
    Rgb8 background{0, 0, 0};
    std::optional<TextureMap> texture;
    CutSet cuts;  // applied while casting (cast image); a buffer keeps every hit
    bool caps = false;
    CapColour capColour = CapColour::Surface;
    bool translucency = false;
    bool relight = false;   // buffers store normals; images are shaded from them
    int maxHitsPerRay = 0;  // buffers: 0 = unlimited
    bool depth = false;     // fill CastImage::depth
    bool hitCount = false;  // fill CastImage::hitCount (traces every hit)
    // Walk each ray only over the depths where transverse cubes can be, and
    // trace no ray that meets none (render/ray_bounds.h). The hits are the
    // same either way, bit for bit; false is the benchmarks' baseline.
    bool rayBounds = true;
    // The buffer cast tests each ray's spans with the linear finder in SIMD
    // lanes, all of them after the walk (RayTracer::traceAll,
    // render/visit_lanes.h; any number of surfaces, not a brick). The hits are the
    // same either way, bit for bit; false tests one span at a time as it is
    // walked (the reference and the benchmarks' baseline).
    bool spanLanes = true;
    // The cast image and buffer trace 4x4 pixels' rays as a packet through
    // the flat traversal's bits (RayTracer::tracePacket,
    // traverse/packet_sweep.h; any finder, any number of surfaces, not a
    // brick). The same image or buffer, bit for bit; false traces one ray
    // at a time. The linear finder's packets test their spans in the lanes
    // spanLanes names, so there spanLanes false turns them off too. The cast
    // image takes them only where its pixels are small against the cubes
    // (castsImageInPackets, below). With packets the `auto` traversal is the
    // flat one wherever its bits fit (RayHits::InPackets).
    bool packets = true;
};

struct CastStats {
    std::uint64_t rays = 0;
    std::uint64_t hits = 0;  // hits recorded (every hit when counting or buffering, else those shaded)
    // Work done for effects, so a test can see that an effect not asked for
    // costs nothing: normals evaluated, texture samples taken.
    std::uint64_t normals = 0;
    std::uint64_t textureLookups = 0;
    TraversalCounters traversal;
    TraversalKind traversalUsed = TraversalKind::Flat;
    double seconds = 0;
};

struct CastImage {
    Rgb8Image colour;     // y = 0 the top row
    FloatImage depth;     // depth of what each pixel shows (hit or cap), +inf for none (empty unless asked)
    FloatImage hitCount;  // hits along each ray, before cuts (empty unless asked)
    CastStats stats;
};

// Cancel and progress for long casts (the viewer's background worker): cancel
// is polled once per tile; progress gets the fraction of tiles done, called
// from the cast's threads but one call at a time, increasing.
struct CastControl {
    const std::atomic<bool>* cancel = nullptr;
    std::function<void(double)> progress;
};

// Whether o's casts of volume go in packets (CastOptions::packets and
// RayTracer::tracePacket's conditions). castBuffer's do wherever they can.
bool castsInPackets(const RenderVolume& volume, const CastOptions& o);

// How far apart, in cubes, neighbouring pixels' rays pass the middle of the
// volume's box (the larger of the two image axes' spacings).
double pixelFootprint(const RenderVolume& volume, const Camera& camera);

// castImage's packets also need pixels small against the cubes: a 4x4
// packet whose rays lie a cube apart reads a rectangle of about 5x5 cells a
// slab and computes each transverse cube for 16 rays of which few pass
// through it, while a first hit ends each ray after a cube or two. Measured
// on CThead's skin (bench_cast, interleaved, twenty-third session), packets
// against one ray at a time, linear and exact finder: at 300² (1.10 cubes a
// pixel) 1.07 and 1.13, at 450² (0.73) 0.80 and 1.02, at 600² (0.55) 0.82
// and 0.94, at 1024² (0.32) 0.75 and 0.85. A buffer's rays walk every cube,
// share more and gain at every size (300²: 0.89–0.97), so castBuffer takes
// packets whatever the footprint.
inline constexpr double kPacketFootprint = 0.8;
bool castsImageInPackets(const RenderVolume& volume, const Camera& camera, const CastOptions& o);

// Auto → Flat or Hierarchical: the volume's own choice (render/auto_traversal.h)
// for a cast that wants each ray's first hits (images) or all of them.
TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested,
                               RayHits wanted = RayHits::First);

// Cancelled through control (polled per tile, as castBuffer): an empty image (0x0).
CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& options,
                    const CastControl& control = {});

}  // namespace isocut
