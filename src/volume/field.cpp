#include "volume/field.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace isocut {

namespace {

constexpr int kMaxDegree = 8;

struct Poly {
    std::array<double, kMaxDegree + 1> c{};  // ascending powers
    int degree = -1;                         // -1: identically zero

    double operator()(double t) const
    {
        double r = 0.0;
        for (int i = degree; i >= 0; --i) r = r * t + c[i];
        return r;
    }
    Poly derivative() const
    {
        Poly d;
        for (int i = 1; i <= degree; ++i) d.c[i - 1] = c[i] * i;
        d.degree = degree - 1;
        d.trim();
        return d;
    }
    void trim()
    {
        while (degree >= 0 && c[degree] == 0.0) --degree;
    }
};

// The root of p in (a, b) given p(a), p(b) of opposite signs and p monotone.
double bisect(const Poly& p, double a, double b)
{
    const bool negA = p(a) < 0.0;
    for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        if (m <= a || m >= b) break;
        const double pm = p(m);
        if (pm == 0.0) return m;
        ((pm < 0.0) == negA ? a : b) = m;
    }
    return 0.5 * (a + b);
}

std::vector<double> roots(const Poly& p, double lo, double hi)
{
    std::vector<double> out;
    if (p.degree < 1) return out;
    // Between consecutive critical points (sign changes of p') p is monotone,
    // so each sign change of p there is exactly one root. A critical point
    // where p' only touches zero leaves p monotone, so it need not be found.
    std::vector<double> pts = roots(p.derivative(), lo, hi);
    pts.insert(pts.begin(), lo);
    pts.push_back(hi);
    std::vector<double> v(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) v[i] = p(pts[i]);
    const auto opposite = [](double a, double b) { return (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0); };
    for (std::size_t i = 1; i < pts.size(); ++i) {
        if (opposite(v[i - 1], v[i])) out.push_back(bisect(p, pts[i - 1], pts[i]));
        // An exact zero at a critical point is a crossing only when the
        // polynomial lies on opposite sides before and after it.
        if (v[i] == 0.0 && i + 1 < pts.size() && opposite(v[i - 1], v[i + 1])) out.push_back(pts[i]);
    }
    return out;
}

}  // namespace

std::vector<double> signChangeRoots(std::span<const double> coeffs, double lo, double hi)
{
    assert(coeffs.size() <= kMaxDegree + 1);
    if (!(lo <= hi)) return {};
    Poly p;
    for (std::size_t i = 0; i < coeffs.size() && i <= kMaxDegree; ++i) p.c[i] = coeffs[i];
    p.degree = int(std::min<std::size_t>(coeffs.size(), kMaxDegree + 1)) - 1;
    p.trim();
    return roots(p, lo, hi);
}

std::vector<double> raySphereCrossings(Vec3d centre, double radius, Vec3d o, Vec3d d, double tMin,
                                       double tMax)
{
    const Vec3d q = o - centre;
    // |q + t d|^2 - radius^2, written as (|q|-r)(|q|+r) for the constant term
    // so points near the sphere keep their digits.
    const double ql = q.length();
    const std::array<double, 3> c{(ql - radius) * (ql + radius), 2.0 * q.dot(d), d.dot(d)};
    return signChangeRoots(c, tMin, tMax);
}

}  // namespace isocut
