#include "volume/open_volume.h"

#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/dicom_reader.h"
#include "volume/geometry_check.h"
#include "volume/metaimage_reader.h"
#include "volume/nifti_reader.h"
#include "volume/nrrd_reader.h"
#include "volume/tiff_reader.h"
#include "volume/vdb_reader.h"
#include "volume/vti_reader.h"
#include "volume/vtk_legacy_reader.h"

#include <openvdb/tree/LeafManager.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>

namespace isocut {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormats = "raw, stanford, nrrd, tiff, vdb, dicom, nifti, mha, vti, vtk";

std::string lower(std::string s)
{
    for (char& c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

// A DICOM Part 10 file ("DICM" at byte 128), or a directory holding one.
bool looksLikeDicom(const fs::path& path)
{
    std::error_code ec;
    const auto isDicm = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        char buf[132] = {};
        in.read(buf, sizeof buf);
        return in.gcount() == 132 && std::memcmp(buf + 128, "DICM", 4) == 0;
    };
    if (fs::is_regular_file(path, ec)) return isDicm(path);
    if (!fs::is_directory(path, ec)) return false;
    int looked = 0;
    for (const auto& e : fs::directory_iterator(path, ec)) {
        if (!e.is_regular_file(ec)) continue;
        if (isDicm(e.path())) return true;
        if (++looked == 8) break;
    }
    return false;
}

// The extension with a trailing .gz kept: "a.raw.gz" → ".raw.gz".
std::string extensionOf(const fs::path& path)
{
    std::string ext = lower(path.extension().string());
    if (ext == ".gz") ext = lower(path.stem().extension().string()) + ext;
    return ext;
}

// An uncompressed raw file (or raw-encoded NRRD) is read a slab of whole
// leaf layers (8 slices) at a time, each slab built into its part of the grid
// and merged in, so the dense floats never sit in memory whole beside the
// grid they become: a 512x512x2000 CT's 2 GB of floats is read through 64 MB
// (slabBytes). The grid is the one makeDensityGrid builds from the whole
// volume, node for node and value for value: its background is the volume's
// minimum, so every inactive value (the outside of partial leaves, the
// untouched tiles of internal nodes) is set to it once all slabs are in, and
// 128^3 nodes of one constant are merged then, when they are whole. NaN/Inf
// are counted over the whole file and refused (or replaced) as a whole read
// would; integer voxels cannot be either, and are not scanned for them.
// readSlab(z0, n, keep) reads slices z0 .. z0 + n - 1 with non-finite voxels
// replaced by keep.
template <class ReadSlab>
openvdb::FloatGrid::Ptr readInSlabs(const std::string& source, const std::array<long long, 3>& dims,
                                    VoxelType type, std::optional<float> replaceNonFinite,
                                    std::size_t slabBytes, ReadSlab&& readSlab)
{
    const bool mayBeNonFinite = type == VoxelType::F32 || type == VoxelType::F64;
    const int nz = int(dims[2]);
    const std::size_t layer = std::size_t(dims[0]) * std::size_t(dims[1]) * sizeof(float) * 8;
    const int slab =
        int(std::min<std::size_t>(std::size_t(nz) + 7, 8 * std::max<std::size_t>(1, slabBytes / layer)));
    // Without a replacement, non-finite voxels are read as NaN and counted.
    const float keep = replaceNonFinite.value_or(std::numeric_limits<float>::quiet_NaN());
    NonFiniteReport bad;
    float lo = std::numeric_limits<float>::infinity();
    openvdb::FloatGrid::Ptr grid;
    for (int z0 = 0; z0 < nz; z0 += slab) {
        DenseVolume v = readSlab(z0, std::min(slab, nz - z0), keep);
        if (!replaceNonFinite && mayBeNonFinite) {
            const NonFiniteReport r = findNonFinite(v);
            if (r.count && !bad.count) bad.first = {r.first[0], r.first[1], r.first[2] + z0};
            bad.count += r.count;
            if (bad.count) continue;  // refused below; the count goes on
        }
        openvdb::FloatGrid::Ptr part = makeDensityGrid(v, openvdb::Coord(0, 0, z0));
        lo = std::min(lo, part->background());  // the slab's minimum (makeDensityGrid's background)
        if (!grid)
            grid = part;
        else
            grid->tree().merge(part->tree(), openvdb::MERGE_ACTIVE_STATES);
    }
    if (bad.count) throw Error(nonFiniteMessage(source, bad));
    grid->tree().root().setBackground(lo, false);
    for (auto it = grid->tree().beginValueOff(); it; ++it) it.setValue(lo);
    mergeConstantNodes(grid->tree());
    return grid;
}

// The raw layout one rule gives (VolumeRequest::raw): what the caller
// states, else what the name says, else the defaults.
RawLayout rawLayoutOf(const VolumeRequest& req)
{
    RawLayout layout = req.raw;
    const std::optional<RawLayout> named = rawLayoutFromName(req.path);
    if (layout.dims == std::array<long long, 3>{0, 0, 0}) {
        if (!named)
            throw Error(req.path.string() +
                        ": a raw volume needs its dims and voxel type (e.g. --dims 256 256 113 --type u16), "
                        "or a name like volume_256x256x113_uint16.raw");
        layout.dims = named->dims;
    }
    if (named) layout.type = named->type;
    if (req.rawType) layout.type = *req.rawType;
    if (req.rawOrder) layout.order = *req.rawOrder;
    return layout;
}

}  // namespace

std::string volumeFormatFor(const fs::path& path)
{
    const std::string ext = extensionOf(path);
    if (ext == ".raw" || ext == ".raw.gz" || ext == ".bin" || ext == ".bin.gz") return "raw";
    if (ext == ".nrrd" || ext == ".nhdr") return "nrrd";
    if (ext == ".vdb") return "vdb";
    if (ext == ".tif" || ext == ".tiff") return "tiff";
    if (ext == ".nii" || ext == ".nii.gz" || ext == ".hdr" || ext == ".img" || ext == ".hdr.gz" ||
        ext == ".img.gz")
        return "nifti";
    if (ext == ".mha" || ext == ".mhd") return "mha";
    if (ext == ".dcm" || ext == ".dicom") return "dicom";
    if (ext == ".vti") return "vti";
    if (ext == ".vtk") return "vtk";
    if (stanfordPrefix(path)) return "stanford";
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        for (const auto& e : fs::directory_iterator(path, ec)) {
            const std::string x = lower(e.path().extension().string());
            if (x == ".tif" || x == ".tiff") return "tiff";
        }
    }
    if (looksLikeDicom(path)) return "dicom";
    if (!fs::exists(path, ec))
        throw Error(path.string() + ": no such file (nor a slice set " + path.string() + ".1, .2, ...)");
    throw Error(path.string() + ": cannot tell the volume format from the name; name it (" +
                std::string(kFormats) + ")");
}

