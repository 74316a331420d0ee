// How a volume is split among processes (issue 18: an MPI cast over bricks):
// into slabs along one axis, each a run of whole layers of cubes, so that
// every cube belongs to exactly one brick and the bricks a ray passes through
// come in the order of their index along that axis (ascending where the ray's
// index-space direction is positive on it, descending where negative; a ray
// with no component on the axis stays in one layer, so in one brick).
//
// The cuts fall on leaf boundaries (multiples of 8) when planned from weights,
// so a brick is whole leaves of the VDB tree; any cut is allowed (the tests
// cut through the surface and at odd offsets), because nothing of the result
// depends on where the cuts are.
//
// A brick's process needs the voxels of its cubes (c .. c+1 per axis), the
// paper's central-difference normals one voxel further on each side, and one
// ghost cube on each side (render/render_volume.h, BrickRegion): voxels
// [lo - 1, hi + 2] of its cubes lo..hi, within the domain.
#pragma once

#include "traverse/cube_box.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

class RenderVolume;

struct BrickPlan {
    int axis = 2;
    // count() + 1 cube coordinates along axis, non-decreasing: brick b owns the
    // cubes with cuts[b] <= c[axis] < cuts[b + 1]. An empty brick owns none.
    std::vector<int> cuts;

    int count() const { return cuts.empty() ? 0 : int(cuts.size()) - 1; }
    // Brick b's cubes within the volume's cube box.
    CubeBox owned(int b, const CubeBox& cubes) const;
    // The voxels brick b reads (its cubes, normals and ghost cubes) within the
    // voxel domain; empty for an empty brick.
    openvdb::CoordBBox voxels(int b, const openvdb::CoordBBox& domain) const;
};

// Throws isocut::Error unless the plan covers the cube box along its axis.
void checkPlan(const BrickPlan& plan, const CubeBox& cubes);

// n slabs of (nearly) equal thickness.
BrickPlan evenBricks(const CubeBox& cubes, int axis, int n);

// n slabs cut on multiples of `align` (absolute index, 8 = the tree's leaves)
// so that each holds about 1/n of the total weight; weights[i] is the weight
// (transverse cubes) of layer cubes.lo[axis] + i. Every brick gets at least
// one run of layers while there are enough leaf faces; past that the last
// bricks stay empty.
BrickPlan balancedBricks(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                         int align = 8);

// The weights balancedBricks takes: per layer of `cubes` along axis, the
// transverse cubes of the brick's own cubes (RenderVolume::ownedCubes; the
// whole box for a volume that is not a brick) in its union mask, active
// tiles counted by the cubes they cover. Summed over the bricks of any plan
// (MPI_Allreduce), the whole volume's.
std::vector<std::uint64_t> layerWeights(const RenderVolume& volume, const CubeBox& cubes, int axis);

// The axis a volume of these cube extents is best split along: the longest
// (fewest cubes per cut face, so the least ghost data), z on ties.
int longestAxis(const CubeBox& cubes);

}  // namespace isocut
