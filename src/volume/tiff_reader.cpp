#include "volume/tiff_reader.h"

#include "util/error.h"
#include "volume/geometry_check.h"
#include "volume/voxel_type.h"

#include <OpenImageIO/imageio.h>

#include <fnmatch.h>

#include <algorithm>
#include <cctype>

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

// The voxel type OIIO hands back for pixels of base type t, when we decode them
// ourselves; floating types are converted to float by OIIO without scaling.
std::optional<VoxelType> integerVoxelType(OIIO::TypeDesc t)
{
    switch (t.basetype) {
    case OIIO::TypeDesc::UINT8:
        return VoxelType::U8;
    case OIIO::TypeDesc::INT8:
        return VoxelType::I8;
    case OIIO::TypeDesc::UINT16:
        return VoxelType::U16;
    case OIIO::TypeDesc::INT16:
        return VoxelType::I16;
    case OIIO::TypeDesc::UINT32:
        return VoxelType::U32;
    case OIIO::TypeDesc::INT32:
        return VoxelType::I32;
    default:
        return std::nullopt;
    }
}

bool isFloating(OIIO::TypeDesc t)
{
    return t.basetype == OIIO::TypeDesc::HALF || t.basetype == OIIO::TypeDesc::FLOAT ||
           t.basetype == OIIO::TypeDesc::DOUBLE;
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
    int width = 0, height = 0, slices = 0;
    std::vector<unsigned char> buffer;
    for (const fs::path& file : files) {
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) throw Error(file.string() + ": no such file");
        auto in = OIIO::ImageInput::open(file.string());
        if (!in) throw Error(file.string() + ": cannot read as an image: " + OIIO::geterror());
        for (int sub = 0; in->seek_subimage(sub, 0); ++sub) {
            const OIIO::ImageSpec& spec = in->spec();
            const std::string page = file.string() + " page " + std::to_string(sub + 1);
            if (spec.nchannels != 1)
                throw Error(page + ": has " + std::to_string(spec.nchannels) +
                            " channels; a volume slice must have one");
            if (slices == 0) {
                width = spec.width;
                height = spec.height;
            } else if (spec.width != width || spec.height != height) {
                throw Error(page + ": is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                            " but the first page is " + std::to_string(width) + "x" + std::to_string(height));
            }
            const int depth = std::max(1, spec.depth);
            const std::size_t n = std::size_t(width) * height * depth;
            const std::size_t offset = std::size_t(width) * height * slices;
            checkedVoxelCount({width, height, (long long)slices + depth}, 4, what);
            v.values.resize(offset + n);
            float* dst = v.values.data() + offset;
            const std::optional<VoxelType> it = integerVoxelType(spec.format);
            bool ok = false;
            if (it) {
                buffer.resize(n * bytesPerVoxel(*it));
                ok = in->read_image(sub, 0, 0, 1, spec.format, buffer.data());
                if (ok) decodeVoxels(buffer.data(), n, *it, nativeByteOrder(), dst);
            } else if (isFloating(spec.format)) {
                ok = in->read_image(sub, 0, 0, 1, OIIO::TypeDesc::FLOAT, dst);
            } else {
                throw Error(page + ": pixel type " + std::string(spec.format.c_str()) +
                            " is not supported (8/16/32-bit integers, half, float, double are)");
            }
            if (!ok) throw Error(page + ": read failed: " + in->geterror());
            slices += depth;
        }
    }
    if (slices == 0) throw Error(what + ": holds no image");
    v.dims = {width, height, slices};
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
