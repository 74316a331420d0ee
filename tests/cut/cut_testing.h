// Shared pieces of the cut tests: cameras, random cut sets and the
// brute-force point-in-cut reference they are checked against.
#pragma once

#include "camera/camera.h"
#include "cut/cut_set.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <random>
#include <vector>

namespace isocut::testing {

inline Camera orthoCamera(int w, int h, double viewWidth = 2.0)
{
    Camera c;
    c.projection = Projection::Orthographic;
    c.eye = {0.0, 0.0, 10.0};
    c.viewWidth = viewWidth;
    c.width = w;
    c.height = h;
    return c;
}

inline Camera perspectiveCamera(int w, int h, glm::dvec3 eye = {0.0, 0.0, 10.0}, double fov = 30.0)
{
    Camera c;
    c.eye = eye;
    c.fovYDegrees = fov;
    c.width = w;
    c.height = h;
    return c;
}

inline glm::dvec3 randomUnit(std::mt19937& rng)
{
    std::normal_distribution<double> n;
    glm::dvec3 v;
    do v = {n(rng), n(rng), n(rng)};
    while (glm::length(v) < 1e-3);
    return glm::normalize(v);
}

// Random planes near the origin: keep and carve (regions 0..2), some applying
// to chosen surfaces of 0..2 only.
inline CutSet randomCutSet(std::mt19937& rng, int maxPlanes = 5, bool carve = true, bool perSurface = true)
{
    std::uniform_int_distribution<int> count(0, maxPlanes), region(0, 2), coin(0, 3), surf(1, 7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    std::vector<CutPlane> planes(std::size_t(count(rng)));
    for (CutPlane& p : planes) {
        p.point = {u(rng), u(rng), u(rng)};
        p.normal = randomUnit(rng) * (0.5 + std::abs(u(rng)));
        p.mode = carve && coin(rng) < 2 ? CutMode::Carve : CutMode::Keep;
        p.region = region(rng);
        if (perSurface && coin(rng) == 0) p.surfaces = SurfaceMask(surf(rng));
    }
    return CutSet(planes);
}

// Whether world point X is kept for surface s, straight from the definitions;
// margin: set when X lies within `tolerance` of an applicable plane (then the
// answer is too close to call).
inline bool keptReference(const CutSet& cuts, glm::dvec3 X, int s, double tolerance, bool& margin)
{
    margin = false;
    bool kept = true;
    std::vector<int> regions;
    for (const CutPlane& p : cuts.planes()) {
        if (!((p.surfaces >> s) & 1u)) continue;
        const double g = glm::dot(X - p.point, p.normal);
        if (std::abs(g) < tolerance) margin = true;
        if (p.mode == CutMode::Keep && g < 0.0) kept = false;
        if (p.mode == CutMode::Carve && std::find(regions.begin(), regions.end(), p.region) == regions.end())
            regions.push_back(p.region);
    }
    for (int r : regions) {
        bool inside = true;
        for (const CutPlane& p : cuts.planes())
            if (p.mode == CutMode::Carve && p.region == r && ((p.surfaces >> s) & 1u) &&
                !(glm::dot(X - p.point, p.normal) < 0.0))
                inside = false;
        if (inside) kept = false;
    }
    return kept;
}

}  // namespace isocut::testing
