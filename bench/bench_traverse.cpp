// One DDA step, flat against hierarchical: camera rays through a generated
// volume, every transverse cube visited (the all-hits case), no hit finding.
// items/s = cells stepped by the voxel-level DDA; the counters give cells
// stepped, nodes skipped and transverse cubes per ray, so time per ray can be
// split into stepping and skipping. Three volumes: sparse (a small sphere),
// a torus, and dense value noise.
#include "bench/datasets.h"
#include "render/render_volume.h"
#include "traverse/flat_dda.h"
#include "traverse/hierarchical_dda.h"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

namespace isocut {
namespace {

struct Scene {
    BenchDataset d;
    std::vector<IndexRay> rays;
};

const Scene& scene(const std::string& spec)
{
    static std::map<std::string, std::unique_ptr<Scene>> cache;
    auto& s = cache[spec];
    if (!s) {
        s = std::make_unique<Scene>();
        s->d = generatedDataset(spec);
        const Camera cam = s->d.camera(128);
        const RayGenerator gen(cam);
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const Ray r = toIndexSpace(gen.pixelRay(x, y), s->d.volume->worldToIndex());
                s->rays.push_back({{r.origin.x, r.origin.y, r.origin.z}, {r.dir.x, r.dir.y, r.dir.z}});
            }
    }
    return *s;
}

template <class Traversal> void run(benchmark::State& state, const Scene& s, Traversal& t)
{
    TraversalCounters n;
    std::size_t i = 0, rays = 0;
    for (auto _ : state) {
        n += t.traverse(s.rays[i], [](const CubeSpan&) { return true; });
        i = (i + 1) % s.rays.size();
        ++rays;
    }
    state.SetItemsProcessed(std::int64_t(n.cubesStepped));
    state.counters["steps/ray"] = double(n.cubesStepped) / double(rays);
    state.counters["skips/ray"] = double(n.nodesSkipped) / double(rays);
    state.counters["transverse/ray"] = double(n.cubesVisited) / double(rays);
}

void BM_Flat(benchmark::State& state, const char* spec)
{
    const Scene& s = scene(spec);
    FlatDda t = s.d.volume->flatTraversal();
    run(state, s, t);
}

void BM_Hdda(benchmark::State& state, const char* spec)
{
    const Scene& s = scene(spec);
    HierarchicalDda t(s.d.volume->hierarchical());
    run(state, s, t);
}

BENCHMARK_CAPTURE(BM_Flat, sparse_sphere, "sphere:r=0.08,res=256");
BENCHMARK_CAPTURE(BM_Hdda, sparse_sphere, "sphere:r=0.08,res=256");
BENCHMARK_CAPTURE(BM_Flat, torus, "torus:res=256");
BENCHMARK_CAPTURE(BM_Hdda, torus, "torus:res=256");
BENCHMARK_CAPTURE(BM_Flat, dense_noise, "noise:seed=3,octaves=1,freq=32,res=256");
BENCHMARK_CAPTURE(BM_Hdda, dense_noise, "noise:seed=3,octaves=1,freq=32,res=256");

}  // namespace
}  // namespace isocut

BENCHMARK_MAIN();
