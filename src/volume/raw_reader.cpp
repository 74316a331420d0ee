#include "volume/raw_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/gzip.h"

#include <cctype>
#include <fstream>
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

bool isPlainRaw(const fs::path& path, const RawLayout& layout)
{
    const std::size_t bpv = bytesPerVoxel(layout.type);
    const std::size_t count = checkedVoxelCount(layout.dims, bpv, path.string());
    const std::uint64_t expected = layout.headerBytes + std::uint64_t(count) * bpv;
    if (endsWithGz(path) || fileSize(path) != expected) return false;
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[2] = {0, 0};
    in.read(reinterpret_cast<char*>(magic), 2);
    // Gzip under a plain name that happens to be the raw size: readRaw decides.
    return !hasGzipMagic(magic, std::size_t(in.gcount()));
}

DenseVolume readRawBox(const fs::path& path, const RawLayout& layout, const std::array<int, 3>& lo,
                       const std::array<int, 3>& dims, std::optional<float> replaceNonFinite)
{
    const std::string what = path.string();
    const std::size_t bpv = bytesPerVoxel(layout.type);
    (void)checkedVoxelCount(layout.dims, bpv, what);  // refuses an impossible layout before any read
    checkGeometry(layout.spacing, layout.origin, what);
    for (int a = 0; a < 3; ++a)
        if (lo[a] < 0 || dims[a] < 1 || lo[a] + dims[a] > layout.dims[std::size_t(a)])
            throw Error(what + ": the box of voxels to read passes the volume's " + dimsText(layout.dims));
    const bool plain = isPlainRaw(path, layout);
    std::ifstream in(path, std::ios::binary);
    if (!plain) {
        DenseVolume whole = readRaw(path, layout, replaceNonFinite);
        return cropVolume(whole, lo, dims);
    }
    DenseVolume v;
    v.dims = dims;
    v.spacing = layout.spacing;
    v.origin = layout.origin;
    v.source = what;
    v.values.resize(v.voxelCount());
    const auto nx = std::uint64_t(layout.dims[0]), ny = std::uint64_t(layout.dims[1]);
    // Whole rows of the file lie back to back, so a slice of the box is one
    // read (a seek and a read per row cost more than the decode on small
    // volumes); a narrower box reads row by row.
    const int rowsPerRead = std::uint64_t(dims[0]) == nx ? dims[1] : 1;
    std::vector<unsigned char> bytes(std::size_t(dims[0]) * std::size_t(rowsPerRead) * bpv);
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; j += rowsPerRead) {
            const std::uint64_t voxel =
                (std::uint64_t(lo[2] + k) * ny + std::uint64_t(lo[1] + j)) * nx + std::uint64_t(lo[0]);
            in.seekg(std::streamoff(layout.headerBytes + voxel * bpv));
            in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
            if (!in) throw Error(what + ": could not read voxel row at byte " + std::to_string(voxel * bpv));
            decodeVoxels(bytes.data(), std::size_t(dims[0]) * std::size_t(rowsPerRead), layout.type,
                         layout.order, v.values.data() + v.index(0, j, k));
        }
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
