#include "volume/nifti_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"

#include <nifti2_io.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

namespace isocut {

namespace fs = std::filesystem;

namespace {

struct ImageFree {
    void operator()(nifti_image* p) const { nifti_image_free(p); }
};
using ImagePtr = std::unique_ptr<nifti_image, ImageFree>;

// niftilib keeps its debug level and messages global; isocut says what went
// wrong itself, so the library stays quiet.
void quietNifti()
{
    static std::once_flag once;
    std::call_once(once, [] { nifti_set_debug_level(0); });
}

// The header as it is in the file (niftilib's checks off), for what niftilib
// would refuse silently or repair: a missing magic, sizes < 1 (which it reads
// as 1). Throws isocut::Error saying what is wrong; returns when nothing is.
void checkRawHeader(const std::string& file, const char* name)
{
    int version = 0;
    void* raw = nifti_read_header(name, &version, 0);
    if (!raw)
        throw Error(file + ": not a NIfTI-1 or NIfTI-2 header (too short, no 'n+1'/'ni1'/'n+2' magic, or "
                           "unreadable)");
    long long dim[8];
    bool magic = false;
    if (version == 2) {
        const auto* h = static_cast<nifti_2_header*>(raw);
        for (int a = 0; a < 8; ++a) dim[a] = h->dim[a];
        magic = std::memcmp(h->magic, "n+2", 4) == 0 || std::memcmp(h->magic, "ni2", 4) == 0;
    } else {
        const auto* h = static_cast<nifti_1_header*>(raw);
        for (int a = 0; a < 8; ++a) dim[a] = h->dim[a];
        magic = std::memcmp(h->magic, "n+1", 4) == 0 || std::memcmp(h->magic, "ni1", 4) == 0;
    }
    std::free(raw);
    // Unswapped: a header of the other byte order shows dim[0] out of 1 .. 7.
    if (dim[0] < 1 || dim[0] > 7) {
        for (long long& d : dim) {
            if (version == 2) {
                auto u = std::uint64_t(d), r = std::uint64_t(0);
                for (int k = 0; k < 8; ++k, u >>= 8) r = (r << 8) | (u & 0xff);
                d = (long long)r;
            } else {
                const auto u = std::uint16_t(d);
                d = std::int16_t(std::uint16_t((u >> 8) | (u << 8)));
            }
        }
    }
    if (!magic) throw Error(file + ": not a NIfTI-1 or NIfTI-2 header (no 'n+1'/'ni1'/'n+2'/'ni2' magic)");
    if (dim[0] < 1 || dim[0] > 7)
        throw Error(file + ": dim[0] (the number of dimensions) is " + std::to_string(dim[0]) +
                    "; it must be 1 .. 7");
    for (int a = 1; a <= dim[0]; ++a)
        if (dim[a] < 1)
            throw Error(file + ": dim[" + std::to_string(a) + "] is " + std::to_string(dim[a]) +
                        "; every size must be at least 1");
}

// nifti datatype → a float decoder of native-order samples (niftilib swaps).
template <class T> void widen(const void* src, std::size_t n, float* dst)
{
    const T* s = static_cast<const T*>(src);
    for (std::size_t i = 0; i < n; ++i) dst[i] = float(s[i]);
}

void decodeNative(int datatype, const void* src, std::size_t n, float* dst, const std::string& file)
{
    switch (datatype) {
    case DT_UINT8:
        return widen<std::uint8_t>(src, n, dst);
    case DT_INT8:
        return widen<std::int8_t>(src, n, dst);
    case DT_UINT16:
        return widen<std::uint16_t>(src, n, dst);
    case DT_INT16:
        return widen<std::int16_t>(src, n, dst);
    case DT_UINT32:
        return widen<std::uint32_t>(src, n, dst);
    case DT_INT32:
        return widen<std::int32_t>(src, n, dst);
    case DT_FLOAT32:
        return widen<float>(src, n, dst);
    case DT_FLOAT64:
        return widen<double>(src, n, dst);
    default:
        throw Error(file + ": datatype " + std::to_string(datatype) + " (" + nifti_datatype_string(datatype) +
                    ") is not read (uint8, int8, uint16, int16, uint32, int32, float32, float64)");
    }
}

}  // namespace

DenseVolume readNifti(const fs::path& path, std::optional<long long> frame,
                      std::optional<float> replaceNonFinite)
{
    quietNifti();
    const std::string file = path.string();
    (void)fileSize(path);  // the usual messages for a missing file or a directory
    checkRawHeader(file, file.c_str());
    ImagePtr nim(nifti_image_read(file.c_str(), 0));
    if (!nim)
        throw Error(file +
                    ": niftilib refuses the NIfTI header (inconsistent fields, or the data file is missing)");

    const long long ndim = nim->dim[0];
    if (ndim < 3)
        throw Error(file + ": a " + std::to_string(ndim) +
                    "-D image; isocut reads 3-D volumes (or 4-D frames)");
    for (int a = 5; a <= ndim; ++a)
        if (nim->dim[a] > 1)
            throw Error(file + ": dim[" + std::to_string(a) + "] is " + std::to_string(nim->dim[a]) +
                        "; only 3-D volumes and 4-D series of them are read");
    const long long frames = ndim >= 4 ? nim->dim[4] : 1;
    long long t = 0;
    if (frame) {
        if (*frame < 0 || *frame >= frames)
            throw Error(file + ": frame " + std::to_string(*frame) + " is out of range: the file holds " +
                        std::to_string(frames) + " volume" + (frames == 1 ? "" : "s") + " (0 .. " +
                        std::to_string(frames - 1) + ")");
        t = *frame;
    } else if (frames > 1) {
        throw Error(file + ": a 4-D file of " + std::to_string(frames) +
                    " volumes; pick one with --frame N (0 .. " + std::to_string(frames - 1) + ")");
    }
    // Check the datatype before reading the data.
    float probe = 0;
    if (nim->datatype != DT_UINT8 && nim->datatype != DT_INT8 && nim->datatype != DT_UINT16 &&
        nim->datatype != DT_INT16 && nim->datatype != DT_UINT32 && nim->datatype != DT_INT32 &&
        nim->datatype != DT_FLOAT32 && nim->datatype != DT_FLOAT64)
        decodeNative(nim->datatype, nullptr, 0, &probe, file);

    const std::array<long long, 3> dims{nim->dim[1], nim->dim[2], nim->dim[3]};
    const std::size_t count = checkedVoxelCount(dims, std::size_t(nim->nbyper), file);

    // Data cut short: for an uncompressed data file the size says so up front
    // (with both numbers); niftilib's own read reports it for gzip.
    const std::size_t total = std::size_t(nim->nvox) * std::size_t(nim->nbyper);
    const std::string dataFile = nim->iname ? nim->iname : file;
    const bool gz = dataFile.size() > 3 && dataFile.compare(dataFile.size() - 3, 3, ".gz") == 0;
    if (!gz) {
        const std::uint64_t have = fileSize(dataFile);
        const std::uint64_t need = std::uint64_t(nim->iname_offset) + total;
        if (have < need)
            throw Error(dataFile + ": holds " + std::to_string(have) + " bytes; the header needs " +
                        std::to_string(need) + " (" + std::to_string(nim->nvox) + " voxels of " +
                        std::to_string(nim->nbyper) + " bytes from offset " +
                        std::to_string(nim->iname_offset) + "): the data is cut short");
    }
    if (nifti_image_load(nim.get()) != 0 || !nim->data)
        throw Error(dataFile + ": the image data is cut short or unreadable (" + std::to_string(nim->nvox) +
                    " voxels of " + std::to_string(nim->nbyper) + " bytes from offset " +
                    std::to_string(nim->iname_offset) + ")");
    const auto* data =
        static_cast<const unsigned char*>(nim->data) + std::size_t(t) * count * std::size_t(nim->nbyper);
    DenseVolume v;
    v.dims = {int(dims[0]), int(dims[1]), int(dims[2])};
    v.values.resize(count);
    decodeNative(nim->datatype, data, count, v.values.data(), file);

    const double slope = nim->scl_slope, inter = nim->scl_inter;
    if (std::isfinite(slope) && slope != 0 && std::isfinite(inter) && !(slope == 1 && inter == 0))
        for (float& x : v.values) x = float(double(x) * slope + inter);

    // Geometry: sform, else qform (niftilib folds quaternion, qfac and pixdim
    // into qto_xyz), else pixdim.
    if (nim->sform_code > 0 || nim->qform_code > 0) {
        const nifti_dmat44& m = nim->sform_code > 0 ? nim->sto_xyz : nim->qto_xyz;
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) v.axes[a][c] = m.m[c][a];
        for (int c = 0; c < 3; ++c) v.origin[c] = m.m[c][3];
        v.spacing = splitSpacing(v.axes, file + (nim->sform_code > 0 ? " (sform)" : " (qform)"));
    } else {
        for (int a = 0; a < 3; ++a) v.spacing[a] = std::abs(double(nim->pixdim[a + 1]));
        for (int a = 0; a < 3; ++a)
            if (!(v.spacing[a] > 0)) v.spacing[a] = 1.0;  // pixdim unset: unit voxels, as niftilib's method 1
    }
    checkGeometry(v.spacing, v.origin, file);
    checkAxes(v.axes, file);
    v.source = file;
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
