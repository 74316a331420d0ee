// Analytic fields: volumes whose value function is known in closed form, so that
// tests and accuracy benchmarks know the true surface a renderer should find.
//
// A field is a small value type (SphereField, TorusField, ... in *_field.h) that
// satisfies the AnalyticField concept below:
//   name()              the generator name ("sphere", "torus", ...)
//   value(p)            the scalar at world point p, in double precision
//   gradient(p)         its closed-form gradient (never finite differences)
//   defaultThreshold()  the T that gives the field's intended surface
//   defaultBounds()     the world box the field is meant to be sampled over
//   crossingStep()      the world step bracketedCrossing marches with: shorter
//                       than the field's features, so only a pair of crossings
//                       closer together than it (a grazing chord) can be missed
// Optional, where the surface is known exactly:
//   exactCrossing(o, d, tMin, tMax, T)  closed-form first crossing
//   signedDistance(p, T)                exact distance to the level set T,
//                                       positive inside (value > T)
//
// "Crossing" follows the project convention: inside means value > T, a value
// equal to T is outside, and the crossing of a ray o + t*d is the first t in
// [tMin, tMax] where inside-ness differs from that at tMin. Tangent touches
// (value reaches T without changing side) are not crossings. Missing crossings
// return +infinity (the project's MAX_DEPTH).
//
// Vectors are openvdb::math::Vec3d (Vec3.h is cheap; openvdb.h is not).
#pragma once

#include <openvdb/math/Vec3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace isocut {

using Vec3d = openvdb::math::Vec3d;

inline constexpr double kNoCrossing = std::numeric_limits<double>::infinity();

// An axis-aligned world box.
struct Bounds {
    Vec3d min{-1.0, -1.0, -1.0};
    Vec3d max{1.0, 1.0, 1.0};
};

template <class F>
concept AnalyticField = requires(const F& f, Vec3d p)
{
    {
        f.name()
        } -> std::convertible_to<std::string_view>;
    {
        f.value(p)
        } -> std::same_as<double>;
    {
        f.gradient(p)
        } -> std::same_as<Vec3d>;
    {
        f.defaultThreshold()
        } -> std::same_as<double>;
    {
        f.defaultBounds()
        } -> std::same_as<Bounds>;
    {
        f.crossingStep()
        } -> std::same_as<double>;
};

template <class F>
concept HasExactCrossing = AnalyticField<F> && requires(const F& f, Vec3d p, double t)
{
    {
        f.exactCrossing(p, p, t, t, t)
        } -> std::same_as<double>;
};

template <class F>
concept HasSignedDistance = AnalyticField<F> && requires(const F& f, Vec3d p, double t)
{
    {
        f.signedDistance(p, t)
        } -> std::same_as<double>;
};

// The numeric crossing every field has: march [tMin, tMax] in steps of
// crossingStep()/|d|, then bisect the first step whose ends differ in
// inside-ness down to adjacent doubles (so the result is accurate to ~1e-15
// relative in t, far inside the 1e-9 the tests ask for). Returns the first t
// on the inside-ness-changed side of the boundary. [tMin, tMax] must be finite.
template <AnalyticField F>
double bracketedCrossing(const F& f, Vec3d o, Vec3d d, double tMin, double tMax, double T)
{
    const double len = d.length();
    if (!(len > 0.0) || !(tMin <= tMax) || !std::isfinite(tMin) || !std::isfinite(tMax)) return kNoCrossing;
    const auto inside = [&](double t) { return f.value(o + d * t) > T; };
    const bool in0 = inside(tMin);
    const double dt = f.crossingStep() / len;
    // Step count rather than repeated addition, so long rays do not drift.
    const double span = tMax - tMin;
    const std::size_t steps = std::max<std::size_t>(1, std::size_t(std::ceil(span / dt)));
    double a = tMin;
    for (std::size_t s = 1; s <= steps; ++s) {
        double b = s == steps ? tMax : tMin + span * (double(s) / double(steps));
        if (inside(b) != in0) {
            for (int it = 0; it < 200; ++it) {
                const double m = 0.5 * (a + b);
                if (m <= a || m >= b) break;
                (inside(m) == in0 ? a : b) = m;
            }
            return b;
        }
        a = b;
    }
    return kNoCrossing;
}

// The first crossing of the ray o + t*d (t in [tMin, tMax]) with value = T:
// closed form where the field has one, bracketedCrossing otherwise.
template <AnalyticField F>
double firstCrossing(const F& f, Vec3d o, Vec3d d, double tMin, double tMax, double T)
{
    if constexpr (HasExactCrossing<F>)
        return f.exactCrossing(o, d, tMin, tMax, T);
    else
        return bracketedCrossing(f, o, d, tMin, tMax, T);
}

// Real roots in [lo, hi] at which the polynomial sum coeffs[i] * t^i changes
// sign, ascending (degree at most 8). Isolated on the monotone pieces between
// the roots of the derivative, then bisected to adjacent doubles: robust where
// closed-form cubic/quartic formulas lose digits. Even-multiplicity roots
// (tangent touches) are not reported. The fields' exact crossings use it.
std::vector<double> signChangeRoots(std::span<const double> coeffs, double lo, double hi);

// Ray–sphere: the t in [tMin, tMax] where |o + t*d - centre| passes through
// radius (not a tangent graze), ascending.
std::vector<double> raySphereCrossings(Vec3d centre, double radius, Vec3d o, Vec3d d, double tMin,
                                       double tMax);

}  // namespace isocut
