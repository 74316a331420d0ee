#include "volume/metaimage_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"
#include "volume/gzip.h"
#include "volume/header_text.h"
#include "volume/raw_reader.h"

#include <map>
#include <string>

namespace isocut {

namespace fs = std::filesystem;

namespace {

VoxelType metaType(const std::string& name, const std::string& where)
{
    static const std::map<std::string, VoxelType> types{
        {"MET_UCHAR", VoxelType::U8},  {"MET_CHAR", VoxelType::I8},   {"MET_USHORT", VoxelType::U16},
        {"MET_SHORT", VoxelType::I16}, {"MET_UINT", VoxelType::U32},  {"MET_INT", VoxelType::I32},
        {"MET_FLOAT", VoxelType::F32}, {"MET_DOUBLE", VoxelType::F64}};
    const auto it = types.find(name);
    if (it == types.end())
        throw Error(where + ": element type '" + name +
                    "' is not read (MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, "
                    "MET_FLOAT, MET_DOUBLE)");
    return it->second;
}

bool metaBool(const std::string& value, const std::string& where)
{
    const std::string v = lowerText(value);
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw Error(where + ": '" + value + "' is not True or False");
}

}  // namespace

MetaImageHeader parseMetaImageHeader(const fs::path& path, const unsigned char* data, std::size_t size)
{
    const std::string file = path.string();
    MetaImageHeader h;
    bool haveNDims = false, haveDims = false, haveType = false, haveData = false, haveSpacing = false;
    std::size_t pos = 0;
    int line = 0;
    while (!haveData) {
        if (pos >= size)
            throw Error(file +
                        ": the MetaImage header ends without ElementDataFile (it must be the last key)");
        std::size_t end = pos;
        while (end < size && data[end] != '\n') ++end;
        const std::string text(reinterpret_cast<const char*>(data) + pos, end - pos);
        pos = end < size ? end + 1 : end;
        ++line;
        if (text.find('\0') != std::string::npos)
            throw Error(file + ":" + std::to_string(line) +
                        ": binary bytes in the header (not a MetaImage file?)");
        const std::string t = trimText(text);
        if (t.empty()) continue;
        const std::size_t eq = t.find('=');
        if (eq == std::string::npos)
            throw Error(file + ":" + std::to_string(line) + ": expected 'Key = Value', found '" +
                        t.substr(0, 60) + "'");
        const std::string key = trimText(t.substr(0, eq));
        const std::string value = trimText(t.substr(eq + 1));
        const std::string where = file + ":" + std::to_string(line) + ": " + key;
        const std::string k = lowerText(key);
        if (k == "objecttype") {
            if (lowerText(value) != "image")
                throw Error(where + ": object type '" + value + "' is not an Image");
        } else if (k == "ndims") {
            const long long n = parseIntegerText(value, where);
            if (n != 3) throw Error(where + ": " + value + " dimensions; only 3-D volumes are read");
            haveNDims = true;
        } else if (k == "dimsize") {
            const auto d = integersText(value, 3, where);
            for (int a = 0; a < 3; ++a) {
                if (d[a] < 1)
                    throw Error(where + ": size " + std::to_string(d[a]) + " of axis " + "xyz"[a] +
                                "; every size must be at least 1");
                h.dims[a] = d[a];
            }
            haveDims = true;
        } else if (k == "elementtype") {
            h.type = metaType(value, where);
            haveType = true;
        } else if (k == "elementnumberofchannels") {
            if (parseIntegerText(value, where) != 1)
                throw Error(where + ": " + value + " channels; only scalar (1-channel) images are read");
        } else if (k == "elementspacing" || (k == "elementsize" && !haveSpacing)) {
            const auto s = realsText(value, 3, where);
            for (int a = 0; a < 3; ++a) h.spacing[a] = s[a];
            checkGeometry(h.spacing, h.origin, where);
            if (k == "elementspacing") haveSpacing = true;
        } else if (k == "offset" || k == "position" || k == "origin") {
            const auto o = realsText(value, 3, where);
            for (int a = 0; a < 3; ++a) h.origin[a] = o[a];
        } else if (k == "transformmatrix" || k == "rotation" || k == "orientation") {
            const auto m = realsText(value, 9, where);
            for (int a = 0; a < 3; ++a)
                for (int c = 0; c < 3; ++c) h.axes[a][c] = m[3 * a + c];
            checkAxes(h.axes, where);
        } else if (k == "elementbyteordermsb" || k == "binarydatabyteordermsb") {
            h.order = metaBool(value, where) ? ByteOrder::Big : ByteOrder::Little;
        } else if (k == "binarydata") {
            if (!metaBool(value, where)) throw Error(where + ": ASCII MetaImage data is not read");
        } else if (k == "compresseddata") {
            h.compressed = metaBool(value, where);
        } else if (k == "headersize") {
            h.headerSize = parseIntegerText(value, where);
            if (h.headerSize < -1) throw Error(where + ": must be -1 or at least 0, is " + value);
        } else if (k == "elementdatafile") {
            const std::vector<std::string> w = splitWords(value);
            if (w.empty()) throw Error(where + ": no data file named");
            if (lowerText(w[0]) == "local") {
                h.dataOffset = pos;
            } else if (lowerText(w[0]) == "list" || w.size() > 1 || value.find('%') != std::string::npos) {
                throw Error(where + ": '" + value +
                            "': only LOCAL or a single data file is read (no LIST or "
                            "file patterns)");
            } else {
                const fs::path p(value);
                h.dataFile = p.is_absolute() ? p : path.parent_path() / p;
            }
            haveData = true;
        }
        // Other keys (Comment, AnatomicalOrientation, CenterOfRotation, ...) do not change the samples.
    }
    const std::string where = file + ":" + std::to_string(line);
    if (!haveNDims) throw Error(where + ": the header has no NDims");
    if (!haveDims) throw Error(where + ": the header has no DimSize");
    if (!haveType) throw Error(where + ": the header has no ElementType");
    if (h.headerSize == -1 && h.compressed)
        throw Error(where + ": HeaderSize -1 (data at the end) does not go with CompressedData");
    checkGeometry(h.spacing, h.origin, file);
    return h;
}

DenseVolume readMetaImage(const fs::path& path, std::optional<float> replaceNonFinite)
{
    Bytes bytes = readFileBytes(path);
    const MetaImageHeader h = parseMetaImageHeader(path, bytes.data(), bytes.size());
    std::string what = path.string();
    std::size_t begin = h.dataOffset;
    if (!h.dataFile.empty()) {
        try {
            bytes = readFileBytes(h.dataFile);
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (the data file of " + path.string() + ")");
        }
        what = h.dataFile.string() + " (data of " + path.string() + ")";
        begin = 0;
    }
    const unsigned char* data = bytes.data() + begin;
    std::size_t size = bytes.size() - begin;
    Bytes inflated;
    if (h.compressed) {
        inflated = gunzip(data, size, what);
        data = inflated.data();
        size = inflated.size();
        what += " (decompressed)";
    }
    const std::size_t voxelBytes =
        checkedVoxelCount(h.dims, bytesPerVoxel(h.type), what) * bytesPerVoxel(h.type);
    std::size_t skip = 0;
    if (h.headerSize == -1)
        skip = size >= voxelBytes ? size - voxelBytes : 0;
    else
        skip = std::size_t(h.headerSize);
    if (skip > size)
        throw Error(what + ": HeaderSize is " + std::to_string(skip) + " but the data holds only " +
                    std::to_string(size) + " bytes");
    RawLayout layout;
    layout.dims = h.dims;
    layout.type = h.type;
    layout.order = h.order;
    DenseVolume v = decodeRawBytes(data + skip, size - skip, layout, what);
    v.spacing = h.spacing;
    v.origin = h.origin;
    v.axes = h.axes;
    v.source = path.string();
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
