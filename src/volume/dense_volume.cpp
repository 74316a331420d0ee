#include "volume/dense_volume.h"

#include "util/error.h"
#include "volume/value_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace isocut {

std::size_t checkedVoxelCount(const std::array<long long, 3>& dims, std::size_t bytesPerVoxel,
                              const std::string& what)
{
    for (int a = 0; a < 3; ++a) {
        if (dims[a] < 1) {
            std::ostringstream os;
            os << what << ": dimension "
               << "xyz"[a] << " is " << dims[a] << " (dims " << dims[0] << "x" << dims[1] << "x" << dims[2]
               << "); every dimension must be at least 1";
            throw Error(os.str());
        }
        if (dims[a] > std::numeric_limits<int>::max()) {
            std::ostringstream os;
            os << what << ": dimension "
               << "xyz"[a] << " = " << dims[a] << " is too large";
            throw Error(os.str());
        }
    }
    // Guard the product (and the byte count) against overflow; cap at 2^40 voxels.
    const unsigned long long cap = 1ull << 40;
    unsigned long long n = 1;
    for (int a = 0; a < 3; ++a) {
        n *= (unsigned long long)dims[a];
        if (n > cap) {
            std::ostringstream os;
            os << what << ": dims " << dims[0] << "x" << dims[1] << "x" << dims[2]
               << " overflow (more than 2^40 voxels)";
            throw Error(os.str());
        }
    }
    (void)bytesPerVoxel;
    return std::size_t(n);
}

NonFiniteReport findNonFinite(const DenseVolume& v)
{
    const float* p = v.values.data();
    const std::size_t n = v.values.size();
    const std::size_t bad = countNonFinite(p, n);
    NonFiniteReport r;
    r.count = bad;
    if (bad) {
        const std::size_t at =
            std::size_t(std::find_if(p, p + n, [](float x) { return !std::isfinite(x); }) - p);
        const std::size_t nx = v.dims[0], ny = v.dims[1];
        r.first = {int(at % nx), int((at / nx) % ny), int(at / (nx * ny))};
    }
    return r;
}

std::string nonFiniteMessage(const std::string& source, const NonFiniteReport& r)
{
    std::ostringstream os;
    os << source << ": " << r.count << " NaN/Inf voxel" << (r.count > 1 ? "s" : "") << ", the first at ("
       << r.first[0] << "," << r.first[1] << "," << r.first[2]
       << "); pass --replace-nonfinite VALUE to replace them";
    return os.str();
}

void handleNonFinite(DenseVolume& v, const float* replacement)
{
    const NonFiniteReport r = findNonFinite(v);
    if (r.count == 0) return;
    if (!replacement) throw Error(nonFiniteMessage(v.source, r));
    for (float& x : v.values)
        if (!std::isfinite(x)) x = *replacement;
}

MinMax valueRange(const DenseVolume& v)
{
    const float* p = v.values.data();
    const std::size_t n = v.values.size();
    const FiniteExtremes e = finiteExtremes(p, n);
    MinMax r{e.lo, e.hi};
    if (r.min > r.max) return {0, 0};
    // The scan in order keeps the first of equal extremes (std::min and
    // std::max keep the earlier), which matters only at zero: +0 or -0.
    if (r.min == 0.0f || r.max == 0.0f) {
        const float zero = *std::find(p, p + n, 0.0f);
        if (r.min == 0.0f) r.min = zero;
        if (r.max == 0.0f) r.max = zero;
    }
    return r;
}

DenseVolume cropVolume(const DenseVolume& v, const std::array<int, 3>& lo, const std::array<int, 3>& dims)
{
    for (int a = 0; a < 3; ++a)
        if (lo[a] < 0 || dims[a] < 0 || lo[a] + dims[a] > v.dims[a])
            throw Error(v.source + ": the box of voxels to read passes the volume's " +
                        std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" +
                        std::to_string(v.dims[2]));
    DenseVolume out;
    out.dims = dims;
    out.spacing = v.spacing;
    out.origin = v.origin;
    out.axes = v.axes;
    out.source = v.source;
    out.values.resize(out.voxelCount());
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) out.at(i, j, k) = v.at(lo[0] + i, lo[1] + j, lo[2] + k);
    return out;
}

VoxelBox leafAlignedBox(const std::array<int, 3>& min, const std::array<int, 3>& max,
                        const std::array<long long, 3>& extent)
{
    VoxelBox b;
    for (std::size_t a = 0; a < 3; ++a) {
        b.lo[a] = std::max(0, min[a]) & ~7;
        b.dims[a] = int(std::min<long long>(max[a], extent[a] - 1) - b.lo[a] + 1);
    }
    return b;
}

}  // namespace isocut
