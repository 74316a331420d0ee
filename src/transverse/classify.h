// Transverse cube classification (paper §3): for a threshold T, the cubes whose
// eight corners straddle T — the only cubes a ray needs to look inside.
//
// The result is an openvdb::MaskGrid "transverse" whose active voxel (i,j,k)
// marks cube (i,j,k), in the density grid's transform. Which cubes exist is the
// density grid's domain (volume/density_grid.h, cubeDomain): every cube whose
// corners lie in the active voxel bounding box. Inside it, a corner that is an
// inactive voxel or lies in a tile takes the value stored there (the background
// where nothing was written), so sparse grids classify as their values say.
#pragma once

#include "transverse/cube_bits.h"
#include "util/progress.h"

#include <openvdb/openvdb.h>

#include <span>
#include <vector>

namespace isocut {

// One mask per threshold, computed in one parallel pass over the density grid
// (its values are gathered once per 8^3 block for all thresholds). Each mask is
// named "transverse" and carries float metadata "threshold".
std::vector<openvdb::MaskGrid::Ptr> classifyTransverse(const openvdb::FloatGrid& density,
                                                       std::span<const float> thresholds,
                                                       Progress* progress = nullptr);

openvdb::MaskGrid::Ptr classifyTransverse(const openvdb::FloatGrid& density, float threshold);

// The same over the cubes of `cubes` only (a brick's own cubes and its ghost
// layer, distrib/): the grid need hold only the voxels those cubes read.
std::vector<openvdb::MaskGrid::Ptr> classifyTransverse(const openvdb::FloatGrid& density,
                                                       std::span<const float> thresholds,
                                                       const openvdb::CoordBBox& cubes,
                                                       Progress* progress = nullptr);

// One mask of the cubes transverse for any of the thresholds (the union of
// classifyTransverse's masks over `cubes`, in one pass and one tree): what a
// volume whose surfaces follow their corners keeps (render/render_volume.h),
// since a mask per surface would cost a tree each (for a brick mostly its
// top internal node, 0.27 MB) that the tracer never reads. Named
// "transverse", with no threshold metadata.
openvdb::MaskGrid::Ptr classifyTransverseUnion(const openvdb::FloatGrid& density,
                                               std::span<const float> thresholds,
                                               const openvdb::CoordBBox& cubes, Progress* progress = nullptr);

// The same classification as a dense bit volume over `cubes` (usually
// cubeDomain(density)): what the flat traversal reads.
CubeBits toCubeBits(const openvdb::MaskGrid& mask, const openvdb::CoordBBox& cubes);

}  // namespace isocut
