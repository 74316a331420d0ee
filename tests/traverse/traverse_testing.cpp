#include "traverse_testing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace isocut::traverse_testing {

namespace {

std::int64_t volume(const CubeBox& b)
{
    return std::int64_t(b.hi[0] - b.lo[0] + 1) * (b.hi[1] - b.lo[1] + 1) * (b.hi[2] - b.lo[2] + 1);
}

template <class F> void forEachCube(const CubeBox& b, F&& f)
{
    for (int z = b.lo[2]; z <= b.hi[2]; ++z)
        for (int y = b.lo[1]; y <= b.hi[1]; ++y)
            for (int x = b.lo[0]; x <= b.hi[0]; ++x) f(Cube{x, y, z});
}

void dedupe(std::vector<Cube>& cubes)
{
    std::sort(cubes.begin(), cubes.end());
    cubes.erase(std::unique(cubes.begin(), cubes.end()), cubes.end());
}

std::string hex(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    return buf;
}

}  // namespace

CubeSet bernoulliSet(std::mt19937_64& rng, const std::string& name, CubeBox box, double density)
{
    CubeSet s{name, box, {}, {}};
    std::bernoulli_distribution on(density);
    s.cubes.reserve(std::size_t(double(volume(box)) * density * 1.1) + 16);
    forEachCube(box, [&](Cube c) {
        if (on(rng)) s.cubes.push_back(c);
    });
    return s;
}

CubeSet sparseSet(std::mt19937_64& rng, const std::string& name, CubeBox box, int count)
{
    CubeSet s{name, box, {}, {}};
    std::uniform_int_distribution<int> x(box.lo[0], box.hi[0]), y(box.lo[1], box.hi[1]),
        z(box.lo[2], box.hi[2]);
    for (int i = 0; i < count; ++i) s.cubes.push_back(Cube{x(rng), y(rng), z(rng)});
    dedupe(s.cubes);
    return s;
}

CubeSet blockDensitySet(std::mt19937_64& rng, const std::string& name, CubeBox box)
{
    CubeSet s{name, box, {}, {}};
    static constexpr double kDensities[] = {0.0, 0.0, 0.0, 0.01, 0.2, 0.9, 1.0};
    std::uniform_int_distribution<int> pick(0, 6);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto blockLo = [](int v) { return v & ~7; };
    for (int bz = blockLo(box.lo[2]); bz <= box.hi[2]; bz += 8)
        for (int by = blockLo(box.lo[1]); by <= box.hi[1]; by += 8)
            for (int bx = blockLo(box.lo[0]); bx <= box.hi[0]; bx += 8) {
                const double density = kDensities[pick(rng)];
                if (density == 0.0) continue;
                const CubeBox b{
                    {std::max(bx, box.lo[0]), std::max(by, box.lo[1]), std::max(bz, box.lo[2])},
                    {std::min(bx + 7, box.hi[0]), std::min(by + 7, box.hi[1]), std::min(bz + 7, box.hi[2])}};
                forEachCube(b, [&](Cube c) {
                    if (density == 1.0 || u(rng) < density) s.cubes.push_back(c);
                });
            }
    return s;
}

void addSolid(CubeSet& set, CubeBox solid)
{
    forEachCube(solid, [&](Cube c) { set.cubes.push_back(c); });
    dedupe(set.cubes);
    set.solids.push_back(solid);
}

CubeBits toCubeBits(const CubeSet& set)
{
    const CubeBox& b = set.box;
    CubeBits bits(b.lo, {b.hi[0] - b.lo[0] + 1, b.hi[1] - b.lo[1] + 1, b.hi[2] - b.lo[2] + 1});
    for (const Cube& c : set.cubes) bits.set(c[0], c[1], c[2]);
    return bits;
}

