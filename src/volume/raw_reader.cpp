#include "volume/raw_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/gzip.h"

#include <cctype>
#include <sstream>
#include <utility>

namespace isocut {

namespace fs = std::filesystem;

namespace {

bool endsWithGz(const fs::path& path)
{
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext == ".gz";
}

std::string dimsText(const std::array<long long, 3>& d)
{
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

DenseVolume decodeRawBytes(const unsigned char* data, std::size_t size, const RawLayout& layout,
                           const std::string& what)
{
    const std::size_t bpv = bytesPerVoxel(layout.type);
    const std::size_t count = checkedVoxelCount(layout.dims, bpv, what);
    checkGeometry(layout.spacing, layout.origin, what);
    const std::uint64_t need = layout.headerBytes + std::uint64_t(count) * bpv;
    if (size != need) {
        std::ostringstream os;
        os << what << ": holds " << size << " bytes, but " << dimsText(layout.dims) << " "
           << voxelTypeName(layout.type) << " voxels";
        if (layout.headerBytes) os << " after a " << layout.headerBytes << "-byte header";
        os << " need " << need << " bytes (" << (size < need ? "short by " : "longer by ")
           << (size < need ? need - size : size - need) << ")";
        throw Error(os.str());
    }
    DenseVolume v;
    v.dims = {int(layout.dims[0]), int(layout.dims[1]), int(layout.dims[2])};
    v.spacing = layout.spacing;
    v.origin = layout.origin;
    v.source = what;
    v.values.resize(count);
    decodeVoxels(data + layout.headerBytes, count, layout.type, layout.order, v.values.data());
    return v;
}

DenseVolume readRaw(const fs::path& path, const RawLayout& layout, std::optional<float> replaceNonFinite)
{
    const std::string what = path.string();
    // Check the layout before reading what may be a large file.
    const std::size_t count = checkedVoxelCount(layout.dims, bytesPerVoxel(layout.type), what);
    const std::uint64_t expected = layout.headerBytes + std::uint64_t(count) * bytesPerVoxel(layout.type);
    Bytes bytes = readFileBytes(path);
    bool inflated = false;
    if (endsWithGz(path)) {
        bytes = gunzip(bytes.data(), bytes.size(), what);
        inflated = true;
    } else if (hasGzipMagic(bytes.data(), bytes.size())) {
        // Compressed under a plain name, or raw samples that happen to start with
        // 1f 8b: whichever gives the expected size is the file.
        try {
            Bytes out = gunzip(bytes.data(), bytes.size(), what);
            if (out.size() == expected || bytes.size() != expected) {
                bytes = std::move(out);
                inflated = true;
            }
        } catch (const Error&) {
            if (bytes.size() != expected) throw;
        }
    }
    DenseVolume v =
        decodeRawBytes(bytes.data(), bytes.size(), layout, inflated ? what + " (decompressed)" : what);
    v.source = what;
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
