// Statistics of a volume's transverse mask that predict which traversal is
// faster, cheap to compute (a pass over the tree's leaves, no rays): the
// benchmark prints them beside its timings, and the `auto` traversal
// (render/cast_image.cpp, resolveTraversal) applies the rule fitted to them.
#pragma once

#include <cstdint>

namespace isocut {

class RenderVolume;

struct MaskStats {
    std::uint64_t cubes = 0;       // cubes in the domain
    std::uint64_t transverse = 0;  // transverse cubes (union of the surfaces)
    std::uint64_t leaves = 0;      // 8³ leaf nodes holding any
    std::uint64_t blocks = 0;      // 8³ blocks the domain spans
    std::uint64_t boxCubes = 0;    // cubes in the bounding box of the transverse cubes
    std::uint64_t boxBlocks = 0;   // 8³ blocks that box spans
    double transverseFraction() const { return cubes ? double(transverse) / double(cubes) : 0; }
    // Fraction of the domain's 8³ blocks that hold a transverse cube: the
    // part of the volume where the hierarchical traversal cannot skip.
    double leafOccupancy() const { return blocks ? double(leaves) / double(blocks) : 0; }
    // The hierarchical traversal clips rays to the transverse cubes' bounding
    // box, the flat one to the whole domain: the box's share of the domain,
    // and the leaf occupancy inside the box.
    double boxFraction() const { return cubes ? double(boxCubes) / double(cubes) : 0; }
    double boxOccupancy() const { return boxBlocks ? double(leaves) / double(boxBlocks) : 0; }
};

MaskStats maskStats(const RenderVolume& volume);

}  // namespace isocut
