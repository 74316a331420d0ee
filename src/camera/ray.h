// A ray: origin plus t times direction. The camera makes world rays with a unit
// direction, so t is the distance from the eye, the depth every buffer stores
// (docs/ARCHITECTURE.md, "Depth").
//
// toIndexSpace carries a world ray into a grid's index space once per ray. The
// index direction is M3x3 * dir and deliberately NOT renormalised: the map is
// affine, so the world point eye + t*dir maps to indexOrigin + t*indexDir for
// the same t. Traversal and hit finding then work in index space while every t
// they report is still the world distance. With anisotropic voxels (CThead's
// 1:1:2 spacing) this is what keeps the image undistorted and the depths
// comparable with world-space cut planes; renormalising would make t a distance
// in voxels, different along each axis.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace isocut {

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 dir{0.0, 0.0, -1.0};

    glm::dvec3 at(double t) const { return origin + t * dir; }
};

// worldToIndex: the affine world→index matrix (column vectors, GLM layout; the
// renderer builds it from the grid's transform). Only its upper 3x4 is used.
inline Ray toIndexSpace(const Ray& world, const glm::dmat4& worldToIndex)
{
    const glm::dmat3 linear(worldToIndex);
    return Ray{glm::dvec3(worldToIndex * glm::dvec4(world.origin, 1.0)), linear * world.dir};
}

}  // namespace isocut
