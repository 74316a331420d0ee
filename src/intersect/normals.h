// Surface normals at a hit, two ways:
// - the paper's (Jones & Chen §3): a central-difference gradient at each of
//   the cube's eight corner voxels, trilinearly interpolated at the hit. The
//   differences reach one voxel beyond the cube, so the caller hands over the
//   cube's 4x4x4 neighbourhood, and says on which sides the volume ends there,
//   where the difference becomes one-sided;
// - the analytic gradient of the trilinear interpolant (cube_corners.h):
//   exact for the field the exact finder intersects, but only C0 across
//   faces, so it shades with visible cube facets where the paper's is smooth.
//
// Gradients are in index space, in value units per index unit: the central
// difference is halved ((F(x+1) − F(x−1)) / 2, the paper's G over 2) so the
// one-sided F(x+1) − F(x) at a border has the same scale. For world space,
// world = origin + spacing * index, so ∂F/∂world = (∂F/∂index) / spacing
// component-wise: n_world ∝ n_index / spacing (worldNormal below), which
// matters for CThead's 1:1:2 voxels.
//
// Inside is value > T, so the gradient points inward; the surface normal is
// the outward one, −gradient, normalised.
#pragma once

#include "intersect/cube_corners.h"

#include <openvdb/math/Vec3.h>

#include <cstdint>

namespace isocut {

// Sides of a cube at which the volume ends: with BorderLowX the voxels at
// local x = −1 do not exist (the cube's low face is the volume's first voxel
// plane), with BorderHighX those at local x = 2 do not exist; and so on.
enum BorderSide : std::uint8_t {
    BorderLowX = 1 << 0,
    BorderHighX = 1 << 1,
    BorderLowY = 1 << 2,
    BorderHighY = 1 << 3,
    BorderLowZ = 1 << 4,
    BorderHighZ = 1 << 5,
};

// The 4x4x4 voxels around a cube: local voxel (i, j, k), each in −1..2, is
// index-space voxel (cube + (i, j, k)); the cube's corners are 0..1. Values on
// a border side are never read, so the caller may leave them unset.
struct CubeNeighbourhood {
    float v[4][4][4] = {};    // [k + 1][j + 1][i + 1]
    std::uint8_t border = 0;  // BorderSide bits

    float at(int i, int j, int k) const { return v[k + 1][j + 1][i + 1]; }
    float& at(int i, int j, int k) { return v[k + 1][j + 1][i + 1]; }
    CubeCorners corners() const;
};

// The paper's gradient at cube-local point p.
openvdb::math::Vec3d paperGradient(const CubeNeighbourhood& n, openvdb::math::Vec3d p);

// The same in two steps: the central differences at the cube's eight corners
// (a property of the cube alone, so hits in one cube can share them), then
// their trilinear blend at p. blendCornerGradients(cornerGradients(n), p) is
// paperGradient(n, p), bit for bit.
struct CornerGradients {
    openvdb::math::Vec3d g[8];  // corner b = (b&1, (b>>1)&1, (b>>2)&1)
};
CornerGradients cornerGradients(const CubeNeighbourhood& n);
openvdb::math::Vec3d blendCornerGradients(const CornerGradients& c, openvdb::math::Vec3d p);

// The outward unit normal for an index-space gradient: −gradient / |gradient|.
// Where the gradient vanishes (flat cube, saddle point) or is not finite, the
// normal faces back along the ray, −rayDir / |rayDir|, so the point shades as
// if seen head-on; and (0, 0, 1) if the direction is degenerate too. Never
// NaN, at any scale of the components (denormal to near overflow).
openvdb::math::Vec3d surfaceNormal(openvdb::math::Vec3d gradient, openvdb::math::Vec3d rayDir);

// An index-space normal carried to world space for voxel spacing `spacing`,
// normalised (same fallbacks as surfaceNormal, with (0, 0, 1) last).
openvdb::math::Vec3d worldNormal(openvdb::math::Vec3d indexNormal, openvdb::math::Vec3d spacing);

}  // namespace isocut
