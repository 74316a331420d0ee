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

CubeHits exactHits(const CubeCorners& c, const CubeRay& r, double T)
{
    CubeHits out;
    openvdb::math::Vec3d P, Q;
    if (!spanSegment(r, P, Q)) return out;
    const RayCubic g = rayCubic(c, P, Q, T);
    if (g.flat()) {
        // Flat to within rounding, yet the sides at the ends (which the
        // neighbouring cubes read bitwise the same at the shared faces) can
        // still differ, by rounding of values at T: a sliver span past an
        // edge or corner where F = T. Report that one crossing, mid-span, or
        // the next cube would repeat the previous one's Enter or Exit (found
        // by the robustness suite's alternation property).
        if ((g.c[0] > 0) != (g.atExit > 0))
            out.push({std::clamp(r.tIn + 0.5 * (r.tOut - r.tIn), r.tIn, r.tOut), P + 0.5 * (Q - P),
                      g.atExit > 0 ? HitKind::Enter : HitKind::Exit});
        return out;
    }

    // Breaks: the span's ends and g's extrema between them.
    double u[4], gu[4];
    bool inside[4];
    int n = 0;
    u[n++] = 0;
    double e[2];
    const int ne = derivativeRoots(g, e);
    for (int i = 0; i < ne; ++i) u[n++] = e[i];
    u[n++] = 1;
    for (int i = 0; i < n; ++i) {
        gu[i] = i == 0 ? g.c[0] : i == n - 1 ? g.atExit : g(u[i]);
        inside[i] = gu[i] > 0;
    }

    const double tol = g.tolerance();
    const openvdb::math::Vec3d D = Q - P;
    const double span = r.tOut - r.tIn;
    auto emit = [&](double uh, HitKind kind) {
        uh = std::clamp(uh, 0.0, 1.0);
        out.push({std::clamp(r.tIn + uh * span, r.tIn, r.tOut), P + uh * D, kind});
    };

    // An extremum at T within rounding, with the same side on both neighbours,
    // is a touch: give it its neighbours' side so that rounding at the extremum
    // cannot split it into an Exit/Enter pair.
    bool touch[4] = {false, false, false, false};
    for (int i = 1; i + 1 < n; ++i) {
        if (std::abs(gu[i]) <= tol && inside[i - 1] == inside[i + 1]) {
            touch[i] = true;
            inside[i] = inside[i - 1];
        }
    }
    for (int i = 0; i + 1 < n; ++i) {
        if (touch[i]) emit(u[i], HitKind::Touch);
        if (inside[i] != inside[i + 1])
            emit(refineCrossing(g, u[i], gu[i], u[i + 1], gu[i + 1]),
                 inside[i + 1] ? HitKind::Enter : HitKind::Exit);
    }
    return out;
}

}  // namespace isocut
