// A grid cut down to a box the way a brick needs it: every leaf, tile and
// node that lies outside the box goes, a 128³ node the box cuts is clipped
// by OpenVDB (its leaves keep only their voxels inside, its 8³ tiles are
// filled), and a tile of 128³ or more that the box cuts stays whole.
//
// Why not Grid::clip: OpenVDB's clip fills the part of a cut tile inside the
// box into a new node of smaller tiles, so each face of a brick turned a
// level set's interior tiles into nodes of 33 KB: on the R = 500 sphere in
// 16 slabs, 64 such nodes (2.2 MB) in the slab across z = 0 and about 1 MB a
// face elsewhere (BENCHMARKS.md, twentieth session). A brick never reads
// outside its box, and inside it a whole tile holds the values the filled
// node held, so every value the brick reads is the same.
//
// The 8³ tiles are OpenVDB's clip's, as the box read's node reader clips
// them (InternalNode::readBuffers with a box): with the boxes the readers
// clip to (widened to the leaves' faces, volume/open_volume.h) none is cut.
#pragma once

#include <openvdb/openvdb.h>

namespace isocut {

// For float and double grids (the readers' types); throws isocut::Error on
// any other.
void clipKeepingTiles(openvdb::GridBase& grid, const openvdb::CoordBBox& box);
void clipKeepingTiles(openvdb::FloatTree& tree, const openvdb::CoordBBox& box);
void clipKeepingTiles(openvdb::DoubleTree& tree, const openvdb::CoordBBox& box);

}  // namespace isocut
