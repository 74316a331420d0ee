#include "volume/tiff_reader.h"

#include "util/error.h"
#include "volume/geometry_check.h"
#include "volume/voxel_type.h"

#include <tiffio.h>

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

namespace isocut {

namespace fs = std::filesystem;

namespace {

bool hasWildcard(const std::string& s)
{
    return s.find_first_of("*?[") != std::string::npos;
}

bool isTiffName(const fs::path& p)
{
    std::string ext = p.extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext == ".tif" || ext == ".tiff";
}

// IEEE half to float, exactly (every half is a float).
float halfToFloat(std::uint16_t h)
{
    const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16;
    std::uint32_t exp = (h >> 10) & 0x1fu, man = h & 0x3ffu, bits;
    if (exp == 0x1f) {
        bits = sign | 0x7f800000u | (man << 13);  // Inf, NaN
    } else if (exp != 0) {
        bits = sign | ((exp + 112u) << 23) | (man << 13);
    } else if (man == 0) {
        bits = sign;  // +-0
    } else {          // subnormal: normalise
        exp = 113;
        while (!(man & 0x400u)) {
            man <<= 1;
            --exp;
        }
        bits = sign | (exp << 23) | ((man & 0x3ffu) << 13);
    }
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

// A page's samples as libtiff decodes them (native byte order): a voxel type
// decodeVoxels reads (integers keep their values), or IEEE half.
struct SampleType {
    VoxelType type = VoxelType::F32;
    bool half = false;
};

std::optional<SampleType> sampleOf(std::uint16_t format, std::uint16_t bits)
{
    if (format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_VOID) {
        if (bits == 8) return SampleType{VoxelType::U8};
        if (bits == 16) return SampleType{VoxelType::U16};
        if (bits == 32) return SampleType{VoxelType::U32};
    } else if (format == SAMPLEFORMAT_INT) {
        if (bits == 8) return SampleType{VoxelType::I8};
        if (bits == 16) return SampleType{VoxelType::I16};
        if (bits == 32) return SampleType{VoxelType::I32};
    } else if (format == SAMPLEFORMAT_IEEEFP) {
        if (bits == 16) return SampleType{VoxelType::F32, true};
        if (bits == 32) return SampleType{VoxelType::F32};
        if (bits == 64) return SampleType{VoxelType::F64};
    }
    return std::nullopt;
}

void toFloat(const unsigned char* src, std::size_t n, SampleType s, float* dst)
{
    if (!s.half) return decodeVoxels(src, n, s.type, nativeByteOrder(), dst);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t h;
        std::memcpy(&h, src + 2 * i, 2);
        dst[i] = halfToFloat(h);
    }
}

std::string describeSample(std::uint16_t format, std::uint16_t bits)
{
    const char* kind = format == SAMPLEFORMAT_INT                                   ? "signed integer"
                       : format == SAMPLEFORMAT_IEEEFP                              ? "floating-point"
                       : format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_VOID ? "unsigned integer"
                                                                                    : "complex or unknown";
    return std::to_string(bits) + "-bit " + kind;
}

// libtiff's messages for one open file, kept for the error that names it
// (per file, not libtiff's process-wide handlers; warnings are dropped).
struct TiffMessages {
    std::string last;
    static int error(TIFF*, void* self, const char* module, const char* fmt, va_list ap)
    {
        char buf[512];
        std::vsnprintf(buf, sizeof buf, fmt, ap);
        static_cast<TiffMessages*>(self)->last = (module ? std::string(module) + ": " : std::string()) + buf;
        return 1;
    }
    static int warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }
};

struct TiffCloser {
    void operator()(TIFF* t) const { TIFFClose(t); }
};

// Reads the current page's samples (one channel, width x height) into dst, in
// rows top first, whether the file stores strips or tiles.
bool readPage(TIFF* tif, std::uint32_t width, std::uint32_t height, std::size_t bytes,
              std::vector<unsigned char>& dst)
{
    const std::size_t rowBytes = std::size_t(width) * bytes;
    dst.resize(rowBytes * height);  // every byte is read into below, or the page fails
    if (TIFFIsTiled(tif)) {
        std::uint32_t tw = 0, th = 0;
        TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
        TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
        if (tw == 0 || th == 0) return false;
        std::vector<unsigned char> tile(std::size_t(TIFFTileSize(tif)));
        if (tile.size() < std::size_t(tw) * th * bytes) return false;
        for (std::uint32_t y = 0; y < height; y += th)
            for (std::uint32_t x = 0; x < width; x += tw) {
                if (TIFFReadTile(tif, tile.data(), x, y, 0, 0) < 0) return false;
                const std::uint32_t cols = std::min(tw, width - x), rows = std::min(th, height - y);
                for (std::uint32_t r = 0; r < rows; ++r)
                    std::memcpy(dst.data() + (y + r) * rowBytes + x * bytes,
                                tile.data() + std::size_t(r) * tw * bytes, cols * bytes);
            }
        return true;
    }
    std::uint32_t rowsPerStrip = 0;
    TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rowsPerStrip);
    rowsPerStrip = std::min(std::max<std::uint32_t>(rowsPerStrip, 1), height);
    for (std::uint32_t y = 0; y < height; y += rowsPerStrip) {
        const std::uint32_t rows = std::min(rowsPerStrip, height - y);
        const tmsize_t want = tmsize_t(rows * rowBytes);
        const tmsize_t got =
            TIFFReadEncodedStrip(tif, TIFFComputeStrip(tif, y, 0), dst.data() + y * rowBytes, want);
        if (got < want) return false;
    }
    return true;
}

}  // namespace

