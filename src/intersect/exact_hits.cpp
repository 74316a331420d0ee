#include "intersect/exact_hits.h"

#include "intersect/ray_cubic.h"

#include <algorithm>
#include <cmath>

namespace isocut {
namespace {

// Roots of g' in the open interval (0, 1), sorted; returns how many.
int derivativeRoots(const RayCubic& g, double out[2])
{
    const double A = 3 * g.c[3], B = 2 * g.c[2], C = g.c[1];
    double r[2];
    int n = 0;
    if (A == 0) {
        if (B != 0) r[n++] = -C / B;
    } else {
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            // q has the sign of B, so B + sign(B) sqrt(disc) never cancels;
            // q / A is the root that grows as A -> 0 and falls outside (0, 1).
            const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
            r[n++] = q / A;
            if (q != 0) r[n++] = C / q;
        }
    }
    int m = 0;
    for (int i = 0; i < n; ++i)
        if (r[i] > 0 && r[i] < 1) out[m++] = r[i];  // false for NaN and ±inf
    if (m == 2) {
        if (out[0] > out[1]) std::swap(out[0], out[1]);
        if (out[0] == out[1]) m = 1;
    }
    return m;
}

// The crossing in [lo, hi], where g is monotone and (g(lo) > 0) != (g(hi) > 0):
// Newton steps safeguarded by bisection (Numerical Recipes' rtsafe), so every
// iterate stays inside the bracket and the bracket at least halves whenever
// Newton is slow.
double refineCrossing(const RayCubic& g, double lo, double glo, double hi, double ghi)
{
    // An end exactly at T is the crossing: g is strictly monotone here.
    if (glo == 0) return lo;
    if (ghi == 0) return hi;
    const bool loInside = glo > 0;
    // Start from the secant: glo and ghi differ in sign, so the ratio is in [0, 1].
    double x = lo + (hi - lo) * (glo / (glo - ghi));
    double step = hi - lo, stepOld = step;
    for (int iter = 0; iter < 100; ++iter) {
        if (!(x > lo && x < hi)) {
            x = 0.5 * (lo + hi);
            if (!(x > lo && x < hi)) return x;  // lo and hi are adjacent doubles
        }
        const double gx = g(x);
        if (gx == 0) return x;
        if ((gx > 0) == loInside)
            lo = x;
        else
            hi = x;
        if (hi - lo <= 1e-15) return 0.5 * (lo + hi);
        const double dx = g.derivative(x);
        const double newton = x - gx / dx;
        stepOld = step;
        if (!(newton > lo && newton < hi) || std::abs(2 * gx) > std::abs(stepOld * dx)) {
            step = 0.5 * (hi - lo);
            x = lo + step;
        } else {
            step = gx / dx;
            x = newton;
            if (std::abs(step) <= 1e-16) return x;
        }
    }
    return x;
}

}  // namespace

CubeHits exactHits(const CubeCorners& c, const CubeRay& r, double T, const EndRange* bounds)
{
    CubeHits out;
    openvdb::math::Vec3d P, Q;
    if (!spanSegment(r, P, Q)) return out;
    const RayCubic g = rayCubic(c, P, Q, T, bounds);
    const openvdb::math::Vec3d D = Q - P;
    const double span = r.tOut - r.tIn;
    auto emit = [&](double uh, HitKind kind) {
        uh = std::clamp(uh, 0.0, 1.0);
        out.push({std::clamp(r.tIn + uh * span, r.tIn, r.tOut), P + uh * D, kind});
    };

    // Breaks: the span's ends and g's extrema between them (none on a flat
    // span), each with its side. A run of consecutive breaks at T is one
    // point at T, not several: g is monotone between breaks, so it stays
    // within rounding of T across the run (a double root that rounding moved
    // or split, e.g. a touch at a lattice corner that the derivative puts an
    // ulp inside the span). An end in the run stands for it, so that a
    // crossing there lands on the end's t, the one its neighbour cube uses.
    struct Break {
        double u, g;
        Side side;
    };
    Break b[4];
    int n = 0;
    auto add = [&](double u, double gu, double tol, bool end) {
        const Side side = sideOf(gu, tol);
        if (n > 0 && side == Side::AtT && b[n - 1].side == Side::AtT) {
            if (end) b[n - 1] = {u, gu, side};  // the run's end stands for it
            return;
        }
        b[n++] = {u, gu, side};
    };
    add(0, g.c[0], g.tolIn, true);
    const bool flat = g.flat();
    if (!flat) {
        double e[2];
        const int ne = derivativeRoots(g, e);
        for (int i = 0; i < ne; ++i) add(e[i], g(e[i]), g.tolerance(), false);
    }
    add(1, g.atExit, g.tolOut, true);
    const auto isEnd = [&](int i) { return b[i].u == 0 || b[i].u == 1; };
    const auto inside = [&](int i) { return i >= 0 && i < n && b[i].side == Side::Inside; };

    for (int i = 0; i < n; ++i) {
        // An interior point at T with no inside neighbour: a graze from
        // outside, the ray never enters (hit.h). With inside on both sides
        // it is an Exit and an Enter at this one t, from the loop below.
        if (b[i].side == Side::AtT && !isEnd(i) && !inside(i - 1) && !inside(i + 1))
            emit(b[i].u, HitKind::Touch);
        if (i + 1 == n) break;
        const Break &lo = b[i], &hi = b[i + 1];
        if (lo.side == Side::Inside && hi.side == Side::AtT)
            emit(hi.u, HitKind::Exit);
        else if (lo.side == Side::AtT && hi.side == Side::Inside)
            emit(lo.u, HitKind::Enter);
        else if (lo.side != Side::AtT && hi.side != Side::AtT && lo.side != hi.side)
            // Flat to within rounding, yet clear of T at both ends on different
            // sides: the crossing is anywhere in the span, mid-span will do
            // (the ends decide the sides, the neighbours read them alike).
            emit(flat ? 0.5 : refineCrossing(g, lo.u, lo.g, hi.u, hi.g),
                 hi.side == Side::Inside ? HitKind::Enter : HitKind::Exit);
    }
    return out;
}

}  // namespace isocut
