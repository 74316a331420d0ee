// OpenVDB files as volumes: one grid out of a .vdb, as the FloatGrid named
// "density" that the rest of isocut reads, with the file's transform kept (its
// voxel size is the volume's spacing). Float and double grids are accepted
// (double becomes float); half-float files read as float grids. This is the
// only reader that needs OpenVDB, so it is the only one whose header includes it.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

// A grid as the file's table lists it.
struct VdbGridInfo {
    std::string name;
    std::string type;  // OpenVDB's type name, "Tree_float_5_4_3", ...
    std::int64_t memBytes =
        -1;  // its size in memory as written (file_mem_bytes), -1 if the file does not say
};

// The grids path holds. Throws isocut::Error naming path when it is missing or
// not a readable VDB file.
std::vector<VdbGridInfo> listVdbGrids(const std::filesystem::path& path);

// Reads grid gridName of path; with an empty name, "density" when the file has a
// float or double grid of that name, else its first float or double grid.
// Returns a FloatGrid named "density" with the file's transform. Throws
// isocut::Error naming path: not a VDB file or corrupt, a named grid that is
// absent (listing the grids the file holds), a grid of another value type,
// NaN/Inf values unless replaceNonFinite.
openvdb::FloatGrid::Ptr readVdb(const std::filesystem::path& path, const std::string& gridName = "",
                                std::optional<float> replaceNonFinite = std::nullopt,
                                const openvdb::CoordBBox* clip = nullptr);
// With clip: only the voxels of that index box are read, the rest is
// background, and only the tree's nodes that meet the box are built
// (volume/vdb_box_read.h): a brick of a large grid costs its own part of the
// grid, topology included. With ISOCUT_VDB_CLIP=openvdb in the environment,
// OpenVDB's clip on read instead (delayed loading, then Grid::clip: the whole
// topology first), the reference isocut-bench rank-memory measures beside it.

// The active voxels' bounding box of the grid readVdb would read, from the
// file's grid statistics (file_bbox_min/max) without reading the tree; nullopt
// when the file was written without them.
std::optional<openvdb::CoordBBox> vdbActiveBox(const std::filesystem::path& path,
                                               const std::string& gridName = "");

// Non-finite values of a grid (active or not, tiles counted by the voxels they
// cover, and the background): throws isocut::Error with the count and the first
// coordinate, or replaces them all when replacement is given. `what` names the
// source in the message.
void handleNonFinite(openvdb::FloatGrid& grid, std::optional<float> replacement, const std::string& what);

}  // namespace isocut
