// The boundary between dense samples and OpenVDB: every volume becomes an
// openvdb::FloatGrid named "density" whose transform is the volume's full
// index → world affine: origin, spacing and axis directions (an oblique scan's
// orientation included). This header pulls in OpenVDB; include it only where grids are used.
#pragma once

#include "volume/dense_volume.h"

#include <openvdb/openvdb.h>

#include <array>
#include <string>

namespace isocut {

// Calls openvdb::initialize() once; every entry point that touches grids calls it.
void initOpenVDB();

// How makeDensityGrid stores 8^3 blocks whose voxels all hold one value.
enum class ConstantBlocks {
    Tiles,   // an active tile (merged into 128^3 tiles where a whole node is one value)
    Leaves,  // a leaf like any other block: the layout before pruning, for comparisons
};

// The grid transform of v: world = origin + sum_a index[a] * spacing[a] * axes[a]
// (a plain scale + translation when the axes are the identity).
openvdb::math::Transform::Ptr transformOf(const DenseVolume& v);

// Every voxel of v becomes an active voxel (even those equal to the background,
// so the active bounding box is exactly [0, dims-1]: the volume's domain).
// The background is v's minimum value. Constant blocks (CT air, MRI
// background) become active tiles, so they cost a tile rather than a leaf;
// only bitwise-equal values count as constant (+0 and -0 stay apart), so every
// value read is the one in v, and the domain is unchanged.
openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v,
                                        ConstantBlocks constant = ConstantBlocks::Tiles);
// The same with v's voxel (0,0,0) at index `offset` (a multiple of 8 on every
// axis, so blocks stay leaves): a brick cropped out of a larger volume
// (cropVolume keeps that volume's geometry), each voxel at its own index.
openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v, const openvdb::Coord& offset,
                                        ConstantBlocks constant = ConstantBlocks::Tiles);

// makeDensityGrid's last step, for a grid built in parts (volume/open_volume's
// slabs): every 128^3 node whose 8^3 entries are all active tiles of one
// value (bitwise) becomes one active 128^3 tile.
void mergeConstantNodes(openvdb::FloatTree& tree);

// Index box of the cubes a grid defines: every cube whose eight corners lie in
// the grid's active voxel bounding box. Empty (CoordBBox()) when there are none.
openvdb::CoordBBox cubeDomain(const openvdb::FloatGrid& density);
// The cubes of a voxel box: those whose eight corners lie in it.
openvdb::CoordBBox cubesOf(const openvdb::CoordBBox& voxels);

// The voxel spacing of a grid (its transform's voxel size).
std::array<double, 3> spacingOf(const openvdb::GridBase& grid);

// One line for summaries: "origin (x, y, z); i step (..); j step (..); k step (..)",
// the world position of voxel (0,0,0) and the world step of each index axis.
std::string describeTransform(const openvdb::GridBase& grid);

}  // namespace isocut
