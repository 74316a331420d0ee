// Extraction of a cut from the intersection buffer (issue 4's speed targets:
// 1024² in <= 2 ms and 300² in <= 0.3 ms on the 2-core machine, depth buffer
// construction included). The buffer is synthetic: two nested shells seen
// head-on, so about 3 hits per pixel on average (4 in the middle, 2 at the
// rim, 0 in the corners), the paper's layout (depth + intensity, 5 bytes/hit).
// Each effect is timed separately with the same buffer and cut.
#include "cut/cut_view.h"
#include "cut/depth_buffers.h"
#include "cut/extract.h"
#include "cut/row_kernels.h"
#include "hitbuffer/hit_buffer_builder.h"

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <memory>

namespace isocut {
namespace {

Camera benchCamera(int n)
{
    Camera c;
    c.eye = {0.0, 0.0, 4.0};
    c.fovYDegrees = 32.0;
    c.width = n;
    c.height = n;
    return c;
}

// Shells of radius 1.6 and 0.9 about the origin (enter/exit pairs), from
// the camera's own rays so that cuts land where a real cast would put them.
std::unique_ptr<HitBuffer> makeBuffer(int n, HitLayout layout)
{
    const RayGenerator gen(benchCamera(n));
    HitBufferBuilder builder(n, n, layout);
    tbb::parallel_for(0, n, [&](int y) {
        auto chunk = builder.chunk();
        for (int x = 0; x < n; ++x) {
            chunk.beginPixel(x, y);
            const Ray r = gen.pixelRay(x, y);
            HitSample hits[4];
            int k = 0;
            for (int s = 0; s < 2; ++s) {
                const double R = s == 0 ? 1.6 : 0.9;
                const double b = glm::dot(r.origin, r.dir), c = glm::dot(r.origin, r.origin) - R * R;
                const double disc = b * b - c;
                if (disc <= 0.0) continue;
                const std::uint8_t shade = std::uint8_t(100 + (x * 7 + y * 3) % 150);
                hits[k++] = {float(-b - std::sqrt(disc)), shade, 0, s, Crossing::Enter};
                hits[k++] = {float(-b + std::sqrt(disc)), shade, 0, s, Crossing::Exit};
            }
            std::sort(hits, hits + k, [](auto& a, auto& b) { return a.depth < b.depth; });
            for (int i = 0; i < k; ++i) chunk.add(hits[i]);
        }
        builder.submit(std::move(chunk));
    });
    return std::make_unique<HitBuffer>(builder.assemble());
}

const HitBuffer& buffer(int n, HitLayout layout)
{
    static std::map<std::pair<int, std::uint32_t>, std::unique_ptr<HitBuffer>> cache;
    auto& b = cache[{n, layout.channels}];
    if (!b) b = makeBuffer(n, layout);
    return *b;
}

// The paper's kind of cut: three keep planes opening a corner.
CutSet cornerCut(CutMode mode = CutMode::Keep)
{
    const double s = mode == CutMode::Keep ? 1.0 : -1.0;
    return CutSet({{{0.1, 0, 0}, {s * -1, 0, 0.2}, mode, 0, kAllSurfaces},
                   {{0, 0.1, 0}, {0, s * -1, 0.3}, mode, 0, kAllSurfaces},
                   {{0, 0, 0.3}, {0, 0, s * -1}, mode, 0, kAllSurfaces}});
}

void report(benchmark::State& state, const HitBuffer& b)
{
    state.counters["hits/px"] = double(b.hitCount()) / double(b.pixelCount());
    state.counters["bufMB"] = double(b.size()) / 1e6;
    state.counters["B/hit"] = b.bytesPerHit();
}

void run(benchmark::State& state, HitLayout layout, const CutSet& cuts, const ExtractStyle& style)
{
    const int n = int(state.range(0));
    const HitBuffer& b = buffer(n, layout);
    const Camera cam = benchCamera(n);
    CutImage out;
    for (auto _ : state) {
        const CutView view(cam, cuts);  // per cut: fold the planes for the camera
        extract(b, view, style, out);
        benchmark::DoNotOptimize(out.colour.rgb.data());
    }
    report(state, b);
}

constexpr HitLayout kPaper{std::uint32_t(Channel::Intensity)};
constexpr HitLayout kCrossings{std::uint32_t(Channel::Intensity) | std::uint32_t(Channel::SurfaceKind)};

void BM_ExtractKeep(benchmark::State& state)
{
    run(state, kPaper, cornerCut(), ExtractStyle{});
}

void BM_ExtractUncut(benchmark::State& state)
{
    run(state, kPaper, CutSet(), ExtractStyle{});
}

void BM_ExtractKeepFreshImage(benchmark::State& state)
{
    const int n = int(state.range(0));
    const HitBuffer& b = buffer(n, kPaper);
    const CutSet cuts = cornerCut();
    for (auto _ : state) {
        const CutImage img = extract(b, CutView(benchCamera(n), cuts), ExtractStyle{});
        benchmark::DoNotOptimize(img.colour.rgb.data());
    }
    report(state, b);
}

void BM_DepthBuffersOnly(benchmark::State& state)
{
    const int n = int(state.range(0));
    const CutSet cuts = cornerCut();
    for (auto _ : state) {
        const CutView view(benchCamera(n), cuts);
        const CutDepthBuffers d(view);
        benchmark::DoNotOptimize(&d);
    }
}

// CutView::evaluateRow alone, every row of the image on one thread (no TBB,
// so the machine's other work does not reschedule it): the SIMD row kernels
// and nothing else. Arg 1: the planes, the corner's 3 or 12 (four corners'
// worth, the same three normals at other offsets), keep or carve.
void BM_CutRows(benchmark::State& state, CutMode mode)
{
    const int n = int(state.range(0));
    std::vector<CutPlane> planes;
    for (int k = 0; k < int(state.range(1)); ++k) {
        CutPlane p = cornerCut(mode).planes()[std::size_t(k % 3)];
        p.point += glm::dvec3(0.01 * k, -0.02 * k, 0.015 * k);
        planes.push_back(p);
    }
    const CutView view(benchCamera(n), CutSet(planes));
    CutView::Row row;
    for (auto _ : state)
        for (int y = 0; y < n; ++y) {
            view.evaluateRow(y, row);
            benchmark::DoNotOptimize(row.near(0));
        }
    state.SetItemsProcessed(state.iterations() * n * n);
}

void BM_ExtractCarve(benchmark::State& state)
{
    run(state, kPaper, cornerCut(CutMode::Carve), ExtractStyle{});
}

void BM_ExtractPerSurface(benchmark::State& state)
{
    std::vector<CutPlane> planes = cornerCut().planes();
    for (CutPlane& p : planes) p.surfaces = 1;  // cut the outer shell only
    run(state, kCrossings, CutSet(planes), ExtractStyle{});
}

void BM_ExtractCaps(benchmark::State& state)
{
    static const BlinnPhong lighting(Lighting{}, Material{});
    ExtractStyle st;
    st.caps = true;
    st.lighting = &lighting;
    run(state, kCrossings, cornerCut(), st);
}

void BM_ExtractTranslucent(benchmark::State& state)
{
    ExtractStyle st;
    st.translucency = true;
    st.surfaces = {{{0.9f, 0.8f, 0.7f}, 0.4f}, {{0.9f, 0.2f, 0.2f}, 1.0f}};
    run(state, kCrossings, cornerCut(), st);
}

// The SIMD target the depth buffers' row kernels run on here, in the header.
[[maybe_unused]] const bool kTargetInContext =
    (benchmark::AddCustomContext("cut SIMD", cutrow::rowKernelTarget()), true);

#define SIZES ->Arg(300)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK(BM_ExtractUncut) SIZES;
BENCHMARK(BM_ExtractKeep) SIZES;
BENCHMARK(BM_ExtractKeepFreshImage) SIZES;
BENCHMARK(BM_DepthBuffersOnly) SIZES;
BENCHMARK(BM_ExtractCarve) SIZES;
BENCHMARK_CAPTURE(BM_CutRows, keep, CutMode::Keep)
    ->ArgsProduct({{300, 1024}, {3, 12}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_CutRows, carve, CutMode::Carve)
    ->ArgsProduct({{300, 1024}, {3, 12}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_ExtractPerSurface) SIZES;
BENCHMARK(BM_ExtractCaps) SIZES;
BENCHMARK(BM_ExtractTranslucent) SIZES;

}  // namespace
}  // namespace isocut

BENCHMARK_MAIN();
