// A unit normal in 32 bits: the octahedral encoding (Meyer et al. 2010; Cigolle
// et al., "A Survey of Efficient Representations for Independent Unit Vectors",
// JCGT 2014). The sphere is projected onto the octahedron |x|+|y|+|z| = 1, the
// lower half folded over the upper, and the square's two coordinates stored as
// 16-bit signed normalized integers (x in the low half, y in the high half).
// This is how the intersection buffer keeps a hit's normal for relighting
// without a cast (effects.relight).
//
// Encoding picks, of the four neighbouring code points, the one whose decoded
// vector is closest (Cigolle's "precise" variant), so the angular error is at
// most kOctNormalMaxErrorDegrees. ±x, ±y, ±z round-trip exactly. Zero or
// non-finite input encodes +z, so every input decodes to some unit vector, and
// every 32-bit code decodes to a unit vector.
#pragma once

#include <glm/vec3.hpp>

#include <cstdint>

namespace isocut {

// Bound on the angle between n and decodeOctNormal(encodeOctNormal(n)) for unit
// n, with margin over the maximum measured over 10^6 random vectors (0.0025°,
// tests/shade prints it); simple rounding instead of the best neighbour measures
// about twice that.
inline constexpr double kOctNormalMaxErrorDegrees = 0.004;

std::uint32_t encodeOctNormal(glm::vec3 n);
glm::vec3 decodeOctNormal(std::uint32_t code);

}  // namespace isocut