bool naturalLess(const std::string& a, const std::string& b)
{
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
            std::size_t ie = i, je = j;
            while (ie < a.size() && std::isdigit((unsigned char)a[ie])) ++ie;
            while (je < b.size() && std::isdigit((unsigned char)b[je])) ++je;
            // Compare the digit runs as numbers: strip leading zeros, then length, then digits.
            std::size_t is = i, js = j;
            while (is + 1 < ie && a[is] == '0') ++is;
            while (js + 1 < je && b[js] == '0') ++js;
            if (ie - is != je - js) return ie - is < je - js;
            const int c = a.compare(is, ie - is, b, js, je - js);
            if (c != 0) return c < 0;
            i = ie;
            j = je;
        } else {
            if (a[i] != b[j]) return a[i] < b[j];
            ++i;
            ++j;
        }
    }
    if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
    return a < b;  // same up to digit-run padding: any fixed order
}

std::vector<fs::path> tiffFiles(const fs::path& path)
{
    std::vector<fs::path> files;
    std::error_code ec;
    const std::string name = path.filename().string();
    if (fs::is_directory(path, ec)) {
        for (const auto& e : fs::directory_iterator(path, ec))
            if (e.is_regular_file() && isTiffName(e.path())) files.push_back(e.path());
        if (files.empty()) throw Error(path.string() + ": directory holds no .tif/.tiff files");
    } else if (hasWildcard(name)) {
        const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.is_regular_file() && fnmatch(name.c_str(), e.path().filename().c_str(), 0) == 0)
                files.push_back(path.parent_path() / e.path().filename());
        if (files.empty()) throw Error(path.string() + ": no file matches the pattern");
    } else {
        return {path};
    }
    std::sort(files.begin(), files.end(),
              [](const fs::path& a, const fs::path& b) { return naturalLess(a.filename(), b.filename()); });
    return files;
}

DenseVolume readTiffStack(const std::vector<fs::path>& files, const std::array<double, 3>& spacing,
                          std::optional<float> replaceNonFinite)
{
    if (files.empty()) throw Error("TIFF stack: no files given");
    const std::string what = files.size() == 1 ? files[0].string()
                                               : files[0].string() + " .. " + files.back().string() + " (" +
                                                     std::to_string(files.size()) + " files)";
    checkGeometry(spacing, {0, 0, 0}, what);
    DenseVolume v;
    v.spacing = spacing;
    v.source = what;
    std::uint32_t width = 0, height = 0;
    long long slices = 0;
    std::vector<unsigned char> buffer;
    for (const fs::path& file : files) {
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) throw Error(file.string() + ": no such file");
        TiffMessages messages;
        std::unique_ptr<TIFFOpenOptions, void (*)(TIFFOpenOptions*)> options(TIFFOpenOptionsAlloc(),
                                                                             TIFFOpenOptionsFree);
        TIFFOpenOptionsSetErrorHandlerExtR(options.get(), &TiffMessages::error, &messages);
        TIFFOpenOptionsSetWarningHandlerExtR(options.get(), &TiffMessages::warning, &messages);
        std::unique_ptr<TIFF, TiffCloser> tif(TIFFOpenExt(file.c_str(), "r", options.get()));
        if (!tif) throw Error(file.string() + ": cannot read as a TIFF: " + messages.last);
        int sub = 0;
        do {
            const std::string page = file.string() + " page " + std::to_string(sub + 1);
            std::uint32_t w = 0, h = 0, depth = 1;
            std::uint16_t channels = 1, bits = 1, format = SAMPLEFORMAT_UINT,
                          photometric = PHOTOMETRIC_MINISBLACK;
            if (!TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w) ||
                !TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h))
                throw Error(page + ": has no width or height: " + messages.last);
            TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &channels);
            TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
            TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
            TIFFGetFieldDefaulted(tif.get(), TIFFTAG_IMAGEDEPTH, &depth);
            TIFFGetField(tif.get(), TIFFTAG_PHOTOMETRIC, &photometric);
            if (channels != 1)
                throw Error(page + ": has " + std::to_string(channels) +
                            " channels; a volume slice must have one");
            if (photometric == PHOTOMETRIC_PALETTE)
                throw Error(page + ": is a palette image; a volume slice must be one grey channel");
            if (depth != 1)
                throw Error(page + ": is a " + std::to_string(depth) +
                            "-deep TIFF volume; each page must be one slice");
            const std::optional<SampleType> sample = sampleOf(format, bits);
            if (!sample)
                throw Error(page + ": pixel type " + describeSample(format, bits) +
                            " is not supported (8/16/32-bit integers, half, float, double are)");
            if (slices == 0) {
                width = w;
                height = h;
            } else if (w != width || h != height) {
                throw Error(page + ": is " + std::to_string(w) + "x" + std::to_string(h) +
                            " but the first page is " + std::to_string(width) + "x" + std::to_string(height));
            }
            checkedVoxelCount({(long long)width, (long long)height, slices + 1}, 4, what);
            const std::size_t n = std::size_t(width) * height;
            if (!readPage(tif.get(), width, height, bits / 8, buffer))
                throw Error(page +
                            ": read failed: " + (messages.last.empty() ? "truncated data" : messages.last));
            v.values.resize(std::size_t(slices + 1) * n);
            toFloat(buffer.data(), n, *sample, v.values.data() + std::size_t(slices) * n);
            ++slices;
            ++sub;
        } while (TIFFReadDirectory(tif.get()));
    }
    if (slices == 0) throw Error(what + ": holds no image");
    v.dims = {int(width), int(height), int(slices)};
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
