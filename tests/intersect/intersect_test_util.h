// Shared by the intersect tests: random cubes drawn to make the hard cases
// common, random rays clipped to the cube by the tests' own slab test, an
// independent long-double reference for the crossings, and a hexfloat dump of
// a case so that any failure can be replayed exactly.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace isocut::testing {

using V3 = openvdb::math::Vec3d;

// Corner values and threshold families.
enum class Field {
    SmallIntegers,  // -3..3 with an integer T: values equal to T at corners and ends
    Uniform,        // [0, 1), T in (0, 1)
    Sixteen,        // 16-bit CT range 0..65535, integer T
    TinyRange,      // 1000 + a few float ulps, T between two of them (not a float)
    Negative,       // [-10000, -1000], T inside
};
inline const char* fieldName(Field f)
{
    switch (f) {
    case Field::SmallIntegers:
        return "small-integers";
    case Field::Uniform:
        return "uniform";
    case Field::Sixteen:
        return "sixteen-bit";
    case Field::TinyRange:
        return "tiny-range";
    case Field::Negative:
        return "negative";
    }
    return "?";
}
inline constexpr Field kAllFields[] = {Field::SmallIntegers, Field::Uniform, Field::Sixteen, Field::TinyRange,
                                       Field::Negative};

struct Case {
    CubeCorners c;
    double T = 0;
    CubeRay r;
};

inline std::string describe(const CubeCorners& c, double T, const CubeRay& r)
{
    std::ostringstream s;
    s << std::hexfloat << "corners {";
    for (int b = 0; b < 8; ++b) s << (b ? ", " : "") << c.v[b];
    s << "} T " << T << " origin (" << r.origin.x() << ", " << r.origin.y() << ", " << r.origin.z()
      << ") dir (" << r.dir.x() << ", " << r.dir.y() << ", " << r.dir.z() << ") tIn " << r.tIn << " tOut "
      << r.tOut;
    return s.str();
}
inline std::string describe(const Case& k)
{
    return describe(k.c, k.T, k.r);
}

inline void randomCorners(std::mt19937_64& rng, Field f, CubeCorners& c, double& T)
{
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    switch (f) {
    case Field::SmallIntegers:
        for (float& v : c.v) v = float(pick(-3, 3));
        T = pick(-1, 1);
        break;
    case Field::Uniform:
        for (float& v : c.v) v = float(u01(rng));
        T = 0.05 + 0.9 * u01(rng);
        break;
    case Field::Sixteen:
        // Mostly a narrow band around T, sometimes the whole range.
        T = pick(1, 65534);
        for (float& v : c.v)
            v = float(pick(0, 1) ? pick(0, 65535) : std::clamp(int(T) + pick(-300, 300), 0, 65535));
        break;
    case Field::TinyRange: {
        const float base = 1000.0001f;
        for (float& v : c.v) {
            v = base;
            for (int k = pick(0, 3); k > 0; --k) v = std::nextafter(v, 2000.0f);
        }
        // Halfway between ulps 1 and 2 above base: representable in double only.
        const double u1 = std::nextafter(base, 2000.0f), u2 = std::nextafter(float(u1), 2000.0f);
        T = 0.5 * (u1 + u2);
        break;
    }
    case Field::Negative:
        for (float& v : c.v) v = float(-1000 - 9000 * u01(rng));
        T = -1000 - 9000 * u01(rng);
        break;
    }
}

// The tests' own slab clip, in long double; false when the ray misses or the
// span is shorter than minLength (in index units).
inline bool clipToCube(const V3& o, const V3& d, double& tIn, double& tOut, bool fromZero)
{
    long double lo = -INFINITY, hi = INFINITY;
    for (int a = 0; a < 3; ++a) {
        const long double oa = o[a], da = d[a];
        if (da == 0) {
            if (oa < 0 || oa > 1) return false;
            continue;
        }
        long double t0 = (0 - oa) / da, t1 = (1 - oa) / da;
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
    }
    if (fromZero) lo = std::max(lo, 0.0L);
    if (!(hi > lo) || !std::isfinite(double(lo)) || !std::isfinite(double(hi))) return false;
    tIn = double(lo);
    tOut = double(hi);
    // Index-space length of the span: skip corner grazes shorter than 1e-3.
    const long double len =
        (hi - lo) * std::sqrt((long double)(d.x() * d.x() + d.y() * d.y() + d.z() * d.z()));
    return len > 1e-3L;
}

// A direction component, sometimes degenerate: 0, 1e-30 or a denormal.
inline double dirComponent(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    switch (std::uniform_int_distribution<int>(0, 15)(rng)) {
    case 0:
        return 0.0;
    case 1:
        return std::copysign(1e-30, u(rng));
    case 2:
        return std::copysign(4.9406564584124654e-324 * 3, u(rng));  // denormal
    case 3:
        return std::copysign(1e-310, u(rng));  // denormal
    default:
        return u(rng);
    }
}

