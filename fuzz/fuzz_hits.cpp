// The cube hit finders fed arbitrary corner values and rays: 8 float corners,
// a cube-local origin and direction, a span [tIn, tOut] and T, all from the
// input's bytes (any finite floats; non-finite rays too). Every finder's hits
// must be at most three, finite, sorted, inside the span and the cube; the
// exact finder's must lie on the surface within the robustness suite's
// tolerance (tests/robustness/ray_properties.h).
#include "fuzz_support.h"
#include "intersect/hit_finder.h"

#include <algorithm>
#include <cmath>

using namespace isocut;

namespace {

long double refValue(const CubeCorners& c, const openvdb::math::Vec3d& p, double T)
{
    long double v[8];
    for (int b = 0; b < 8; ++b) v[b] = (long double)c.v[b] - (long double)T;
    const long double x = p[0], y = p[1], z = p[2];
    const long double e00 = v[0] + x * (v[1] - v[0]), e10 = v[2] + x * (v[3] - v[2]);
    const long double e01 = v[4] + x * (v[5] - v[4]), e11 = v[6] + x * (v[7] - v[6]);
    const long double f0 = e00 + y * (e10 - e00), f1 = e01 + y * (e11 - e01);
    return f0 + z * (f1 - f0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 8 * 4 + 8 * 8 + 2) return 0;
    fuzz::Bytes in(data, size);
    CubeCorners c;
    for (float& v : c.v) {
        v = in.take<float>();
        if (!std::isfinite(v)) return 0;  // volumes never hold them (readers reject or replace)
    }
    CubeRay r;
    for (int a = 0; a < 3; ++a) r.origin[a] = in.take<double>();
    for (int a = 0; a < 3; ++a) r.dir[a] = in.take<double>();
    r.tIn = in.take<double>();
    r.tOut = in.take<double>();
    const float Tf = in.take<float>();
    const std::uint8_t pick = in.take<std::uint8_t>();
    if (!std::isfinite(Tf)) return 0;
    const double T = Tf;
    HitFinder f;
    f.method = HitMethod(pick % 3);
    f.samples = 1 + (pick >> 2) % HitFinder::kMaxSamples;

    const CubeHits hits = findHits(f, c, r, T);
    ISOCUT_FUZZ_CHECK(hits.size() >= 0 && hits.size() <= CubeHits::kMax);
    double last = -INFINITY;
    double scale = 0;
    for (int b = 0; b < 8; ++b) scale = std::max(scale, std::fabs(double(c.v[b]) - T));
    for (const Hit& h : hits) {
        ISOCUT_FUZZ_CHECK(std::isfinite(h.t));
        ISOCUT_FUZZ_CHECK(h.t >= last);
        ISOCUT_FUZZ_CHECK(r.tIn <= h.t && h.t <= r.tOut);
        last = h.t;
        for (int a = 0; a < 3; ++a) ISOCUT_FUZZ_CHECK(h.point[a] >= 0.0 && h.point[a] <= 1.0);
        if (f.method == HitMethod::Exact) {
            double m = 0;
            for (int a = 0; a < 3; ++a) m = std::max(m, std::fabs(r.origin[a]) + std::fabs(h.t * r.dir[a]));
            const double tol = scale * (1e-9 + 24 * 0x1p-52 * m);
            ISOCUT_FUZZ_CHECK(std::fabs(double(refValue(c, h.point, T))) <= tol);
        }
    }
    return 0;
}
