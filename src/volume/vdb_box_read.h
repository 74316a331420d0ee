// One index box of one grid of a .vdb file, read without building the rest of
// the grid's tree: what an MPI rank reads of a volume it shares.
//
// OpenVDB reads a grid in two passes over its stream: the topology (every
// node, and every leaf's value mask), then the leaves' values. Its clip on read
// (File::readGrid with a box, or delayed loading and Grid::clip, which
// readVdb used before) skips the values of leaves outside the box but builds
// the whole topology first: for a level-set sphere of R = 500 that is 38 MB of
// nodes on every rank, whatever the rank count, against a brick of 29 MB at
// 8 ranks. Here the topology is streamed one 128^3 node at a time; a node
// outside the box is read into a scratch node, counted and dropped, and its
// leaves' values are skipped in the second pass by seeking, as OpenVDB's own
// leaves skip theirs. What is kept is then read by OpenVDB's node readers and
// clipped by clipKeepingTiles (volume/tile_keeping_clip.h: a tile the box
// cuts stays a tile), so the grid is the one a whole read and that clip
// give, node for node and bit for bit (tests/volume/test_vdb_box_read.cpp
// holds that for float, double and half-float grids, every compression,
// tiles at every level, and boxes through and outside the tree).
//
// The file's header, grid table and grid metadata are read by OpenVDB's
// Archive (through its protected members), and only the root's and the upper
// internal nodes' loops are isocut's own.
#pragma once

#include <openvdb/openvdb.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace isocut {

// Before any leaf's values are read: the number of leaves whose values will
// be (those meeting the box). A reader refuses here when they cannot fit
// (util/memory_reserve.h).
using BeforeLeafValues = std::function<void(std::size_t leaves)>;

// Grid `gridName` (the first grid of that name in the file's table) of a
// float or double grid type, clipped to `box`. Returns nullptr when the file
// is one this reader leaves to OpenVDB: a file format older than OpenVDB 2.0's
// (222), one written without grid offsets, or an instanced grid. Throws what
// OpenVDB throws on a corrupt file, and isocut::Error when no grid has that
// name.
openvdb::GridBase::Ptr readVdbBox(const std::filesystem::path& path, const std::string& gridName,
                                  const openvdb::CoordBBox& box,
                                  const BeforeLeafValues& beforeLeafValues = {});

}  // namespace isocut
