// Rays that break naive traversals and slab tests, drawn to favour the hard
// cases: axis-parallel with ±0 components, components of 1e-30, 1e-12 and
// denormals, origins exactly on cube faces, edges and corners, rays lying in
// a face plane or along an edge, grazing the volume box and leaving through a
// corner, starting inside the volume, very far origins (1e6 away), diagonal
// ties through lattice corners, and semi-infinite or clipped [tMin, tMax).
//
// Light header: index-space rays only (traverse/ray.h is OpenVDB's cheap Vec3).
#pragma once

#include "traverse/ray.h"

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string_view>

namespace isocut::robustness {

enum class RayKind : int {
    Random,
    AxisParallel,
    TinyComponents,
    OnLattice,
    InFacePlane,
    AlongEdge,
    CornerGraze,
    Inside,
    FarOrigin,
    Diagonal,
    ClippedOrSemiInfinite,
    UpperFace,
    ThroughLattice,
    Count
};

std::string_view rayKindName(RayKind k);

struct HardRay {
    IndexRay ray;
    double tMin = 0.0;
    double tMax = std::numeric_limits<double>::infinity();
    RayKind kind = RayKind::Random;
};

// A ray of the given kind around the voxel domain [0, dims-1]^3 (its cubes
// are 0 .. dims-2). Never a zero or non-finite direction.
HardRay hardRay(std::mt19937_64& rng, std::array<int, 3> dims, RayKind kind);

}  // namespace isocut::robustness