RayCase randomRay(std::mt19937_64& rng, const CubeBox& box)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto chance = [&](double p) { return u(rng) < p; };
    RayCase rc;
    const bool inside = chance(0.15);
    const double tinies[] = {
        0.0, -0.0, 1e-30, -1e-30, 1e-12, -1e-12, 4.9406564584124654e-324, -2.2250738585072014e-308, 1e-310};
    openvdb::math::Vec3d target;
    for (int a = 0; a < 3; ++a) {
        const double lo = box.lo[a], hi = box.hi[a] + 1.0, ext = hi - lo;
        double o = inside ? lo + u(rng) * ext : lo - 0.5 * ext - 2.0 + u(rng) * (2.0 * ext + 4.0);
        double t = lo + u(rng) * ext;
        // Lattice values: origins on planes, rays through faces, edges, corners.
        if (chance(0.12)) o = std::floor(o);
        if (chance(0.05)) o = std::floor(o) + 0.5;
        if (chance(0.12)) t = std::floor(t);
        rc.ray.origin[a] = o;
        target[a] = t;
    }
    openvdb::math::Vec3d d = target - rc.ray.origin;
    if (chance(0.7)) {
        d *= std::ldexp(1.0,
                        std::uniform_int_distribution<int>(-12, 12)(rng));  // exact: keeps targets on the ray
    } else {
        d *= std::pow(10.0, -3.0 + 6.0 * u(rng));
    }
    for (int a = 0; a < 3; ++a) {
        if (chance(0.06)) d[a] = tinies[std::uniform_int_distribution<int>(0, 8)(rng)];
    }
    if (chance(0.04)) {  // axis-parallel
        const int keep = std::uniform_int_distribution<int>(0, 2)(rng);
        for (int a = 0; a < 3; ++a)
            if (a != keep) d[a] = chance(0.5) ? 0.0 : -0.0;
    }
    if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) d[0] = 1.0;
    rc.ray.dir = d;
    // Find where the ray is in the box to pick interesting tMin / tMax.
    if (chance(0.25)) rc.tMin = u(rng) * 1.2;
    if (chance(0.2)) rc.tMax = rc.tMin + u(rng) * 1.2;
    if (chance(0.05)) rc.tMin = -u(rng);
    return rc;
}

std::vector<RayCase> structuredRays(const CubeBox& box)
{
    std::vector<RayCase> rays;
    const auto push = [&](openvdb::math::Vec3d o, openvdb::math::Vec3d d, double tMin = 0.0,
                          double tMax = kInf) {
        rays.push_back(RayCase{IndexRay{o, d}, tMin, tMax});
    };
    // Per axis: the special origin values and direction values, combined.
    std::array<std::vector<double>, 3> origins;
    for (int a = 0; a < 3; ++a) {
        const double lo = box.lo[a], hi = box.hi[a] + 1.0;
        const double mid = std::floor(0.5 * (lo + hi));
        origins[a] = {lo, hi, lo - 3.0, hi + 2.0, mid, mid + 0.5, lo + 0.25, hi - 1e-9, lo - 1e-300};
    }
    const double dirs[] = {0.0,      -0.0, 1.0, -1.0, 0.5, -3.0, 1e-30, -1e-12, 4.9406564584124654e-324,
                           1.0 / 3.0};
    // A fixed pseudo-random walk through the product keeps the count modest.
    std::mt19937_64 rng(12345);
    std::uniform_int_distribution<int> po(0, 8), pd(0, 9);
    for (int i = 0; i < 3000; ++i) {
        openvdb::math::Vec3d o, d;
        for (int a = 0; a < 3; ++a) {
            o[a] = origins[a][po(rng)];
            d[a] = dirs[pd(rng)];
        }
        if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) continue;
        push(o, d);
        if (i % 5 == 0) push(o, d, 2.5);       // starting inside, along the way
        if (i % 7 == 0) push(o, d, 0.0, 4.0);  // stopping inside
    }
    // Diagonals through lattice corners, every sign combination, and corner
    // grazes (touching the box in one point only: no spans).
    const openvdb::math::Vec3d lo(box.lo[0], box.lo[1], box.lo[2]);
    const openvdb::math::Vec3d hi(box.hi[0] + 1.0, box.hi[1] + 1.0, box.hi[2] + 1.0);
    for (int s = 0; s < 8; ++s) {
        const openvdb::math::Vec3d d((s & 1) ? 1.0 : -1.0, (s & 2) ? 1.0 : -1.0, (s & 4) ? 1.0 : -1.0);
        openvdb::math::Vec3d start;
        for (int a = 0; a < 3; ++a) start[a] = d[a] > 0 ? lo[a] - 2.0 : hi[a] + 2.0;
        push(start, d);  // enters through a corner (when the box is a cube)
        push(start, d * 0.125);
        for (int a = 0; a < 3; ++a) {  // same diagonal, but axis a is flat: along an edge/face
            openvdb::math::Vec3d dd = d;
            dd[a] = 0.0;
            openvdb::math::Vec3d oo = start;
            oo[a] = d[a] > 0 ? lo[a] : hi[a];
            push(oo, dd);
            oo[a] = box.lo[a] + 1.0;
            push(oo, dd);
        }
    }
    // Rays that touch the box only at a corner point, or only along an edge.
    push({hi[0] - 5.0, hi[1] + 5.0, 0.5 * (lo[2] + hi[2])}, {1.0, -1.0, 0.0});
    push({lo[0] - 5.0, lo[1] + 5.0, 0.5 * (lo[2] + hi[2])}, {1.0, -1.0, 0.0});
    push({hi[0] - 5.0, hi[1] + 5.0, hi[2] + 5.0}, {1.0, -1.0, -1.0});
    push({lo[0], hi[1], lo[2] - 1.0}, {0.0, 0.0, 1.0});
    // Entering and leaving through opposite corners of the box.
    push(lo, hi - lo);
    push(hi, lo - hi);
    push(lo - (hi - lo), (hi - lo) * 0.5);
    // Origins far away (1e6 offsets), aimed at the box centre.
    const openvdb::math::Vec3d centre = (lo + hi) * 0.5;
    const openvdb::math::Vec3d far[] = {{1e6, 0.0, 0.0}, {-1e6, 3e5, 0.0}, {0.0, -1e6, 1e6}, {1e6, 1e6, 1e6}};
    for (const auto& f : far) {
        push(centre + f, -f);
        push(centre + f, -f * (1.0 / 1024.0));
        push(centre + f + openvdb::math::Vec3d(0.5, 0.25, 0.125), -f);
    }
    // So far that rounding gives successive planes the same time (ulp(1e17) =
    // 16): zero-duration cells, which are stepped through but never reported.
    push(centre + openvdb::math::Vec3d(1e17, 0.3, 0.2), {-1.0, 1e-17, -3e-18});
    push(centre + openvdb::math::Vec3d(1e17, 1e17, 0.2), {-1.0, -1.0, 1e-18});
    push(centre + openvdb::math::Vec3d(-3e16, 0.3, 7e15), {1.0, 0.0, -0.25});
    return rays;
}

