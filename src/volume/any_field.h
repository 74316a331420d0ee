// Field: any one of the analytic fields, as a value (std::variant), for code
// that picks the field at run time (the --generate spec, benchmarks, tests that
// loop over every field). Visit once and call the concrete field inside hot
// loops; these helpers are for per-ray or per-point use.
#pragma once

#include "volume/field.h"
#include "volume/hydrogen_field.h"
#include "volume/marschner_lobb_field.h"
#include "volume/nested_spheres_field.h"
#include "volume/noise_field.h"
#include "volume/saddle_field.h"
#include "volume/sphere_field.h"
#include "volume/torus_field.h"

#include <optional>
#include <string_view>
#include <variant>

namespace isocut {

using Field = std::variant<SphereField, NestedSpheresField, TorusField, HydrogenField, MarschnerLobbField,
                           SaddleField, NoiseField>;

inline std::string_view fieldName(const Field& f)
{
    return std::visit([](const auto& g) { return g.name(); }, f);
}
inline double fieldValue(const Field& f, Vec3d p)
{
    return std::visit([p](const auto& g) { return g.value(p); }, f);
}
inline Vec3d fieldGradient(const Field& f, Vec3d p)
{
    return std::visit([p](const auto& g) { return g.gradient(p); }, f);
}
inline double defaultThreshold(const Field& f)
{
    return std::visit([](const auto& g) { return g.defaultThreshold(); }, f);
}
inline Bounds defaultBounds(const Field& f)
{
    return std::visit([](const auto& g) { return g.defaultBounds(); }, f);
}
inline bool hasExactCrossing(const Field& f)
{
    return std::visit([](const auto& g) { return HasExactCrossing<std::decay_t<decltype(g)>>; }, f);
}

inline double firstCrossing(const Field& f, Vec3d o, Vec3d d, double tMin, double tMax, double T)
{
    return std::visit([&](const auto& g) { return firstCrossing(g, o, d, tMin, tMax, T); }, f);
}
inline double bracketedCrossing(const Field& f, Vec3d o, Vec3d d, double tMin, double tMax, double T)
{
    return std::visit([&](const auto& g) { return bracketedCrossing(g, o, d, tMin, tMax, T); }, f);
}

// The exact signed distance to the level set T (positive inside), where the
// field has one; nullopt otherwise.
inline std::optional<double> signedDistance(const Field& f, Vec3d p, double T)
{
    return std::visit(
        [&](const auto& g) -> std::optional<double> {
            if constexpr (HasSignedDistance<std::decay_t<decltype(g)>>)
                return g.signedDistance(p, T);
            else
                return std::nullopt;
        },
        f);
}

}  // namespace isocut
