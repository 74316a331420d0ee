#include "hard_rays.h"

#include <cmath>

namespace isocut::robustness {
namespace {

using openvdb::math::Vec3d;

double uniform(std::mt19937_64& rng, double lo, double hi)
{
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int integer(std::mt19937_64& rng, int lo, int hi)
{
    return std::uniform_int_distribution<int>(lo, hi)(rng);
}
bool coin(std::mt19937_64& rng)
{
    return (rng() & 1) != 0;
}
double signedZero(std::mt19937_64& rng)
{
    return coin(rng) ? 0.0 : -0.0;
}

Vec3d randomDir(std::mt19937_64& rng)
{
    for (;;) {
        const Vec3d d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
        if (d.lengthSqr() > 1e-4) return d;
    }
}

// A point in the domain [0, n-1]^3, or a margin around it.
Vec3d pointNear(std::mt19937_64& rng, std::array<int, 3> dims, double margin)
{
    Vec3d p;
    for (int a = 0; a < 3; ++a) p[a] = uniform(rng, -margin, dims[a] - 1 + margin);
    return p;
}

// A point of the domain's integer lattice (voxel positions = cube corners),
// one beyond on each side.
Vec3d latticePoint(std::mt19937_64& rng, std::array<int, 3> dims)
{
    return Vec3d(integer(rng, -1, dims[0]), integer(rng, -1, dims[1]), integer(rng, -1, dims[2]));
}

double tinyValue(std::mt19937_64& rng)
{
    static const double v[] = {1e-30, 1e-12, 4.9406564584124654e-324, 1e-310, 0x1p-1022, 0.0, 1e-300};
    const double x = v[integer(rng, 0, 6)];
    return coin(rng) ? x : -x;
}

}  // namespace

std::string_view rayKindName(RayKind k)
{
    switch (k) {
    case RayKind::Random:
        return "random";
    case RayKind::AxisParallel:
        return "axis-parallel";
    case RayKind::TinyComponents:
        return "tiny-components";
    case RayKind::OnLattice:
        return "on-lattice";
    case RayKind::InFacePlane:
        return "in-face-plane";
    case RayKind::AlongEdge:
        return "along-edge";
    case RayKind::CornerGraze:
        return "corner-graze";
    case RayKind::Inside:
        return "inside";
    case RayKind::FarOrigin:
        return "far-origin";
    case RayKind::Diagonal:
        return "diagonal";
    case RayKind::ClippedOrSemiInfinite:
        return "clipped-or-semi-infinite";
    case RayKind::UpperFace:
        return "upper-face";
    case RayKind::ThroughLattice:
        return "through-lattice";
    default:
        return "?";
    }
}

HardRay hardRay(std::mt19937_64& rng, std::array<int, 3> dims, RayKind kind)
{
    HardRay r;
    r.kind = kind;
    Vec3d o = pointNear(rng, dims, 3.0), d = randomDir(rng);
    switch (kind) {
    case RayKind::Random: {
        // From outside towards a point inside: the common case.
        o = pointNear(rng, dims, 6.0);
        const Vec3d target = pointNear(rng, dims, 0.0);
        d = target - o;
        break;
    }
    case RayKind::AxisParallel: {
        const int a = integer(rng, 0, 2);
        for (int b = 0; b < 3; ++b) d[b] = signedZero(rng);
        d[a] = coin(rng) ? 1.0 : -uniform(rng, 0.1, 3.0);
        if (coin(rng))
            o = latticePoint(rng, dims) + Vec3d(0.5 * integer(rng, 0, 1), 0.5 * integer(rng, 0, 1), 0.0);
        o[a] = d[a] > 0 ? -2.0 : dims[a] + 1.0;
        break;
    }
    case RayKind::TinyComponents: {
        const int a = integer(rng, 0, 2);
        for (int b = 0; b < 3; ++b)
            if (b != a || coin(rng)) d[b] = tinyValue(rng);
        if (d.lengthSqr() == 0.0) d[a] = coin(rng) ? 1.0 : -1.0;
        if (coin(rng)) o = latticePoint(rng, dims);
        break;
    }
    case RayKind::OnLattice: {
        // One, two or three coordinates on integer planes: faces, edges, corners.
        const Vec3d l = latticePoint(rng, dims);
        const int m = integer(rng, 1, 7);
        for (int a = 0; a < 3; ++a)
            if ((m >> a) & 1) o[a] = l[a];
        if (coin(rng)) d = latticePoint(rng, dims) - o;  // towards another lattice point
        break;
    }
    case RayKind::InFacePlane: {
        const int a = integer(rng, 0, 2);
        o[a] = integer(rng, 0, dims[a] - 1);
        d[a] = signedZero(rng);
        if (d.lengthSqr() == 0.0) d[(a + 1) % 3] = 1.0;
        break;
    }
    case RayKind::AlongEdge: {
        const int a = integer(rng, 0, 2);
        for (int b = 0; b < 3; ++b) {
            if (b == a) continue;
            o[b] = integer(rng, 0, dims[b] - 1);
            d[b] = signedZero(rng);
        }
        d[a] = coin(rng) ? uniform(rng, 0.01, 2.0) : -uniform(rng, 0.01, 2.0);
        break;
    }
    case RayKind::CornerGraze: {
        // Through a corner of the domain box (or just beside it), from
        // outside: touches the box at a point, an edge, or leaves through
        // the corner.
        Vec3d c;
        for (int a = 0; a < 3; ++a) c[a] = coin(rng) ? 0.0 : double(dims[a] - 1);
        o = pointNear(rng, dims, 5.0);
        for (int a = 0; a < 3; ++a)
            if (coin(rng)) o[a] = std::round(o[a]);
        d = c - o;
        if (coin(rng)) d[integer(rng, 0, 2)] *= 1.0 + 1e-15 * integer(rng, -3, 3);
        if (d.lengthSqr() == 0.0) d = Vec3d(1, 1, 1);
        break;
    }
    case RayKind::Inside: {
        o = pointNear(rng, dims, -0.25);
        if (coin(rng)) o = Vec3d(std::round(o[0]), std::round(o[1]), o[2]);
        break;
    }
    case RayKind::FarOrigin: {
        const double far = coin(rng) ? 1e6 : 1e6 + 0.5;
        d = randomDir(rng);
        if (coin(rng)) d[integer(rng, 0, 2)] = signedZero(rng);
        if (d.lengthSqr() == 0.0) d = Vec3d(1, 0, 0);
        o = pointNear(rng, dims, 0.0) - far * d / d.length();
        break;
    }
    case RayKind::Diagonal: {
        // Exact diagonals through lattice corners: ties on two or three axes.
        o = latticePoint(rng, dims);
        for (int a = 0; a < 3; ++a) d[a] = coin(rng) ? 1.0 : -1.0;
        if (coin(rng)) d[integer(rng, 0, 2)] = signedZero(rng);
        const int a = integer(rng, 0, 2);
        o[a] += d[a] != 0 ? -3.0 * d[a] : 0.0;
        if (coin(rng)) d *= 0.25 * integer(rng, 1, 12);
        break;
    }
    case RayKind::ClippedOrSemiInfinite: {
        constexpr double inf = std::numeric_limits<double>::infinity();
        o = pointNear(rng, dims, 1.0);
        switch (integer(rng, 0, 3)) {
        case 0:
            r.tMin = -inf;
            break;
        case 1:
            r.tMin = uniform(rng, -5, 5);
            r.tMax = r.tMin + uniform(rng, 0, 8);
            break;
        case 2:
            r.tMin = -inf;
            r.tMax = uniform(rng, -2, 6);
            break;
        default:
            r.tMin = uniform(rng, 0, 3);
            r.tMax = r.tMin;
            break;  // empty
        }
        break;
    }
    case RayKind::UpperFace: {
        // In the plane x_a = dims_a - 1, axis-parallel or slanted in it, from
        // outside the domain; a third of them along an upper edge.
        const int a = integer(rng, 0, 2), b = (a + 1) % 3, c = (a + 2) % 3;
        o[a] = dims[a] - 1;
        d[a] = signedZero(rng);
        const int shape = integer(rng, 0, 2);
        if (shape == 0) {  // along an upper edge
            o[b] = dims[b] - 1;
            d[b] = signedZero(rng);
            d[c] = coin(rng) ? 1.0 : -uniform(rng, 0.1, 2.0);
            o[c] = d[c] > 0 ? -1.5 : dims[c] + 0.5;
        } else {
            d[b] = coin(rng) ? 1.0 : -1.0;
            d[c] = shape == 1 ? signedZero(rng) : uniform(rng, -1.0, 1.0);
            if (coin(rng)) o[c] = integer(rng, 0, dims[c] - 1);  // along lattice lines too
            o[b] = d[b] > 0 ? -1.5 : dims[b] + 0.5;
        }
        break;
    }
    case RayKind::ThroughLattice: {
        // Through a lattice corner of the domain from outside, in any
        // direction or along a lattice direction: where integer data meets an
        // integer T at a corner, the ray touches it there (from outside or
        // from inside), or at a face point the rounding of o + t d puts an
        // ulp beside it.
        Vec3d corner;
        for (int a = 0; a < 3; ++a) corner[a] = integer(rng, 0, dims[a] - 1);
        if (coin(rng)) d = Vec3d(integer(rng, -3, 3), integer(rng, -3, 3), integer(rng, -3, 3));
        if (d.lengthSqr() == 0.0) d = randomDir(rng);
        if (coin(rng)) d *= uniform(rng, 0.1, 2.0);
        o = corner -
            (double(dims[0] + dims[1] + dims[2]) / std::sqrt(d.lengthSqr()) + uniform(rng, 0, 1)) * d;
        break;
    }
    default:
        break;
    }
    if (!(d.lengthSqr() > 0.0) && d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) d = Vec3d(0, 0, 1);
    r.ray = IndexRay{o, d};
    return r;
}

}  // namespace isocut::robustness
