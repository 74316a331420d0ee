// From a hit to its intensity byte and its colour: the one path that cast
// images and the intersection buffer share, so both give the same pixels.
// Internal to render/ (.cpp files only).
#pragma once

#include "camera/ray.h"
#include "intersect/normals.h"
#include "render/cast_image.h"
#include "render/dense_samples.h"
#include "render/hit_normal.h"
#include "render/render_volume.h"
#include "shade/pixel.h"

#include <glm/geometric.hpp>

namespace isocut {

// The outward unit world normal at a hit (the gradient points inward).
inline glm::vec3 worldNormal(const RenderVolume& volume, NormalMethod method, const SurfaceHit& hit,
                             const glm::dvec3& worldDir)
{
    const openvdb::math::Vec3d g = indexGradient(volume.samples(), method, hit);
    const glm::dvec3 gw = volume.gradientToWorld() * glm::dvec3(g.x(), g.y(), g.z());
    const double len = glm::length(gw);
    if (!(len > 1e-300) || !std::isfinite(len)) return glm::vec3(-worldDir);
    return glm::vec3(-gw / len);
}

inline glm::dvec3 worldPoint(const RenderVolume& volume, const SurfaceHit& hit)
{
    const openvdb::math::Vec3d p = hit.indexPoint();
    return glm::dvec3(volume.indexToWorld() * glm::dvec4(p.x(), p.y(), p.z(), 1.0));
}

inline std::uint8_t hitIntensity(const BlinnPhong& shader, const glm::dvec3& worldPos, const glm::vec3& n,
                                 const glm::dvec3& worldDir)
{
    return quantizeIntensity(shader.intensity(glm::vec3(worldPos), n, glm::vec3(-worldDir)));
}

inline Rgb hitColour(const CastOptions& o, const SurfaceHit& hit, const glm::dvec3& worldPos)
{
    if (o.texture && o.texture->samples) {
        const glm::dvec3 q(o.texture->worldToIndex * glm::dvec4(worldPos, 1.0));
        const float v = o.texture->samples->trilinear(q.x, q.y, q.z);
        return colourMap(o.texture->map, ValueRange{o.texture->lo, o.texture->hi}, v);
    }
    return std::size_t(hit.surface) < o.looks.size() ? o.looks[std::size_t(hit.surface)].colour
                                                     : SurfaceLook{}.colour;
}

}  // namespace isocut
