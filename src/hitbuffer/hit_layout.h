// Which channels an intersection buffer stores per hit, and what one hit costs.
//
// Depth (float, the distance t along the unit world ray) is always stored;
// everything else only when the scene needs it, so the paper's buffer (one
// surface, shaded intensity) costs 5 bytes per hit:
//
//   channel      type      bytes  present when
//   depth        float       4    always
//   intensity    uint8       1    shading without relighting (the paper's I)
//   normal       uint32      4    relighting: octahedral 2x16; I is then
//                                 recomputed from it, so intensity is dropped
//   surfaceKind  uint8       1    several surfaces, or caps: surface id in the
//                                 low 6 bits, the crossing (enter/exit/touch)
//                                 in the top 2 (cap parity needs the crossing)
//   texture      uint16      2    a texture is mapped: the colour-map
//                                 coordinate in [0, 1], normalised
//
// The texture is a uint16 rather than a float because it only ever indexes a
// 256-entry colour table (shade/colour_map.h): 65536 levels are 256 times finer
// than any difference the 8-bit output can show, at half the bytes.
//
// Bytes per hit count the channels only; the per-pixel offsets (4 bytes per
// pixel) are reported in HitBuffer::size().
#pragma once

#include "util/limits.h"

#include <cstdint>

namespace isocut {

enum class Channel : std::uint32_t {
    Intensity = 1u << 0,
    Normal = 1u << 1,
    SurfaceKind = 1u << 2,
    Texture = 1u << 3,
};

inline constexpr std::uint32_t kAllChannels = 0xFu;

// How the ray crosses the surface at a hit. Values equal intersect/hit.h's
// HitKind (Enter 0, Exit 1, Touch 2), so static_cast converts; a Touch does not
// change side and is skipped by cap parity.
enum class Crossing : std::uint8_t { Enter = 0, Exit = 1, Touch = 2 };

// Surface ids fit the low 6 bits of the surfaceKind byte (kMaxSurfaces, util/limits.h).
static_assert(kMaxSurfaces == 64, "surface ids are packed into 6 bits");
inline constexpr unsigned kSurfaceBits = unsigned(kMaxSurfaces) - 1;

inline constexpr std::uint8_t packSurfaceKind(int surface, Crossing crossing)
{
    return static_cast<std::uint8_t>((unsigned(surface) & kSurfaceBits) | (unsigned(crossing) << 6));
}
inline constexpr int surfaceOf(std::uint8_t surfaceKind)
{
    return int(surfaceKind & kSurfaceBits);
}
inline constexpr Crossing crossingOf(std::uint8_t surfaceKind)
{
    return Crossing(surfaceKind >> 6);
}

// The texture channel's [0, 1] coordinate as 16 bits, rounding to nearest
// (NaN and below 0 give 0). A direct cast must colour from the quantised value
// too, or extraction and casting would differ in the last bit of a colour.
inline std::uint16_t quantizeUnit16(float t)
{
    if (!(t > 0.0f)) return 0;
    if (t >= 1.0f) return 65535;
    return static_cast<std::uint16_t>(t * 65535.0f + 0.5f);
}
inline float dequantizeUnit16(std::uint16_t q)
{
    return q / 65535.0f;
}

struct HitLayout {
    std::uint32_t channels = std::uint32_t(Channel::Intensity);

    bool has(Channel c) const { return (channels & std::uint32_t(c)) != 0; }

    int bytesPerHit() const
    {
        return 4 + (has(Channel::Intensity) ? 1 : 0) + (has(Channel::Normal) ? 4 : 0) +
               (has(Channel::SurfaceKind) ? 1 : 0) + (has(Channel::Texture) ? 2 : 0);
    }

    // The channels a scene needs: intensity when shading without relighting,
    // normals when relighting, surface id + crossing for several surfaces or
    // caps, the texture coordinate when a texture is mapped.
    static HitLayout forScene(int surfaceCount, bool shading, bool relight, bool caps, bool texture)
    {
        HitLayout l{0};
        if (shading && !relight) l.channels |= std::uint32_t(Channel::Intensity);
        if (relight) l.channels |= std::uint32_t(Channel::Normal);
        if (surfaceCount > 1 || caps) l.channels |= std::uint32_t(Channel::SurfaceKind);
        if (texture) l.channels |= std::uint32_t(Channel::Texture);
        return l;
    }

    bool operator==(const HitLayout&) const = default;
};

// One hit as the renderer hands it over; the builder keeps only the layout's
// channels. Depth is stored as a float: visibility decisions (cut/ray_cut.h)
// are made on this stored value, by the cast and the extraction alike.
struct HitSample {
    float depth = 0.0f;
    std::uint8_t intensity = 0;
    std::uint32_t normal = 0;  // octahedral 2x16
    int surface = 0;
    Crossing crossing = Crossing::Enter;
    std::uint16_t texture = 0;

    bool operator==(const HitSample&) const = default;
};

}  // namespace isocut