std::optional<RawLayout> rawLayoutFromName(const fs::path& path)
{
    static const std::regex pattern(R"(_(\d+)x(\d+)x(\d+)_([A-Za-z]+\d*)\.(raw|bin)(\.gz)?$)",
                                    std::regex::icase);
    std::smatch m;
    const std::string name = path.filename().string();
    if (!std::regex_search(name, m, pattern)) return std::nullopt;
    RawLayout layout;
    try {
        layout.dims = {std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3])};
        layout.type = parseVoxelType(m[4]);
    } catch (const std::exception&) {
        return std::nullopt;  // a name that only looks like the pattern
    }
    return layout;
}

openvdb::FloatGrid::Ptr openVolume(const VolumeRequest& req)
{
    const std::string format = req.format.empty() ? volumeFormatFor(req.path) : lower(req.format);
    if (req.spacing) checkGeometry(*req.spacing, {0, 0, 0}, req.path.string() + " (requested spacing)");

    if (!req.series.empty() && format != "dicom" && format != "dcm")
        throw Error(req.path.string() + ": --series picks a DICOM series; this is " + format);
    if (req.keepTilt && format != "dicom" && format != "dcm")
        throw Error(req.path.string() + ": --keep-tilt keeps a DICOM series' gantry tilt; this is " + format);
    if (req.frame && format != "nifti" && format != "nii")
        throw Error(req.path.string() + ": --frame picks a volume of a 4-D NIfTI file; this is " + format);
    if (format == "vdb") {
        if (req.spacing)
            throw Error(req.path.string() +
                        ": a VDB file carries its own transform; --spacing does not apply");
        // A clip widened out to leaf boundaries: a box ending inside a leaf
        // would split every constant tile it crosses into leaves (a level
        // set's interior: a disc of leaves per brick face).
        std::optional<openvdb::CoordBBox> leafClip = req.clip;
        if (leafClip && !leafClip->empty())
            leafClip = openvdb::CoordBBox(
                openvdb::Coord(leafClip->min().x() & ~7, leafClip->min().y() & ~7, leafClip->min().z() & ~7),
                openvdb::Coord(leafClip->max().x() | 7, leafClip->max().y() | 7, leafClip->max().z() | 7));
        openvdb::FloatGrid::Ptr grid =
            readVdb(req.path, req.gridName, req.replaceNonFinite, leafClip ? &*leafClip : nullptr);
        applyInside(*grid, req.inside);
        return grid;
    }

    // Dense formats with a clip read (or crop) leafAlignedBox of it.
    VoxelBox box;
    const auto clipIn = [&](const std::array<long long, 3>& extent) {
        box = leafAlignedBox({req.clip->min().x(), req.clip->min().y(), req.clip->min().z()},
                             {req.clip->max().x(), req.clip->max().y(), req.clip->max().z()}, extent);
    };
    DenseVolume v;
    if (format == "raw") {
        const RawLayout layout = rawLayoutOf(req);
        if (req.clip) {
            clipIn(layout.dims);
            v = readRawBox(req.path, layout, box.lo, box.dims, req.replaceNonFinite);
        } else if (isPlainRaw(req.path, layout)) {
            RawLayout stated = layout;
            if (req.spacing) stated.spacing = *req.spacing;
            openvdb::FloatGrid::Ptr grid =
                readInSlabs(req.path.string(), layout.dims, layout.type, req.replaceNonFinite, req.slabBytes,
                            [&](int z0, int n, float keep) {
                                return readRawBox(req.path, stated, {0, 0, z0},
                                                  {int(layout.dims[0]), int(layout.dims[1]), n}, keep);
                            });
            applyInside(*grid, req.inside);
            return grid;
        } else {
            v = readRaw(req.path, layout, req.replaceNonFinite);
        }
    } else if (format == "stanford") {
        const std::optional<fs::path> prefix = stanfordPrefix(req.path);
        v = readStanford(prefix ? *prefix : req.path, req.stanford, req.replaceNonFinite);
    } else if (format == "nrrd") {
        if (req.clip) {
            clipIn(readNrrdHeader(req.path).sizes);
            v = readNrrdBox(req.path, box.lo, box.dims, req.replaceNonFinite);
        } else if (const auto raw = nrrdRawData(req.path); raw && isPlainRaw(raw->file, raw->layout)) {
            const auto& d = raw->layout.dims;
            openvdb::FloatGrid::Ptr grid = readInSlabs(
                req.path.string(), d, raw->layout.type, req.replaceNonFinite, req.slabBytes,
                [&](int z0, int n, float keep) {
                    DenseVolume v = readNrrdBox(req.path, {0, 0, z0}, {int(d[0]), int(d[1]), n}, keep);
                    if (req.spacing) v.spacing = *req.spacing;
                    return v;
                });
            applyInside(*grid, req.inside);
            return grid;
        } else {
            v = readNrrd(req.path, req.replaceNonFinite);
        }
    } else if (format == "dicom" || format == "dcm") {
        v = readDicom(req.path, req.series, req.replaceNonFinite, req.keepTilt);
    } else if (format == "nifti" || format == "nii") {
        v = readNifti(req.path, req.frame, req.replaceNonFinite);
    } else if (format == "mha" || format == "mhd" || format == "metaimage") {
        v = readMetaImage(req.path, req.replaceNonFinite);
    } else if (format == "vti") {
        v = readVti(req.path, req.replaceNonFinite);
    } else if (format == "vtk") {
        v = readVtkLegacy(req.path, req.replaceNonFinite);
    } else if (format == "tiff") {
        v = readTiffStack(tiffFiles(req.path), req.spacing.value_or(std::array<double, 3>{1, 1, 1}),
                          req.replaceNonFinite);
    } else {
        throw Error(req.path.string() + ": unknown volume format '" + req.format + "'; formats: " + kFormats);
    }
    if (req.spacing) v.spacing = *req.spacing;
    checkAxes(v.axes, req.path.string());
    if (req.clip && format != "raw" && format != "nrrd") {
        clipIn({v.dims[0], v.dims[1], v.dims[2]});
        v = cropVolume(v, box.lo, box.dims);
    }
    openvdb::FloatGrid::Ptr grid = makeDensityGrid(v, openvdb::Coord(box.lo[0], box.lo[1], box.lo[2]));
    applyInside(*grid, req.inside);
    return grid;
}

