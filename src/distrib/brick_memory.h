// What a slab of a volume holds, from the nodes of its trees, and slabs cut
// so that the largest holds the least (BrickBalance::Memory along one axis).
//
// Why not the leaves alone (layerWeights): a brick holds every node of the
// density and of the transverse masks that its voxels meet, whole. Besides
// the leaves (8³, about 2 KB of density each) those are the 128³ nodes
// (about 33 KB each, per tree) and the 4096³ ones (about 270 KB). A slab
// thinner than 128 voxels pays a whole row of 128³ nodes around its part of
// the surface, and one that crosses a multiple of 128 pays two rows; one
// that crosses a multiple of 4096 (z = 0 of a volume centred on the origin)
// holds twice the top nodes. (The tiles its faces cut stay tiles:
// volume/tile_keeping_clip.h; with OpenVDB's clip each became a node.)
// Measured on the R = 500 level-set sphere in 16 slabs balanced by leaves:
// leaf voxels within ±12% of each other, held memory 17.7–27.2 MB against
// an even 15.6 (BENCHMARKS.md).
//
// The model: along the cut axis, the bytes of each tree's nodes by row of
// each level (leaves, 128³, 4096³ nodes; a row is that level's node size
// thick). A slab whose voxels span [v0, v1] along the axis (its cubes, one
// below and two above: BrickPlan::voxels) holds every node of every row
// that span meets. That cost is not a sum over layers, so the cuts minimise
// the largest slab's cost directly (memoryCuts).
//
// Under mpirun each rank counts from its own brick (nodeCensus): the leaves
// owned by the rule of layerWeights (the brick owning the cubes at the
// leaf's origin, clamped to the box), and the internal nodes above those
// leaves by key, which the ranks gather and merge (a node above leaves of
// several bricks is one node). An internal node that holds tiles and no
// leaf is not counted.
#pragma once

#include "traverse/cube_box.h"

#include <array>
#include <compare>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

class RenderVolume;

// One internal node of one of a volume's trees (0 the density, then each
// mask a volume holds): its level (1: 128³, 2: 4096³) and origin.
struct NodeKey {
    std::int32_t tree = 0, level = 0, x = 0, y = 0, z = 0;
    auto operator<=>(const NodeKey&) const = default;
};

// One brick's count: its leaves' bytes by row of 8 along the axis (rows
// from the cube box's first voxel row, as NodeRows has them), and the
// internal nodes above its leaves (each once).
struct NodeCensus {
    std::vector<std::uint64_t> leafRows;
    std::vector<NodeKey> internal;
};

// The bytes of the trees' nodes by row along an axis, over the voxels
// [lo, hi] a plan of cubes can read (the cube box's, one below, two above).
class NodeRows {
  public:
    static constexpr int kLevels = 3;
    // The node size along an axis at a level: 8, 128, 4096 (OpenVDB's
    // default tree, which every isocut grid is).
    static constexpr int size(int level) { return level == 0 ? 8 : level == 1 ? 128 : 4096; }

    NodeRows() = default;
    NodeRows(const CubeBox& cubes, int axis);

    int axis() const { return axis_; }
    int lo() const { return lo_; }
    int hi() const { return hi_; }
    // The row holding voxel v at a level, from the first (v in [lo, hi]).
    std::size_t row(int level, int v) const;
    std::size_t rows(int level) const { return bytes_[std::size_t(level)].size(); }
    void add(int level, std::size_t row, std::uint64_t bytes)
    {
        bytes_[std::size_t(level)].at(row) += bytes;
        summed_ = false;
    }
    std::uint64_t total() const;

    // The bytes of every node that voxels [v0, v1] along the axis meet
    // (clamped to [lo, hi]; 0 when empty).
    std::uint64_t meeting(int v0, int v1) const;

  private:
    int axis_ = 2, lo_ = 0, hi_ = -1;
    std::array<std::vector<std::uint64_t>, kLevels> bytes_;
    // Prefix sums of bytes_ per level, made by meeting() after an add().
    mutable std::array<std::vector<std::uint64_t>, kLevels> sums_;
    mutable bool summed_ = false;
};

// This brick's census along axis (the whole volume's when it is not a brick).
NodeCensus nodeCensus(const RenderVolume& volume, const CubeBox& cubes, int axis);

// The rows from the leaves' bytes summed over the bricks and the internal
// nodes they gathered (keys may repeat: each node counts once).
NodeRows nodeRows(const CubeBox& cubes, int axis, std::span<const std::uint64_t> leafRows,
                  std::span<const NodeKey> internal);

// What a slab of cubes [c0, c1] along the rows' axis holds: the nodes its
// voxels [c0 - 1, c1 + 2] meet (0 for an empty slab).
std::uint64_t slabBytes(const NodeRows& rows, int c0, int c1);

// The largest slabBytes of the slabs between consecutive cuts.
std::uint64_t largestSlab(const NodeRows& rows, std::span<const int> cuts);

// n slabs along the rows' axis whose largest slabBytes is the least any
// cuts at cutPlaces' places give, every slab non-empty while places last
// (past that the last stay empty, as balancedCuts has it). Returns the
// n + 1 cuts. Its time is n times the places squared (16 slabs of 1,000
// layers at align 4: 1 M slab sums); past 50 M the places are coarsened
// (align doubled) until it is not.
std::vector<int> memoryCuts(const CubeBox& cubes, const NodeRows& rows, int n, int align = 8);

}  // namespace isocut
