#include "volume/stanford_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace isocut {

namespace fs = std::filesystem;

namespace {

bool isRegularFile(const fs::path& p)
{
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

bool allDigits(const std::string& s)
{
    if (s.empty() || s.size() > 9) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}

// The highest n for which prefix.n exists (0 when none does).
int highestSliceNumber(const fs::path& prefix)
{
    const fs::path dir = prefix.parent_path().empty() ? fs::path(".") : prefix.parent_path();
    const std::string stem = prefix.filename().string() + ".";
    int highest = 0;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
        const std::string num = name.substr(stem.size());
        if (allDigits(num)) highest = std::max(highest, std::stoi(num));
    }
    return highest;
}

int countSlices(const fs::path& prefix)
{
    int n = 0;
    while (isRegularFile(stanfordSlicePath(prefix, n + 1))) ++n;
    if (n == 0)
        throw Error(stanfordSlicePath(prefix, 1).string() + ": no such file (first slice of " +
                    prefix.string() + ".1, .2, ...)");
    const int highest = highestSliceNumber(prefix);
    if (highest > n)
        throw Error(stanfordSlicePath(prefix, n + 1).string() + ": missing slice " + std::to_string(n + 1) +
                    " (slices exist up to " + stanfordSlicePath(prefix, highest).filename().string() + ")");
    return n;
}

}  // namespace

fs::path stanfordSlicePath(const fs::path& prefix, int n)
{
    return fs::path(prefix.string() + "." + std::to_string(n));
}

std::optional<fs::path> stanfordPrefix(const fs::path& path)
{
    const std::string s = path.string();
    std::optional<fs::path> candidate;
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".*") == 0) {
        candidate = fs::path(s.substr(0, s.size() - 2));
    } else {
        const std::string ext = path.extension().string();
        if (ext.size() > 1 && allDigits(ext.substr(1)))
            candidate = path.parent_path() / path.stem();
        else
            candidate = path;
    }
    if (isRegularFile(stanfordSlicePath(*candidate, 1))) return candidate;
    return std::nullopt;
}

DenseVolume readStanford(const fs::path& prefix, const StanfordLayout& layout,
                         std::optional<float> replaceNonFinite)
{
    const int slices = layout.slices > 0 ? layout.slices : countSlices(prefix);
    const std::string what = prefix.string() + ".*";
    const std::size_t bpv = bytesPerVoxel(layout.type);
    const std::size_t count = checkedVoxelCount({layout.width, layout.height, slices}, bpv, what);
    const std::size_t perSlice = std::size_t(layout.width) * layout.height;
    const std::uint64_t sliceBytes = std::uint64_t(perSlice) * bpv;
    checkGeometry(layout.spacing, {0, 0, 0}, what);

    DenseVolume v;
    v.dims = {layout.width, layout.height, slices};
    v.spacing = layout.spacing;
    v.source = what;
    v.values.resize(count);
    Bytes buffer(sliceBytes);
    for (int k = 0; k < slices; ++k) {
        const fs::path file = stanfordSlicePath(prefix, k + 1);
        const std::uint64_t size = fileSize(file);  // names a missing slice
        if (size != sliceBytes)
            throw Error(file.string() + ": holds " + std::to_string(size) + " bytes, but a " +
                        std::to_string(layout.width) + "x" + std::to_string(layout.height) + " " +
                        voxelTypeName(layout.type) + " slice needs " + std::to_string(sliceBytes) + " bytes");
        std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.c_str(), "rb"), &std::fclose);
        if (!f) throw Error(file.string() + ": cannot open: " + std::strerror(errno));
        if (std::fread(buffer.data(), 1, sliceBytes, f.get()) != sliceBytes)
            throw Error(file.string() + ": read failed");
        decodeVoxels(buffer.data(), perSlice, layout.type, layout.order, v.values.data() + k * perSlice);
    }
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
