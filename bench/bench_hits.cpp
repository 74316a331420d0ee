// The hit test inside one transverse cube, per method: the paper's linear
// span test, the exact cubic roots, and sampled:N. Random cubes (corner
// values uniform in [0,1], T = 0.5, so most are transverse) and random rays
// through them, regenerated identically for every method. items/s = cubes.
// The linear finder is reset before each cube (no carried F(exit)), i.e. its
// cost with both faces interpolated; along a real ray it carries one face.
#include "intersect/hit_finder.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace isocut {
namespace {

struct Case {
    CubeCorners c;
    CubeRay r;
};

const std::vector<Case>& cases()
{
    static const std::vector<Case> v = [] {
        std::mt19937_64 rng(42);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<Case> out;
        while (out.size() < 4096) {
            Case k;
            for (float& x : k.c.v) x = float(u(rng));
            if (k.c.min() > 0.5f || k.c.max() <= 0.5f) continue;
            // From a point on the cube's low-z face to one on its high-z face.
            const openvdb::math::Vec3d a(u(rng), u(rng), 0.0), b(u(rng), u(rng), 1.0);
            k.r = CubeRay{a, b - a, 0.0, 1.0};
            out.push_back(k);
        }
        return out;
    }();
    return v;
}

void BM_CubeHits(benchmark::State& state, const char* method)
{
    const HitFinder hf = HitFinder::parse(method);
    const auto& cs = cases();
    withFinder(hf, [&](auto& finder) {
        std::size_t i = 0;
        int hits = 0;
        for (auto _ : state) {
            const Case& k = cs[i++ & (cs.size() - 1)];
            finder.beginRay();
            hits += finder.find(k.c, k.r, 0.5).size();
            benchmark::DoNotOptimize(hits);
        }
        state.counters["hits/cube"] = double(hits) / double(state.iterations());
    });
    state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_CubeHits, linear, "linear");
BENCHMARK_CAPTURE(BM_CubeHits, exact, "exact");
BENCHMARK_CAPTURE(BM_CubeHits, sampled2, "sampled:2");
BENCHMARK_CAPTURE(BM_CubeHits, sampled4, "sampled:4");
BENCHMARK_CAPTURE(BM_CubeHits, sampled8, "sampled:8");

}  // namespace
}  // namespace isocut

BENCHMARK_MAIN();
