// The one way apps open a volume: a path (and, for formats that do not describe
// themselves, the layout) in, the "density" FloatGrid out. The format comes from
// the request or is inferred from the path; every dense format goes through its
// reader and then makeDensityGrid, so all sources meet the same conventions.
#pragma once

#include "volume/raw_reader.h"
#include "volume/stanford_reader.h"

#include <openvdb/openvdb.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>

namespace isocut {

struct VolumeRequest {
    std::filesystem::path path;
    // "raw", "stanford", "nrrd", "tiff", "vdb", "dicom", "nifti", "mha", "vti", "vtk"; "" infers
    // it (volumeFormatFor).
    std::string format;
    // Raw files, one rule for every app: what the caller states (a flag, the
    // scene) wins; what it leaves unstated comes from an Open SciVis style name,
    // "name_<X>x<Y>x<Z>_<type>.raw" (rawLayoutFromName); then the defaults.
    // Dims all 0 = unstated. raw.type and raw.order are only those defaults:
    // a stated type or byte order goes in rawType, rawOrder.
    RawLayout raw;
    std::optional<VoxelType> rawType;
    std::optional<ByteOrder> rawOrder;
    // Stanford slice sets: slice size, count (0 = count the files), spacing.
    StanfordLayout stanford;
    // VDB: the grid to read ("" = "density", else the first float grid).
    std::string gridName;
    // Which side of T is inside: "above", "below" or "" (below for a VDB
    // level set, above otherwise). See applyInside.
    std::string inside;
    // NaN/Inf voxels are refused unless this replaces them.
    std::optional<float> replaceNonFinite;
    // DICOM: the series (SeriesInstanceUID or index; "" = the file's, else the largest).
    std::string series;
    // DICOM: keep a gantry tilt as a sheared grid instead of refusing the series.
    bool keepTilt = false;
    // NIfTI 4-D files: the volume to read (0-based); required when there are several.
    std::optional<long long> frame;
    // An uncompressed raw file is read through at most this many bytes of
    // floats at a time (whole 8-slice layers, at least one), never whole:
    // memory follows the grid, not the file (issue 14).
    std::size_t slabBytes = std::size_t(64) << 20;
    // Replaces the spacing the file states or the layout gives (not for VDB).
    std::optional<std::array<double, 3>> spacing;
    // Only these voxels (index space; a brick of the volume, distrib/), each at
    // its own index, with the volume's transform: raw files and raw-encoded
    // NRRD read just those rows, VDB files clip on read, the other formats
    // are read whole and cropped. The grid then holds the box (widened to leaf boundaries: down
    // for dense formats, both ways for VDB), not the volume's domain: see
    // volumeDomain.
    std::optional<openvdb::CoordBBox> clip;
};

// The voxels the volume spans (the active voxels' bounding box of the grid
// openVolume returns without a clip), from the header where the format has
// one that says (raw layouts, NRRD sizes, VDB grid statistics), else by
// reading it.
openvdb::CoordBBox volumeDomain(const VolumeRequest& request);

// The format a path is read as: .raw .raw.gz .bin .bin.gz → "raw"; .nrrd .nhdr →
// "nrrd"; .vdb → "vdb"; .dcm, a DICOM file (DICM magic) or a directory of them → "dicom"; .nii .nii.gz .hdr
// .img → "nifti"; .mha .mhd → "mha"; .vti → "vti"; .vtk → "vtk"; .tif .tiff, a directory of them or a pattern
// → "tiff"; "dir/CThead", "dir/CThead.*" or "dir/CThead.7" with dir/CThead.1 present → "stanford". Throws
// isocut::Error naming the path when none fits.
std::string volumeFormatFor(const std::filesystem::path& path);

// "hydrogen_atom_128x128x128_uint8.raw" → dims 128³, type u8; nullopt when the
// name does not follow that pattern (little-endian, as that collection is).
std::optional<RawLayout> rawLayoutFromName(const std::filesystem::path& path);

// The rest of isocut knows one convention, inside is value > T (intersect/hit.h).
// A field whose solid lies below T (a level set: negative inside) is therefore
// held negated, -F, with the metadata isocut_inside = "below" saying so, and a
// threshold T of the original field is the threshold -T of the held one
// (thresholdFor). inside: "above", "below", or "" = keep what the grid says:
// below for grid class "level set" or a grid already held negated, else above.
// Idempotent: a grid read back from a converted file is not negated twice.
// Throws isocut::Error for any other word.
void applyInside(openvdb::FloatGrid& grid, const std::string& inside);
// Whether grid is held negated (applyInside made it so).
bool insideBelow(const openvdb::GridBase& grid);
// The held field's threshold for a threshold T of the original field, and back
// (the same map: a negation).
inline float thresholdFor(const openvdb::GridBase& grid, float T)
{
    return insideBelow(grid) ? -T : T;
}

// Reads the volume (applyInside included). Throws isocut::Error (naming the file) for every problem
// with the input, including raw files without dims.
openvdb::FloatGrid::Ptr openVolume(const VolumeRequest& request);

// A few lines for --help: the formats, how each is recognised, what it needs.
std::string volumeFormatsHelp();

}  // namespace isocut