std::string describe(const RayCase& rc)
{
    std::ostringstream s;
    s << "ray origin (" << hex(rc.ray.origin[0]) << ", " << hex(rc.ray.origin[1]) << ", "
      << hex(rc.ray.origin[2]) << ") dir (" << hex(rc.ray.dir[0]) << ", " << hex(rc.ray.dir[1]) << ", "
      << hex(rc.ray.dir[2]) << ") tMin " << hex(rc.tMin) << " tMax " << hex(rc.tMax);
    return s.str();
}

std::string describe(const CubeSpan& sp)
{
    std::ostringstream s;
    s << "cube (" << sp.cube[0] << ", " << sp.cube[1] << ", " << sp.cube[2] << ") [" << hex(sp.tIn) << ", "
      << hex(sp.tOut) << ")";
    return s.str();
}

std::string sequenceProblems(const RayCase& rc, const std::vector<CubeSpan>& spans,
                             const TraversalCounters& n)
{
    std::ostringstream s;
    if (n.overruns != 0) s << "step bound exceeded; ";
    if (n.cubesVisited != spans.size())
        s << "cubesVisited " << n.cubesVisited << " != " << spans.size() << "; ";
    for (std::size_t i = 0; i < spans.size(); ++i) {
        const CubeSpan& sp = spans[i];
        if (!std::isfinite(sp.tIn) || !std::isfinite(sp.tOut)) s << "non-finite t at " << i << "; ";
        if (!(sp.tIn < sp.tOut)) s << "empty span at " << i << " " << describe(sp) << "; ";
        if (sp.tIn < rc.tMin || sp.tOut > rc.tMax) s << "span outside [tMin, tMax) at " << i << "; ";
        if (i > 0 && spans[i - 1].tOut > sp.tIn)
            s << "not in ray order at " << i << " " << describe(sp) << "; ";
        if (i > 0 && spans[i - 1].cube == sp.cube) s << "cube repeated at " << i << "; ";
    }
    return s.str();
}

}  // namespace isocut::traverse_testing
