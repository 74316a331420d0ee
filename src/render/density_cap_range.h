// What density-coloured caps map to the ends of their colour map: surface 0's
// threshold lo up to hi = max(lo + 1, the 99th percentile of the density's
// values above lo), so that a few bright outliers do not darken the whole face.
//
// The percentile is taken over a lattice of the voxel domain, not over the
// tree: the voxels origin + s k on every axis (k = 0, 1, ...), with the
// stride s chosen from the domain's dims alone, the least s for which the
// lattice has at most kCapLatticePoints points (s = 1, every voxel, for
// volumes up to that size). Each lattice point weighs one, and holds the
// value a dense copy of the domain holds there: a leaf's voxel (active or
// not), a tile's value, or the background where no node covers it. So the
// range depends on the density's values at positions and on nothing of how
// the tree stores them (a leaf or a tile, pruned or not, read whole or
// clipped), and counting is additive over boxes: the counts of boxes that
// partition the domain, merged, are the whole domain's, exactly. Under
// mpirun each rank counts the voxels it owns (distrib/brick_plan.h
// BrickPlan::ownedVoxels), the ranks exchange their counts, and every rank
// takes the same percentile of the same multiset: one process's range, bit
// for bit (mpi/density_caps.h).
//
// Counting reads the tree, never the domain voxel by voxel: each leaf's
// lattice points one by one, each tile's by the closed-form count of lattice
// points in its box, and the background's as what is left.
#pragma once

#include "shade/colour_map.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

class RenderVolume;

// The lattice's size bound: about a million points, as many as the old
// stride sample of leaf voxels took.
constexpr std::uint64_t kCapLatticePoints = std::uint64_t(1) << 20;

// A box of voxels, lo..hi inclusive on each axis.
struct VoxelBounds {
    std::array<int, 3> lo{0, 0, 0};
    std::array<int, 3> hi{-1, -1, -1};  // default: empty
    bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
};

// The voxels origin + stride k within the domain.
struct CapLattice {
    VoxelBounds domain;
    int stride = 1;

    // The lattice points in box ∩ domain, counted in closed form.
    std::uint64_t pointsIn(const VoxelBounds& box) const;
    // Per axis, the lattice coordinates in box ∩ domain: first, first +
    // stride, ... up to last (first > last: none).
    struct Run {
        int first = 0, last = -1;
    };
    Run run(int axis, int lo, int hi) const;
};

// The lattice of a domain: the least stride whose lattice has at most
// kCapLatticePoints points.
CapLattice capLattice(const VoxelBounds& domain);

// One value and the lattice points that hold it.
struct WeightedValue {
    float value = 0;
    std::uint64_t weight = 0;
};

// The weighted multiset of the values above volume's surface-0 threshold at
// the lattice points of its domain (capLattice) within box, in canonical
// form (mergeCapValues). Works on a brick too: box must then lie within the
// voxels it holds (its owned voxels do). Runs parallel work (TBB, isolated).
std::vector<WeightedValue> densityCapValues(const RenderVolume& volume, const VoxelBounds& box);

// The canonical form of a multiset given as any list of (value, weight):
// one entry per distinct value (bit pattern: -0 and +0 are two), in
// increasing order (-0 before +0), weights summed, zero weights dropped. Two
// lists of the same multiset give the same vector, whatever their order.
std::vector<WeightedValue> mergeCapValues(std::vector<WeightedValue> values);

// The range of a canonical multiset above lo: hi is the first value at which
// the cumulative weight exceeds 99% of the total (total * 99 / 100 in
// integers), at least lo + 1; lo + 1 for an empty multiset.
ValueRange densityCapRangeOf(std::span<const WeightedValue> canonical, float lo);

}  // namespace isocut
