// Camera rays and cuts (view_properties.h): volumes placed 1e6 from the world
// origin with anisotropic spacing, cameras outside and inside the volume,
// perspective and orthographic, and random cut sets with planes through the
// eye, parallel to the view, or through lattice points.
#include "hard_fields.h"
#include "ray_budget.h"
#include "view_properties.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <random>

namespace isocut::robustness {
namespace {

constexpr std::uint64_t kSeed = 777001;

struct Placed {
    HardField field;
    glm::dvec3 lo, hi;  // world box of the voxel domain
};

// The field moved to a world origin 1e6 away, with 1:1:2-like spacing.
Placed placed(const std::string& name, glm::dvec3 origin, glm::dvec3 spacing)
{
    for (HardField& f : hardFields(kSeed)) {
        if (f.name != name) continue;
        Placed p{f, {}, {}};
        p.field.volume.origin = {origin.x, origin.y, origin.z};
        p.field.volume.spacing = {spacing.x, spacing.y, spacing.z};
        const auto& d = f.volume.dims;
        p.lo = origin;
        p.hi = origin + spacing * glm::dvec3(d[0] - 1, d[1] - 1, d[2] - 1);
        return p;
    }
    throw std::runtime_error("no field " + name);
}

std::vector<Placed> placedFields()
{
    return {placed("tangent", {1e6, -1e6, 1e6}, {0.5, 0.5, 1.0}),
            placed("blobs-closed", {0.0, 0.0, 0.0}, {1.0, 1.0, 2.0}),
            placed("corners-at-T-closed", {-1e6 - 0.5, 3.0, 1e6}, {1.0, 1.0, 1.0}),
            placed("double-crossing", {0.25, 0.25, 0.25}, {0.1, 0.1, 0.2})};
}

glm::dvec3 randomIn(std::mt19937_64& rng, glm::dvec3 lo, glm::dvec3 hi)
{
    std::uniform_real_distribution<double> u(0, 1);
    return lo + (hi - lo) * glm::dvec3(u(rng), u(rng), u(rng));
}

Camera randomCamera(std::mt19937_64& rng, const Placed& p, int i)
{
    const glm::dvec3 c = 0.5 * (p.lo + p.hi), size = p.hi - p.lo;
    const double r = glm::length(size);
    Camera cam;
    cam.width = 24;
    cam.height = 18;
    cam.projection = i % 3 == 2 ? Projection::Orthographic : Projection::Perspective;
    cam.viewWidth = r;
    cam.fovYDegrees = i % 2 ? 40.0 : 100.0;
    switch (i % 4) {
    case 0:
        cam.eye = c + glm::dvec3(0.3, -1.7, 0.9) * r;
        break;  // outside
    case 1:
        cam.eye = c;
        break;  // at the centre, inside
    case 2:
        cam.eye = randomIn(rng, p.lo, p.hi);
        break;  // anywhere inside
    default:
        cam.eye = p.lo + glm::dvec3(0, 0, size.z);
        break;  // on a corner of the box
    }
    cam.target = i % 4 == 0 ? c : randomIn(rng, p.lo - size, p.hi + size);
    if (glm::length(cam.target - cam.eye) < 1e-3 * r) cam.target = cam.eye + glm::dvec3(1, 0.5, 0.25);
    cam.up = i % 5 == 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    const glm::dvec3 f = glm::normalize(cam.target - cam.eye);
    if (glm::length(glm::cross(f, cam.up)) < 1e-3) cam.up = glm::dvec3(0, 1, 0);
    return cam;
}

std::vector<CutPlane> randomCuts(std::mt19937_64& rng, const Placed& p, const Camera& cam)
{
    std::uniform_int_distribution<int> count(1, 4), pick(0, 5);
    const glm::dvec3 c = 0.5 * (p.lo + p.hi);
    const glm::dvec3 view = glm::normalize(cam.target - cam.eye);
    std::vector<CutPlane> planes;
    const int n = count(rng);
    for (int k = 0; k < n; ++k) {
        CutPlane pl;
        pl.point = randomIn(rng, p.lo, p.hi);
        switch (pick(rng)) {
        case 0:
            pl.normal = glm::dvec3(0, 0, 1);
            break;
        case 1:
            pl.normal = glm::dvec3(-1, 0, 0);
            break;
        case 2:
            pl.normal = view;
            break;  // facing the camera
        case 3: {
            // Parallel to the central view ray: the kParallelTolerance path.
            pl.normal = glm::cross(view, glm::dvec3(0.3, 0.4, 0.5));
            pl.point = cam.eye;
            break;
        }
        case 4:
            pl.normal = randomIn(rng, glm::dvec3(-1), glm::dvec3(1));
            break;
        default:
            pl.point = c;
            pl.normal = glm::dvec3(1, 1, 1);
            break;  // through the centre, diagonal
        }
        if (glm::length(pl.normal) < 1e-3) pl.normal = glm::dvec3(0, 1, 0);
        pl.mode = (rng() & 1) ? CutMode::Keep : CutMode::Carve;
        pl.region = int(rng() % 2);
        pl.surfaces = (rng() % 3 == 0) ? SurfaceMask(1) : kAllSurfaces;
        planes.push_back(pl);
    }
    return planes;
}

TEST(ViewProperties, CastImageMatchesTheRayTracerAndDepthIsNeverNaN)
{
    std::mt19937_64 rng(kSeed);
    ViewStats stats;
    const int cameras = kRayDivisor > 1 ? 4 : 12;
    for (const Placed& p : placedFields())
        for (int i = 0; i < cameras; ++i) {
            const Camera cam = randomCamera(rng, p, i);
            ASSERT_EQ(checkCastImage(p.field, cam, stats), "");
        }
    std::printf("cast images: %llu rays, %llu hits\n", (unsigned long long)stats.rays,
                (unsigned long long)stats.hits);
    EXPECT_GT(stats.hits, stats.rays / 10);
}

TEST(ViewProperties, CutsShowOnlyTheKeptRegionAndBuffersAreNeverNaN)
{
    std::mt19937_64 rng(kSeed + 1);
    ViewStats stats;
    const int sets = int(240 / kRayDivisor) + 8;
    for (const Placed& p : placedFields())
        for (int i = 0; i < sets; ++i) {
            const Camera cam = randomCamera(rng, p, i);
            const auto planes = randomCuts(rng, p, cam);
            ASSERT_EQ(checkCut(p.field, cam, planes, stats), "");
        }
    std::printf("cuts: %llu rays, %llu hits, %llu shown, %llu hidden\n", (unsigned long long)stats.rays,
                (unsigned long long)stats.hits, (unsigned long long)stats.shown,
                (unsigned long long)stats.hidden);
    // Both outcomes happen often enough for the property to mean something.
    EXPECT_GT(stats.shown, stats.hits / 20);
    EXPECT_GT(stats.hidden, stats.hits / 20);
}

}  // namespace
}  // namespace isocut::robustness