openvdb::CoordBBox volumeDomain(const VolumeRequest& req)
{
    const std::string format = req.format.empty() ? volumeFormatFor(req.path) : lower(req.format);
    if (format == "raw") {
        const RawLayout layout = rawLayoutOf(req);
        checkedVoxelCount(layout.dims, bytesPerVoxel(layout.type), req.path.string());
        return openvdb::CoordBBox(
            openvdb::Coord(0),
            openvdb::Coord(int(layout.dims[0]) - 1, int(layout.dims[1]) - 1, int(layout.dims[2]) - 1));
    }
    if (format == "nrrd") {
        const NrrdHeader h = readNrrdHeader(req.path);
        checkedVoxelCount(h.sizes, bytesPerVoxel(h.type), req.path.string());
        return openvdb::CoordBBox(
            openvdb::Coord(0), openvdb::Coord(int(h.sizes[0]) - 1, int(h.sizes[1]) - 1, int(h.sizes[2]) - 1));
    }
    if (format == "vdb")
        if (const auto box = vdbActiveBox(req.path, req.gridName)) return *box;
    VolumeRequest whole = req;
    whole.clip.reset();
    return openVolume(whole)->evalActiveVoxelBoundingBox();
}

namespace {
constexpr const char* kInsideMeta = "isocut_inside";
}

