// How a volume is split among processes (issue 18: an MPI cast over bricks):
// into a grid of boxes, nx x ny x nz, each axis cut into runs of whole layers
// of cubes, so that every cube belongs to exactly one brick. A slab is the
// grid cut along one axis only. Bricks are convex and stacked along each
// axis, so the bricks a ray passes through come in a known order: each step
// from one to the next crosses a cut plane in the direction of the ray, so
// the sum over the axes of (brick index along a) x (sign of the ray's
// direction on a) increases strictly along the ray (a ray with no component
// on an axis stays in one layer there). brickOrders gives that order for
// each of the eight sign patterns.
//
// A brick's process needs the voxels of its cubes (c .. c+1 per axis), the
// paper's central-difference normals one voxel further on each side, and one
// ghost cube on each side (render/render_volume.h, BrickRegion): voxels
// [lo - 1, hi + 2] of its cubes lo..hi on every axis, within the domain.
//
// Planned from weights, the cuts fall in the middle of a layer of leaves
// (8k + 4): the voxels both sides of such a cut read, [8k + 3, 8k + 5], lie in
// that one layer of leaves, so each cut makes one layer held twice. A cut on
// a leaf face (8k) makes it two: the brick below reads the leaves above the
// face for its two ghost voxels, the one above the leaves below for its one
// (BENCHMARKS.md: 8 bricks of CThead held 1.78x the whole volume's grid and
// masks with cuts on leaf faces, 1.54x mid-leaf). Any cut is allowed (the
// tests cut through the surface and at odd offsets), because nothing of the
// result depends on where the cuts are. A grid has more cut faces than a
// slab but smaller ones, and the smallest in all (gridShape) holds the
// fewest ghosts: at 8 bricks by memory the largest CThead brick holds 1.43
// of an even share as 2x4x1 against 1.66 as a slab (BENCHMARKS.md).
#pragma once

#include "traverse/cube_box.h"

#include <openvdb/openvdb.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace isocut {

class RenderVolume;

struct BrickPlan {
    // Per axis, that axis's count + 1 cube coordinates, non-decreasing: brick
    // (i, j, k) owns the cubes with cuts[a][i_a] <= c[a] < cuts[a][i_a + 1]
    // on every axis a. An axis not cut holds {lo, hi + 1} of the cube box.
    // An empty brick owns none.
    std::array<std::vector<int>, 3> cuts;

    // Bricks along x, y and z.
    std::array<int, 3> shape() const;
    int count() const;
    // Brick b's place in the grid (x fastest): b = i + nx (j + ny k).
    std::array<int, 3> place(int b) const;
    // Brick b's cubes within the volume's cube box.
    CubeBox owned(int b, const CubeBox& cubes) const;
    // The voxels brick b reads (its cubes, normals and ghost cubes) within the
    // voxel domain; empty for an empty brick.
    openvdb::CoordBBox voxels(int b, const openvdb::CoordBBox& domain) const;
    // The voxels brick b answers for, so that the bricks of a plan covering
    // the domain's cubes partition its voxels: each owned cube's low corner,
    // and the domain's top layer on an axis (no cube's low corner) to the
    // bricks whose cubes reach it. What a rank counts towards the density
    // caps' range (render/density_cap_range.h); within voxels(b). Empty for
    // an empty brick.
    openvdb::CoordBBox ownedVoxels(int b, const openvdb::CoordBBox& domain) const;
    // The brick that owns a cube of the plan's cube box (each axis's run
    // whose cuts hold it).
    int brickOf(const std::array<int, 3>& cube) const;
};

// Throws isocut::Error unless the plan covers the cube box along every axis.
void checkPlan(const BrickPlan& plan, const CubeBox& cubes);

// A grid of bricks of (nearly) equal thickness along each axis; n slabs
// along one axis.
BrickPlan evenBricks(const CubeBox& cubes, std::array<int, 3> shape);
BrickPlan evenBricks(const CubeBox& cubes, int axis, int n);

// The places a balanced plan may cut along axis: k * align + align / 2
// (absolute index) inside (lo, hi] of the cube box, in order.
std::vector<int> cutPlaces(const CubeBox& cubes, int axis, int align = 8);

// n runs of layers along one axis, cut at k * align + align / 2 (absolute
// index; 8, the tree's leaves, puts the cuts mid-leaf) so that each holds
// about 1/n of the total weight; weights[i] is the weight of layer
// cubes.lo[axis] + i. Every run gets at least one layer of its own while
// there are enough places to cut; past that the last runs stay empty.
// Returns the n + 1 cuts.
std::vector<int> balancedCuts(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                              int align = 8);
// n slabs along axis so cut.
BrickPlan balancedBricks(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                         int align = 8);
// A grid of bricks, each axis cut by balancedCuts on its own weights (the
// marginals: a head's or a sphere's leaves are not their product, so the
// bricks of a grid come out less even than each axis's runs).
BrickPlan balancedBricks(const CubeBox& cubes, const std::array<std::vector<std::uint64_t>, 3>& weights,
                         std::array<int, 3> shape, int align = 8);

// n bricks as nx x ny x nz: the factorisation whose cut faces are smallest
// (the fewest ghost voxels), given the cube box's extents; for a prime n the
// slab across the longest axis.
std::array<int, 3> gridShape(const CubeBox& cubes, int n);

// Per sign pattern of a ray's index-space direction (bit a set where the
// component on axis a is negative), the bricks in the order such a ray meets
// them (the file comment); ties, bricks no ray of the pattern meets both of,
// by index.
std::array<std::vector<int>, 8> brickOrders(const BrickPlan& plan);

// What the bricks share evenly. Work: the transverse cubes, which the cast
// walks (a brick's cast time follows them). Memory: the density's leaves,
// which a rank holds (a dense scan's leaves fill its box, while its surface's
// cubes crowd where the surface is long: of MRbrain's 8 bricks the largest
// holds 36% of the volume's memory balanced by work, 19% by memory, and
// casts 1.4x faster). A brick can follow only one of them.
enum class BrickBalance { Work, Memory };

// How N bricks are laid out: N slabs along one axis, or the grid whose cut
// faces are smallest (gridShape; the same slab for a prime N).
enum class BrickShape { Slab, Grid };

// "slab" or "grid"; throws isocut::Error naming the choices otherwise.
BrickShape parseBrickShape(const std::string& name);
const char* brickShapeName(BrickShape shape);

// "work" or "memory"; throws isocut::Error naming the choices otherwise.
BrickBalance parseBrickBalance(const std::string& name);
const char* brickBalanceName(BrickBalance balance);

// The weights balancedCuts takes: per layer of `cubes` along axis, over the
// brick's own cubes only (RenderVolume::ownedCubes; the whole box for a
// volume that is not a brick), so that summed over the bricks of any plan
// (MPI_Allreduce) they are the whole volume's. Work: the transverse cubes of
// the union mask, active tiles counted by the cubes they cover. Memory: the
// density's leaf voxels in the voxel layer of the same index (a leaf's 8x8
// voxels in each of its 8 layers; tiles hold no voxels), each leaf counted
// by one brick across the other axes.
std::vector<std::uint64_t> layerWeights(const RenderVolume& volume, const CubeBox& cubes, int axis,
                                        BrickBalance balance = BrickBalance::Work);

// The axis a volume of these cube extents is best split along: the longest
// (fewest cubes per cut face, so the least ghost data), z on ties.
int longestAxis(const CubeBox& cubes);

}  // namespace isocut
