#include "intersect/sampled_hits.h"

#include "intersect/ray_cubic.h"

#include <algorithm>

namespace isocut {
namespace {

// Enough to reach float-level accuracy on a sample interval of a smooth cubic
// without paying for the exact finder's convergence loop.
constexpr int kRefineSteps = 4;

double refine(const RayCubic& g, double a, double ga, double b, double gb)
{
    if (ga == 0) return a;  // exactly at T and the next sample is inside
    if (gb == 0) return b;
    const bool aInside = ga > 0;
    int lastMoved = 0;  // -1: a moved last, +1: b moved last
    for (int i = 0; i < kRefineSteps; ++i) {
        const double x = a + (b - a) * (ga / (ga - gb));
        if (!(x > a && x < b)) break;
        const double gx = g(x);
        if (gx == 0) return x;
        if ((gx > 0) == aInside) {
            a = x;
            ga = gx;
            if (lastMoved == -1) gb *= 0.5;  // Illinois: the same end twice
            lastMoved = -1;
        } else {
            b = x;
            gb = gx;
            if (lastMoved == 1) ga *= 0.5;
            lastMoved = 1;
        }
    }
    return std::clamp(a + (b - a) * (ga / (ga - gb)), a, b);
}

}  // namespace

CubeHits sampledHits(const CubeCorners& c, const CubeRay& r, double T, int samples, const EndRange* bounds)
{
    CubeHits out;
    openvdb::math::Vec3d P, Q;
    if (samples < 1 || !spanSegment(r, P, Q)) return out;
    const RayCubic g = rayCubic(c, P, Q, T, bounds);
    const openvdb::math::Vec3d D = Q - P;
    const double span = r.tOut - r.tIn;
    const double h = 1.0 / samples;
    auto emit = [&](double u, HitKind kind) {
        out.push({std::clamp(r.tIn + u * span, r.tIn, r.tOut), P + u * D, kind});
    };
    // Sides as the exact finder reads them (hit.h): a sample at T within
    // rounding is outside, and a crossing next to it lies exactly there, so
    // a touch from inside on a sample is an Exit and an Enter at one t.
    double ua = 0, ga = g.c[0];
    Side sa = sideOf(ga, g.tolIn);
    for (int i = 1; i <= samples; ++i) {
        const double ub = i == samples ? 1.0 : i * h;
        const double gb = i == samples ? g.atExit : g(ub);
        const Side sb = i == samples ? sideOf(gb, g.tolOut) : sideOf(gb, g.tolerance());
        if (sa == Side::Inside && sb == Side::AtT)
            emit(ub, HitKind::Exit);
        else if (sa == Side::AtT && sb == Side::Inside)
            emit(ua, HitKind::Enter);
        else if (sa != Side::AtT && sb != Side::AtT && sa != sb)
            emit(refine(g, ua, ga, ub, gb), sb == Side::Inside ? HitKind::Enter : HitKind::Exit);
        ua = ub;
        ga = gb;
        sa = sb;
    }
    return out;
}

}  // namespace isocut
