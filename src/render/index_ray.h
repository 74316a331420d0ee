// The one boundary between the camera's GLM rays and the traversal's OpenVDB
// vocabulary: a world ray carried into the grid's index space (direction not
// renormalised, so t stays the world distance; camera/ray.h says why).
#pragma once

#include "camera/ray.h"
#include "traverse/ray.h"

namespace isocut {

inline IndexRay indexRay(const Ray& world, const glm::dmat4& worldToIndex)
{
    const Ray index = toIndexSpace(world, worldToIndex);
    return {{index.origin.x, index.origin.y, index.origin.z}, {index.dir.x, index.dir.y, index.dir.z}};
}

}  // namespace isocut
