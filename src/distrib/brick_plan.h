// How a volume is split among processes (issue 18: an MPI cast over bricks):
// into slabs along one axis, each a run of whole layers of cubes, so that
// every cube belongs to exactly one brick and the bricks a ray passes through
// come in the order of their index along that axis (ascending where the ray's
// index-space direction is positive on it, descending where negative; a ray
// with no component on the axis stays in one layer, so in one brick).
//
// A brick's process needs the voxels of its cubes (c .. c+1 per axis), the
// paper's central-difference normals one voxel further on each side, and one
// ghost cube on each side (render/render_volume.h, BrickRegion): voxels
// [lo - 1, hi + 2] of its cubes lo..hi, within the domain.
//
// Planned from weights, the cuts fall in the middle of a layer of leaves
// (8k + 4): the voxels both sides of such a cut read, [8k + 3, 8k + 5], lie in
// that one layer of leaves, so each cut makes one layer held twice. A cut on
// a leaf face (8k) makes it two: the brick below reads the leaves above the
// face for its two ghost voxels, the one above the leaves below for its one
// (BENCHMARKS.md: 8 bricks of CThead held 1.78x the whole volume's grid and
// masks with cuts on leaf faces, 1.54x mid-leaf). Any cut is allowed (the
// tests cut through the surface and at odd offsets), because nothing of the
// result depends on where the cuts are.
#pragma once

#include "traverse/cube_box.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <span>
#include <string>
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

// n slabs cut at k * align + align / 2 (absolute index; 8, the tree's leaves,
// puts the cuts mid-leaf) so that each holds about 1/n of the total weight;
// weights[i] is the weight of layer cubes.lo[axis] + i. Every brick gets at
// least one run of layers while there are enough places to cut; past that
// the last bricks stay empty.
BrickPlan balancedBricks(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                         int align = 8);

// What the bricks share evenly. Work: the transverse cubes, which the cast
// walks (a brick's cast time follows them). Memory: the density's leaves,
// which a rank holds (a dense scan's leaves fill its box, while its surface's
// cubes crowd where the surface is long: of MRbrain's 8 bricks the largest
// holds 36% of the volume's memory balanced by work, 19% by memory, and
// casts 1.4x faster). A slab can follow only one of them.
enum class BrickBalance { Work, Memory };

// "work" or "memory"; throws isocut::Error naming the choices otherwise.
BrickBalance parseBrickBalance(const std::string& name);
const char* brickBalanceName(BrickBalance balance);

// The weights balancedBricks takes: per layer of `cubes` along axis, over the
// brick's own cubes only (RenderVolume::ownedCubes; the whole box for a
// volume that is not a brick), so that summed over the bricks of any plan
// (MPI_Allreduce) they are the whole volume's. Work: the transverse cubes of
// the union mask, active tiles counted by the cubes they cover. Memory: the
// density's leaf voxels in the voxel layer of the same index (a leaf's 8x8
// voxels in each of its 8 layers; tiles hold no voxels).
std::vector<std::uint64_t> layerWeights(const RenderVolume& volume, const CubeBox& cubes, int axis,
                                        BrickBalance balance = BrickBalance::Work);

// The axis a volume of these cube extents is best split along: the longest
// (fewest cubes per cut face, so the least ghost data), z on ties.
int longestAxis(const CubeBox& cubes);

}  // namespace isocut
