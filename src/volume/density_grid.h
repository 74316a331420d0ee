// The boundary between dense samples and OpenVDB: every volume becomes an
// openvdb::FloatGrid named "density" whose transform carries the voxel spacing
// (and origin). This header pulls in OpenVDB; include it only where grids are used.
#pragma once

#include "volume/dense_volume.h"

#include <openvdb/openvdb.h>

namespace isocut {

// Calls openvdb::initialize() once; every entry point that touches grids calls it.
void initOpenVDB();

// Every voxel of v becomes an active voxel (even those equal to the background,
// so the active bounding box is exactly [0, dims-1]: the volume's domain).
// The background is v's minimum value.
openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v);

// Index box of the cubes a grid defines: every cube whose eight corners lie in
// the grid's active voxel bounding box. Empty (CoordBBox()) when there are none.
openvdb::CoordBBox cubeDomain(const openvdb::FloatGrid& density);

// The voxel spacing of a grid (its transform's voxel size).
std::array<double, 3> spacingOf(const openvdb::GridBase& grid);

}  // namespace isocut
