#include "volume/generate.h"

#include "util/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>

namespace isocut {

std::array<double, 3> gridSpacing(const GridSpec& grid)
{
    std::array<double, 3> h{};
    for (int a = 0; a < 3; ++a) {
        const char axis = "xyz"[a];
        const double lo = grid.bounds.min[a], hi = grid.bounds.max[a];
        if (grid.spacing) {
            h[a] = (*grid.spacing)[a];
            if (!(h[a] > 0.0) || !std::isfinite(h[a])) {
                std::ostringstream os;
                os << "spacing " << axis << " = " << h[a] << " must be a positive finite number";
                throw Error(os.str());
            }
            if (!std::isfinite(lo)) {
                std::ostringstream os;
                os << "bounds min " << axis << " = " << lo << " must be finite";
                throw Error(os.str());
            }
            continue;
        }
        if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
            std::ostringstream os;
            os << "bounds " << axis << " = [" << lo << ", " << hi << "] must be finite with max > min";
            throw Error(os.str());
        }
        if (grid.res[a] < 2) {
            std::ostringstream os;
            os << "res " << axis << " = " << grid.res[a]
               << " must be at least 2 to span the bounds (or give spacing)";
            throw Error(os.str());
        }
        h[a] = (hi - lo) / double(grid.res[a] - 1);
    }
    return h;
}

namespace {

template <AnalyticField F> void fill(const F& field, DenseVolume& v)
{
    // Plain variables, not a structured binding: clang before 16 cannot
    // capture bindings in a lambda (the ASan build uses clang 14).
    const int nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
    const auto o = v.origin;
    const auto h = v.spacing;
    tbb::parallel_for(tbb::blocked_range<int>(0, nz), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k < r.end(); ++k) {
            const double z = o[2] + h[2] * k;
            for (int j = 0; j < ny; ++j) {
                const double y = o[1] + h[1] * j;
                float* row = &v.values[v.index(0, j, k)];
                for (int i = 0; i < nx; ++i) row[i] = float(field.value(Vec3d(o[0] + h[0] * i, y, z)));
            }
        }
    });
}

}  // namespace

DenseVolume generate(const Field& field, const GridSpec& grid, const std::string& source)
{
    DenseVolume v;
    v.source = source;
    const std::size_t n = checkedVoxelCount({grid.res[0], grid.res[1], grid.res[2]}, sizeof(float), source);
    v.spacing = gridSpacing(grid);
    v.dims = grid.res;
    v.origin = {grid.bounds.min[0], grid.bounds.min[1], grid.bounds.min[2]};
    v.values.resize(n);
    std::visit([&](const auto& f) { fill(f, v); }, field);
    return v;
}

}  // namespace isocut
