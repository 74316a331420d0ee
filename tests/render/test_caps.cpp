// Caps through the real renderer: the paper's Fig. 4 (an inner sphere inside
// a shell) cut through the middle. Where the cut plane lies inside a solid —
// the inner ball or the shell — the cut face is drawn (a cap, at the plane's
// depth); elsewhere the next surface behind the plane shows. Parity decides
// it, so it is only as right as the hit finder's crossings. The exact finder
// gets every pixel right. The paper's linear span test misses pairs of
// crossings inside one cube (grazing rays), but a missed pair leaves the
// parity unchanged, so its caps are right too here (measured: 0 wrong); what
// it gets wrong is the grazing silhouette itself (second test).
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace isocut;

namespace {

struct CapCount {
    int agree = 0, wrong = 0, ambiguous = 0;
};

CapCount checkCaps(const RenderVolume& vol, const char* finder, double h, glm::dvec3 eye = {0.05, -3.0, 0.03})
{
    Camera cam;
    cam.eye = eye;
    cam.target = {0.05, 0, 0.03};
    cam.up = {0, 0, 1};
    cam.fovYDegrees = 38;
    cam.width = cam.height = 96;
    CastOptions o;
    o.finder = HitFinder::parse(finder);
    o.caps = true;
    o.depth = true;
    const CutSet cuts({CutPlane{{0, 0, 0}, {0, 1, 0}}});  // keep y >= 0
    const HitBuffer buffer = castBuffer(vol, cam, o);
    const CutImage img = extractImage(vol, buffer, cam, cuts, o);
    const RayGenerator rays(cam);
    CapCount c;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const Ray r = rays.pixelRay(x, y);
            const double tPlane = -r.origin.y / r.dir.y;
            const glm::dvec3 p = r.at(tPlane);
            const double radius = glm::length(p);
            // Inside a solid: the inner ball (r < 0.3) or the shell (0.6 < r < 0.8).
            const bool inside = radius < 0.3 || (radius > 0.6 && radius < 0.8);
            const double edge =
                std::min({std::abs(radius - 0.3), std::abs(radius - 0.6), std::abs(radius - 0.8)});
            const float d = img.depth.at(x, y);
            const bool cap = std::abs(double(d) - tPlane) < 1e-3;
            if (edge < 1.5 * h) {
                ++c.ambiguous;  // the sampled surface sits within a voxel of the true one
                continue;
            }
            (cap == inside ? c.agree : c.wrong) += 1;
        }
    return c;
}

}  // namespace

TEST(Caps, NestedSpheresCutThroughTheMiddle)
{
    const RenderVolume vol(makeDensityGrid(generate(parseGeneratorSpec("nested:res=48"))), {0.f});
    const CapCount exact = checkCaps(vol, "exact", 2.0 / 47);
    const CapCount linear = checkCaps(vol, "linear", 2.0 / 47);
    std::printf(
        "[ caps ] exact: %d right, %d wrong; linear (the paper's): %d right, %d wrong; %d pixels within "
        "1.5 voxels of a sphere not judged\n",
        exact.agree, exact.wrong, linear.agree, linear.wrong, exact.ambiguous);
    EXPECT_GT(exact.agree, 5000);
    EXPECT_EQ(exact.wrong, 0);
    // A missed pair keeps the parity: only a cut plane lying between the two
    // crossings of one cube could make the linear finder's cap wrong.
    EXPECT_LE(linear.wrong, linear.agree / 200);
}

// What the paper's span test gets wrong: a ray that enters and leaves a
// sphere inside one cube (a graze) has F(entry) and F(exit) on the same side,
// so the linear finder sees neither crossing. A missed pair never flips the
// parity, so caps stay right (above) unless the cut plane falls between the
// two crossings; what shows is the silhouette: background where the surface
// is. The exact finder finds those crossings.
TEST(Caps, LinearFinderMissesGrazingPairsThatExactFinds)
{
    int missed = 0;
    for (int res : {12, 16, 20}) {
        const RenderVolume vol(
            makeDensityGrid(generate(parseGeneratorSpec("nested:res=" + std::to_string(res)))), {0.f});
        Camera cam;
        cam.eye = {1.8, -2.2, 1.2};
        cam.up = {0, 0, 1};
        cam.width = cam.height = 96;
        CastOptions o;
        o.depth = true;
        o.finder = HitFinder::parse("exact");
        const CastImage exact = castImage(vol, cam, o);
        o.finder = HitFinder::parse("linear");
        const CastImage linear = castImage(vol, cam, o);
        int onlyExact = 0, onlyLinear = 0;
        for (std::size_t i = 0; i < exact.depth.data.size(); ++i) {
            const bool e = !std::isinf(exact.depth.data[i]), l = !std::isinf(linear.depth.data[i]);
            onlyExact += e && !l;
            onlyLinear += l && !e;
        }
        std::printf("[ grazing res %d ] %d silhouette pixels only the exact finder hits, %d only linear\n",
                    res, onlyExact, onlyLinear);
        EXPECT_EQ(onlyLinear, 0) << res;
        missed += onlyExact;
    }
    EXPECT_GT(missed, 0);
}
