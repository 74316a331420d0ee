#include "render/probe.h"
#include "render/render_volume.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

using namespace isocut;
using openvdb::math::Vec3d;

namespace {

RenderVolume makeVolume(const std::string& spec, std::vector<float> Ts = {})
{
    const GeneratorSpec g = parseGeneratorSpec(spec);
    if (Ts.empty()) Ts.push_back(float(g.threshold));
    return RenderVolume(makeDensityGrid(generate(g)), Ts);
}

std::vector<IndexRay> randomRays(int n, Vec3d lo, Vec3d hi, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1), d(-1, 1);
    std::vector<IndexRay> rays;
    for (int i = 0; i < n; ++i) {
        const Vec3d o(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                      lo.z() + u(rng) * (hi.z() - lo.z()));
        Vec3d dir(d(rng), d(rng), d(rng));
        if (dir.length() < 1e-3) dir = Vec3d(1, 0, 0);
        rays.push_back({o, dir});
    }
    return rays;
}

}  // namespace

TEST(Probe, SphereHitsLieOnTheAnalyticSphere)
{
    // sphere:res=65 spans [-1,1]^3: index 32 is the centre, 32 index units = 1 world unit.
    const RenderVolume vol = makeVolume("sphere:res=65");
    std::vector<IndexRay> rays;
    for (int a = 0; a < 3; ++a) {
        Vec3d o(32.3, 31.7, 32.1), d(0, 0, 0);
        o[a] = -10;
        d[a] = 1;
        rays.push_back({o, d});
    }
    for (HitFinder f :
         {HitFinder::parse("exact"), HitFinder::parse("linear"), HitFinder::parse("sampled:8")}) {
        ProbeOptions opt;
        opt.finder = f;
        const auto hits = probeRays(vol, rays, opt);
        ASSERT_EQ(hits.size(), 6u) << f.name();  // in and out on each axis
        for (const auto& h : hits) {
            const Vec3d c = h.point - Vec3d(32, 32, 32);
            const double r = c.length() / 32.0;
            const auto spec = parseGeneratorSpec("sphere");
            EXPECT_NEAR(fieldValue(spec.field, c / 32.0), spec.threshold, 0.01) << f.name() << " r=" << r;
            // Outward normal points away from the centre.
            EXPECT_GT(h.normal.dot(c.unitSafe()), 0.99) << f.name();
        }
    }
}

TEST(Probe, BothTraversalsGiveIdenticalHits)
{
    const RenderVolume vol = makeVolume("noise:res=48,seed=3", {0.45f, 0.6f});
    const auto rays = randomRays(3000, Vec3d(-20), Vec3d(68), 5);
    for (const char* finder : {"exact", "linear", "sampled:4"}) {
        ProbeOptions flat, hier;
        flat.finder = hier.finder = HitFinder::parse(finder);
        flat.traversal = TraversalKind::Flat;
        hier.traversal = TraversalKind::Hierarchical;
        const auto a = probeRays(vol, rays, flat), b = probeRays(vol, rays, hier);
        ASSERT_EQ(a.size(), b.size()) << finder;
        ASSERT_GT(a.size(), 1000u);
        for (std::size_t i = 0; i < a.size(); ++i) {
            ASSERT_EQ(a[i].ray, b[i].ray);
            ASSERT_EQ(a[i].t, b[i].t) << finder << " hit " << i;
            ASSERT_EQ(a[i].surface, b[i].surface);
        }
    }
}

// Auto is the volume's choice, as for the casters: past the flat bits'
// budget that is the hierarchical DDA (flat would be refused), and its hits
// are those of asking for it by name.
TEST(Probe, AutoIsTheVolumesChoiceNotTheFlatDda)
{
    setFlatBitsBudget(1000);  // bytes: far less than the volume's bits
    const RenderVolume vol = makeVolume("noise:res=48,seed=3");
    setFlatBitsBudget(kDefaultFlatBitsBudget);
    ASSERT_EQ(vol.autoTraversal(RayHits::All), TraversalKind::Hierarchical);
    const auto rays = randomRays(500, Vec3d(-20), Vec3d(68), 7);
    ProbeOptions automatic, hier;
    automatic.traversal = TraversalKind::Auto;
    hier.traversal = TraversalKind::Hierarchical;
    const auto a = probeRays(vol, rays, automatic), b = probeRays(vol, rays, hier);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 100u);
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].ray, b[i].ray);
        ASSERT_EQ(a[i].t, b[i].t) << "hit " << i;
    }
}

TEST(Probe, SeveralSurfacesEqualEachAlone)
{
    const std::vector<float> Ts = {0.35f, 0.5f, 0.65f};
    const RenderVolume both = makeVolume("noise:res=40,seed=9", Ts);
    const auto rays = randomRays(2000, Vec3d(-5), Vec3d(45), 8);
    const auto all = probeRays(both, rays, {});
    std::size_t total = 0;
    for (std::size_t s = 0; s < Ts.size(); ++s) {
        const RenderVolume one = makeVolume("noise:res=40,seed=9", {Ts[s]});
        const auto alone = probeRays(one, rays, {});
        std::vector<double> tAll, tAlone;
        for (const auto& h : all)
            if (h.surface == int(s)) tAll.push_back(h.t + 1e4 * double(h.ray));
        for (const auto& h : alone) tAlone.push_back(h.t + 1e4 * double(h.ray));
        EXPECT_EQ(tAll, tAlone) << "surface " << s;
        total += alone.size();
    }
    EXPECT_EQ(all.size(), total);
    for (std::size_t i = 1; i < all.size(); ++i)
        if (all[i].ray == all[i - 1].ray) {
            EXPECT_LE(all[i - 1].t, all[i].t);
        }
}

TEST(Probe, RayFileErrorsNameTheLine)
{
    const auto dir = isocut::testing::scratchDir();
    std::ofstream(dir / "rays.txt") << "# comment\n0 0 0 1 0 0\n\n1 2 3 0 0 0\n";
    try {
        readRayFile(dir / "rays.txt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("rays.txt:4"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "bad.txt") << "1 2 3 4 5\n";
    EXPECT_THROW(readRayFile(dir / "bad.txt"), Error);
    std::ofstream(dir / "good.txt") << "1 2 3 4 5 6\n  # x\n0.5 0 0 0 0 -1\n";
    EXPECT_EQ(readRayFile(dir / "good.txt").size(), 2u);
}