bool insideBelow(const openvdb::GridBase& grid)
{
    const auto m = grid.getMetadata<openvdb::StringMetadata>(kInsideMeta);
    return m && m->value() == "below";
}

void applyInside(openvdb::FloatGrid& grid, const std::string& inside)
{
    if (!inside.empty() && inside != "above" && inside != "below")
        throw Error("inside '" + inside + "': expected \"above\" or \"below\" (or \"\" for the grid's own)");
    const bool held = insideBelow(grid);
    const bool want =
        inside.empty() ? held || grid.getGridClass() == openvdb::GRID_LEVEL_SET : inside == "below";
    if (want != held) {
        // Every value, active or not, tiles and background: inactive regions of a
        // level set (its interior tiles) must flip side with the band.
        // Leaves in parallel (every voxel of the buffer), then the tiles.
        using LeafT = openvdb::FloatTree::LeafNodeType;
        openvdb::tree::LeafManager<openvdb::FloatTree>(grid.tree()).foreach ([](LeafT& leaf, std::size_t) {
            float* v = leaf.buffer().data();
            for (openvdb::Index i = 0; i < LeafT::SIZE; ++i) v[i] = -v[i];
        });
        auto tiles = grid.tree().beginValueAll();
        tiles.setMaxDepth(tiles.getLeafDepth() - 1);
        for (; tiles; ++tiles) tiles.setValue(-*tiles);
        grid.tree().root().setBackground(-grid.background(), false);
    }
    if (want) {
        grid.insertMeta(kInsideMeta, openvdb::StringMetadata("below"));
        // Negated, it is no longer a signed distance that OpenVDB's level-set
        // tools could take at its word.
        grid.setGridClass(openvdb::GRID_UNKNOWN);
    } else {
        grid.removeMeta(kInsideMeta);
    }
}

std::string volumeFormatsHelp()
{
    return "Volume formats (inferred from the path unless --format names one):\n"
           "  raw       .raw .raw.gz .bin: headerless samples, x fastest; needs --dims X Y Z and --type\n"
           "            (" +
           voxelTypeNames() +
           "),\n"
           "            --endian little|big, --header-bytes N; gzip is detected. Dims and type may come\n"
           "            from a name like volume_256x256x113_uint16.raw\n"
           "  stanford  dir/CThead (or dir/CThead.*): slices dir/CThead.1 .. .N, 16-bit big-endian,\n"
           "            256x256 unless told, spacing 1 1 2 unless told\n"
           "  nrrd      .nrrd .nhdr: attached or detached header; raw, gzip or ascii encoding\n"
           "  tiff      .tif .tiff: multi-page TIFF, a directory of TIFFs, or a pattern dir/slice_*.tif\n"
           "            (pages in name order); single channel 8/16/32-bit or float\n"
           "  dicom     a directory of DICOM files, or one file of the series (through GDCM): slices\n"
           "            sorted by position, --series UID|INDEX (default: the file's, else the largest),\n"
           "            rescale applied (HU), world = the patient's LPS coordinates in mm; a gantry\n"
           "            tilt is refused unless --keep-tilt (kept as a sheared grid, not resampled)\n"
           "  nifti     .nii .nii.gz .hdr/.img: NIfTI-1/2 through niftilib; sform, else qform, as the\n"
           "            grid transform (RAS+ mm); scl_slope/inter applied; --frame N of a 4-D file\n"
           "  mha       .mha .mhd: MetaImage, attached or detached (.raw, .zraw) data, zlib; origin,\n"
           "            spacing and TransformMatrix become the grid transform\n"
           "  vti       .vti: VTK XML ImageData, ascii / base64 / appended data, zlib blocks; Origin,\n"
           "            Spacing, Direction kept\n"
           "  vtk       .vtk: legacy VTK STRUCTURED_POINTS, ASCII or BINARY scalars\n"
           "  vdb       .vdb: an OpenVDB float or double grid (--grid NAME; default \"density\", else\n"
           "            the first float grid), transform kept\n"
           "NaN/Inf voxels are refused unless --replace-nonfinite VALUE is given.\n";
}

}  // namespace isocut
