#include "shade/oct_normal.h"

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>

namespace isocut {

namespace {

constexpr float kScale = 32767.0f;

// Sign with sign(0) = +1: -z must fold onto a corner of the square, not the centre.
float signNotZero(float v)
{
    return v >= 0.0f ? 1.0f : -1.0f;
}

glm::vec2 toSquare(glm::vec3 n)
{
    const float l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    glm::vec2 p(n.x / l1, n.y / l1);
    if (n.z < 0.0f)
        p = glm::vec2((1.0f - std::abs(p.y)) * signNotZero(p.x), (1.0f - std::abs(p.x)) * signNotZero(p.y));
    return p;
}

// Templated so the encoder can compare candidates in double: float cosines
// cannot tell apart directions 1/32767 rad apart.
template <typename T> glm::vec<3, T> fromSquare(glm::vec<2, T> p)
{
    glm::vec<3, T> n(p.x, p.y, T(1) - std::abs(p.x) - std::abs(p.y));
    if (n.z < T(0)) {
        const T x = n.x;
        n.x = (T(1) - std::abs(n.y)) * (x >= T(0) ? T(1) : T(-1));
        n.y = (T(1) - std::abs(x)) * (n.y >= T(0) ? T(1) : T(-1));
    }
    return glm::normalize(n);
}

std::int32_t toSnorm(float v)
{
    return static_cast<std::int32_t>(std::clamp(v, -1.0f, 1.0f) * kScale);
}

std::uint32_t pack(std::int32_t x, std::int32_t y)
{
    return std::uint32_t(std::uint16_t(std::int16_t(x))) |
           (std::uint32_t(std::uint16_t(std::int16_t(y))) << 16);
}

glm::vec2 unpack(std::uint32_t code)
{
    const auto x = std::int16_t(std::uint16_t(code & 0xFFFFu));
    const auto y = std::int16_t(std::uint16_t(code >> 16));
    // -32768 lies just outside [-1, 1]; clamp so every code decodes.
    return glm::vec2(std::max(x / kScale, -1.0f), std::max(y / kScale, -1.0f));
}

}  // namespace

std::uint32_t encodeOctNormal(glm::vec3 n)
{
    if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z))) return pack(0, 0);
    if (std::abs(n.x) + std::abs(n.y) + std::abs(n.z) == 0.0f) return pack(0, 0);
    // Normalizing first keeps the comparison below meaningful for non-unit input.
    const glm::dvec3 unit = glm::normalize(glm::dvec3(n));
    const glm::vec2 p = toSquare(glm::vec3(unit));
    // Truncation towards zero then +1 gives the two neighbours on each axis.
    const std::int32_t x0 = toSnorm(p.x) - (p.x < 0.0f ? 1 : 0);
    const std::int32_t y0 = toSnorm(p.y) - (p.y < 0.0f ? 1 : 0);
    std::uint32_t best = pack(0, 0);
    double bestDistance2 = 1e300;
    for (int dy = 0; dy <= 1; ++dy)
        for (int dx = 0; dx <= 1; ++dx) {
            const std::int32_t x = std::clamp(x0 + dx, -32767, 32767);
            const std::int32_t y = std::clamp(y0 + dy, -32767, 32767);
            const std::uint32_t code = pack(x, y);
            const glm::dvec3 d = fromSquare(glm::dvec2(unpack(code))) - unit;
            const double distance2 = glm::dot(d, d);
            if (distance2 < bestDistance2) {
                bestDistance2 = distance2;
                best = code;
            }
        }
    return best;
}

glm::vec3 decodeOctNormal(std::uint32_t code)
{
    return fromSquare(unpack(code));
}

}  // namespace isocut