inline CubeRay randomRay(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> u(-1.0, 2.0), u01(0.0, 1.0);
    for (;;) {
        CubeRay r;
        // Most rays enter through a face (the paper's case); origins outside
        // miss the cube more often than not, so inside ones stay rarer here.
        const bool inside = u01(rng) < 0.05;
        r.origin = inside ? V3(u01(rng), u01(rng), u01(rng)) : V3(u(rng), u(rng), u(rng));
        // The direction's scale varies over six decades: t spans do too.
        const double scale = std::pow(10.0, -3 + 6 * u01(rng));
        r.dir = V3(dirComponent(rng), dirComponent(rng), dirComponent(rng)) * scale;
        if (clipToCube(r.origin, r.dir, r.tIn, r.tOut, inside)) return r;
    }
}

inline Case randomCase(std::mt19937_64& rng, Field f)
{
    Case k;
    randomCorners(rng, f, k.c, k.T);
    k.r = randomRay(rng);
    return k;
}

// ---- The reference: direct long-double evaluation, no cubic coefficients ----

// The interpolant at a cube-local point, in long double.
inline long double refValueAt(const CubeCorners& c, const long double p[3])
{
    long double f = 0;
    for (int b = 0; b < 8; ++b) {
        long double w = 1;
        for (int a = 0; a < 3; ++a) w *= ((b >> a) & 1) ? p[a] : 1 - p[a];
        f += w * (long double)c.v[b];
    }
    return f;
}
inline long double refValueAt(const CubeCorners& c, const V3& q)
{
    const long double p[3] = {q.x(), q.y(), q.z()};
    return refValueAt(c, p);
}

// The interpolant of (corner − offset) at ray parameter t. At the span's ends
// the point lies on a face in exact arithmetic; `snap` puts coordinates within
// rounding of 0 or 1 onto the face. With offset = T this gives the side of T
// with T subtracted first, so a face of corners equal to T reads exactly 0
// (long-double weights need not sum to exactly 1).
inline long double refDifference(const CubeCorners& c, const CubeRay& r, long double t, bool snap,
                                 double offset)
{
    long double p[3];
    for (int a = 0; a < 3; ++a) {
        p[a] = std::clamp((long double)r.origin[a] + t * (long double)r.dir[a], 0.0L, 1.0L);
        if (snap && p[a] < 1e-12L) p[a] = 0;
        if (snap && p[a] > 1 - 1e-12L) p[a] = 1;
    }
    // Seven lerps (x, then y, then z): a different evaluation order from the
    // library's weight products, and half the long-double work.
    long double e[4];
    for (int i = 0; i < 4; ++i) {
        const long double a = (long double)c.v[2 * i] - offset, b = (long double)c.v[2 * i + 1] - offset;
        e[i] = a + p[0] * (b - a);
    }
    const long double f0 = e[0] + p[1] * (e[1] - e[0]), f1 = e[2] + p[1] * (e[3] - e[2]);
    return f0 + p[2] * (f1 - f0);
}
inline long double refValue(const CubeCorners& c, const CubeRay& r, long double t, bool snap = false)
{
    return refDifference(c, r, t, snap, 0);
}
// The side of T at t, decided as above.
inline bool refInside(const CubeCorners& c, const CubeRay& r, long double t, double T, bool snap = false)
{
    return refDifference(c, r, t, snap, T) > 0;
}

struct RefCrossing {
    double t;
    HitKind kind;
};

// Crossings found by `samples` even steps over [tIn, tOut] and bisection
// (long double, to the last bit) in each step whose ends are on different
// sides. Misses a pair of crossings inside one step: the test allows for it.
inline std::vector<RefCrossing> referenceCrossings(const CubeCorners& c, double T, const CubeRay& r,
                                                   int samples = 128)
{
    std::vector<RefCrossing> out;
    const long double t0 = r.tIn, t1 = r.tOut;
    long double ta = t0;
    bool sa = refInside(c, r, ta, T, true);
    for (int i = 1; i <= samples; ++i) {
        const long double tb = i == samples ? t1 : t0 + (t1 - t0) * i / samples;
        const bool sb = refInside(c, r, tb, T, i == samples);
        if (sa != sb) {
            long double lo = ta, hi = tb;
            for (int it = 0; it < 200 && hi - lo > 0; ++it) {
                const long double m = 0.5L * (lo + hi);
                if (m <= lo || m >= hi) break;
                (refInside(c, r, m, T) == sa ? lo : hi) = m;
            }
            // The outside end, as the finders report it.
            out.push_back({double(sa ? hi : lo), sb ? HitKind::Enter : HitKind::Exit});
        }
        ta = tb;
        sa = sb;
    }
    return out;
}

inline double dirLength(const CubeRay& r)
{
    return double(std::sqrt((long double)r.dir.x() * r.dir.x() + (long double)r.dir.y() * r.dir.y() +
                            (long double)r.dir.z() * r.dir.z()));
}

// The magnitude value tolerances are relative to: max |corner − T|.
inline double valueScale(const CubeCorners& c, double T)
{
    double s = 0;
    for (float v : c.v) s = std::max(s, std::abs(double(v) - T));
    return s;
}

}  // namespace isocut::testing
