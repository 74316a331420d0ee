// A whole first-hit frame of a paper dataset (CThead when ../shared/volumes
// has it, else its generated stand-in) as isocut-bench's table1 frames it:
// the paper's linear finder and normals, shaded, at 300² and 1024², with each
// traversal and `auto`; and table1's cuts extracted from the CThead buffer
// (plain, with caps, translucent, on one thread), beside the floors below.
// For profiling (perf record this) and the kernel section of BENCHMARKS.md;
// its tables come from isocut-bench, which times runs side by side.
// The single_thread variants run on one TBB thread: their CPU time is the
// cost of a frame's work even on a busy machine (with two threads, idle TBB
// workers spin and the process's CPU time is not the work's).
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/extract_floor.h"
#include "bench/first_cube_walk.h"
#include "bench/paper_cuts.h"
#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/ray_bounds.h"
#include "render/render_volume.h"

#include "shade/shade_table.h"

#include <benchmark/benchmark.h>
#include <cstring>
#include <map>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tuple>
#include <vector>

namespace isocut {
namespace {

const BenchDataset& cthead()
{
    static const BenchDataset d = paperDataset("CThead", defaultVolumesDir());
    return d;
}

// The same volume with skin and bone (T = 600 and 1250), as the viewer's
// cthead scene has them: the tracer's several-surfaces path.
const RenderVolume& ctheadSkinAndBone()
{
    static const RenderVolume v(cthead().volume->density().deepCopy(), {600.f, 1250.f});
    return v;
}

// buffer: the intersection buffer of the same frame instead (every hit, each
// shaded), what the viewer casts on every change of view. skinAndBone: two
// surfaces instead of the skin alone.
void BM_CastCThead(benchmark::State& state, TraversalKind t, int threads, bool buffer = false,
                   bool skinAndBone = false, bool spanLanes = true, bool packets = true,
                   const char* finder = "linear")
{
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    threads > 0 ? std::size_t(threads)
                                                : tbb::this_task_arena::max_concurrency());
    const BenchDataset& d = cthead();
    const RenderVolume& volume = skinAndBone ? ctheadSkinAndBone() : *d.volume;
    const Camera cam = d.camera(int(state.range(0)));
    CastOptions o = paperCast(finder, t);
    o.spanLanes = spanLanes;
    o.packets = packets;
    CastStats stats;
    for (auto _ : state) {
        if (buffer) {
            BufferStats b;
            const HitBuffer hits = castBuffer(volume, cam, o, &b);
            stats = b.cast;
            benchmark::DoNotOptimize(hits.depth().data());
        } else {
            CastImage img = castImage(volume, cam, o);
            stats = img.stats;
            benchmark::DoNotOptimize(img.colour.rgb.data());
        }
    }
    state.counters["hits/ray"] = double(stats.hits) / double(stats.rays);
    state.counters["steps/ray"] = double(stats.traversal.cubesStepped) / double(stats.rays);
    state.counters["tested/ray"] = double(stats.traversal.cubesVisited) / double(stats.rays);
    state.counters["skips/ray"] = double(stats.traversal.nodesSkipped) / double(stats.rays);
    state.counters["footprint"] = pixelFootprint(volume, cam);
    state.counters["packet rays"] = double(stats.traversal.packetRays) / double(stats.rays);
    state.SetLabel(d.real ? "CThead" : "stand-in " + d.source);
}

// The cast image's parts on one thread, flat traversal (bench/first_cube_walk.h):
// the walk to each ray's first transverse cube, on to the first hit (depth
// only), and the cast image unshaded and shaded. Differences between
// neighbours are what each part adds.
enum class CastPart { FirstCube, FirstHit, Unshaded, Shaded };
void BM_CastPartsCThead(benchmark::State& state, CastPart part)
{
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    const BenchDataset& d = cthead();
    const Camera cam = d.camera(int(state.range(0)));
    CastOptions o = paperCast("linear", TraversalKind::Flat);
    if (part == CastPart::Unshaded) {
        o.shading = false;
        o.depth = true;
    }
    for (auto _ : state) {
        if (part == CastPart::FirstCube || part == CastPart::FirstHit) {
            const FloatImage depth = part == CastPart::FirstCube
                                         ? walkToFirstCube(*d.volume, cam, TraversalKind::Flat)
                                         : walkToFirstHit(*d.volume, cam, o.finder, TraversalKind::Flat);
            benchmark::DoNotOptimize(depth.data.data());
        } else {
            CastImage img = castImage(*d.volume, cam, o);
            benchmark::DoNotOptimize(img.colour.rgb.data());
            const double rays = double(img.stats.rays);
            state.counters["visited/ray"] = double(img.stats.traversal.cubesVisited) / rays;
            state.counters["stepped/ray"] = double(img.stats.traversal.cubesStepped) / rays;
        }
    }
    state.SetLabel(d.real ? "CThead" : "stand-in " + d.source);
}

// Extraction of table1's cuts from the CThead buffer, the output image
// reused as the viewer's frame loop does (the buffer stays warm in cache
// between frames, as it does while a user drags a cut); *_cold first evicts
// the buffer from every cache, as the mesh route's rebuild does between its
// cuts.
void BM_ExtractCThead(benchmark::State& state, int cut, int threads, bool caps = false,
                      bool translucent = false, bool cold = false)
{
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    threads > 0 ? std::size_t(threads)
                                                : tbb::this_task_arena::max_concurrency());
    const BenchDataset& d = cthead();
    const Camera cam = d.camera(int(state.range(0)));
    CastOptions o = paperCast("linear");
    o.caps = caps;
    o.translucency = translucent;
    if (translucent) o.looks = {SurfaceLook{{0.95f, 0.8f, 0.7f}, 0.5f}};
    static std::map<std::tuple<int, bool, bool>, HitBuffer> buffers;
    const std::tuple key{cam.width, caps, translucent};
    if (!buffers.count(key)) buffers.emplace(key, castBuffer(*d.volume, cam, o));
    const HitBuffer& buffer = buffers.at(key);
    const std::vector<NamedCut> cuts = paperCuts(d);
    const CutSet set = cut == 0 ? CutSet() : cuts[std::size_t(cut - 1)].cuts;
    CutImage out;
    std::vector<std::uint8_t> sweep(cold ? std::size_t(256) << 20 : 0);
    for (auto _ : state) {
        if (cold) {
            // The buffer out of every cache, as after the mesh route's BVH
            // rebuild: 256 MB written and read, untimed.
            state.PauseTiming();
            for (std::size_t i = 0; i < sweep.size(); i += 64) sweep[i] = std::uint8_t(sweep[i] + 1);
            benchmark::DoNotOptimize(sweep.data());
            state.ResumeTiming();
        }
        extractImage(*d.volume, buffer, cam, set, o, out);
        benchmark::DoNotOptimize(out.colour.rgb.data());
    }
    state.SetLabel((cut == 0 ? std::string("uncut") : cuts[std::size_t(cut - 1)].name) +
                   (caps ? ", caps" : "") + (translucent ? ", translucent" : "") + (cold ? ", cold" : ""));
}

// Lower bounds for any extraction, from the same buffer with the same TBB row
// loop: floor_first_hit shows each pixel's first hit with no cut at all (its
// offset, its intensity, a table lookup, the colour written); floor_copy only
// copies a finished image of that size. Against a direct cast they bound the
// cast/extract ratio any extraction by comparisons can reach.
void BM_ExtractFloorCThead(benchmark::State& state, bool copyOnly)
{
    const BenchDataset& d = cthead();
    const Camera cam = d.camera(int(state.range(0)));
    static std::map<int, HitBuffer> buffers;
    if (!buffers.count(cam.width))
        buffers.emplace(cam.width, castBuffer(*d.volume, cam, paperCast("linear")));
    const HitBuffer& buffer = buffers.at(cam.width);
    const int w = buffer.width(), h = buffer.height();
    const ShadeTable shade(std::span<const Rgb8>(), Rgb8{230, 217, 191});
    Rgb8Image out(w, h);
    const Rgb8Image finished = extractImage(*d.volume, buffer, cam, CutSet(), paperCast("linear")).colour;
    for (auto _ : state) {
        if (copyOnly)
            tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
                for (int y = rows.begin(); y < rows.end(); ++y)
                    std::memcpy(out.pixel(0, y), finished.pixel(0, y), std::size_t(3 * w));
            });
        else
            extractFloorFirstHit(buffer, shade, out);
        benchmark::DoNotOptimize(out.rgb.data());
    }
}

// The ray bounds alone (render/ray_bounds.h): what every cast of the view
// pays before its first ray.
void BM_RayBoundsCThead(benchmark::State& state, bool skinAndBone)
{
    const BenchDataset& d = cthead();
    const RenderVolume& volume = skinAndBone ? ctheadSkinAndBone() : *d.volume;
    const Camera cam = d.camera(int(state.range(0)));
    for (auto _ : state) {
        const RayBounds b(volume, cam);
        benchmark::DoNotOptimize(&b);
    }
}

#define SIZES ->Arg(300)->Arg(1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()
// The sizes between as well, where packets start to pay (castsImageInPackets).
#define SWEEP_SIZES                                                                                          \
    ->Arg(300)                                                                                               \
        ->Arg(450)                                                                                           \
        ->Arg(600)                                                                                           \
        ->Arg(800)                                                                                           \
        ->Arg(1024)                                                                                          \
        ->Unit(benchmark::kMillisecond)                                                                      \
        ->MeasureProcessCPUTime()                                                                            \
        ->UseRealTime()
BENCHMARK_CAPTURE(BM_CastCThead, auto, TraversalKind::Auto, 0) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, flat, TraversalKind::Flat, 0) SWEEP_SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, hierarchical, TraversalKind::Hierarchical, 0) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, flat_single_thread, TraversalKind::Flat, 1) SIZES;
// One ray at a time instead of 4x4 packets (CastOptions::packets false).
BENCHMARK_CAPTURE(BM_CastCThead, flat_one_by_one, TraversalKind::Flat, 0, false, false, true, false)
SWEEP_SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, flat_single_thread_one_by_one, TraversalKind::Flat, 1, false, false, true,
                  false)
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, hierarchical_single_thread, TraversalKind::Hierarchical, 1) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_flat_single_thread, TraversalKind::Flat, 1, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_hierarchical_single_thread, TraversalKind::Hierarchical, 1, true)
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_auto, TraversalKind::Auto, 0, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_flat, TraversalKind::Flat, 0, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_flat_one_by_one, TraversalKind::Flat, 0, true, false, true, false)
SIZES;
// The buffer's spans tested one at a time as they are walked (CastOptions::spanLanes false).
BENCHMARK_CAPTURE(BM_CastCThead, buffer_auto_one_span, TraversalKind::Auto, 0, true, false, false) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_flat_single_thread_one_span, TraversalKind::Flat, 1, true, false,
                  false)
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_hierarchical_single_thread_one_span, TraversalKind::Hierarchical, 1,
                  true, false, false)
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, skin_and_bone, TraversalKind::Auto, 0, false, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, skin_and_bone_single_thread, TraversalKind::Flat, 1, false, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_skin_and_bone_single_thread, TraversalKind::Flat, 1, true, true)
SIZES;
// The exact finder (the scenes' default) in packets against one ray at a
// time, each with the traversal `auto` picks for it.
BENCHMARK_CAPTURE(BM_CastCThead, exact, TraversalKind::Auto, 0, false, false, true, true, "exact")
SWEEP_SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, exact_one_by_one, TraversalKind::Auto, 0, false, false, true, false, "exact")
SWEEP_SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_exact, TraversalKind::Auto, 0, true, false, true, true, "exact")
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_exact_one_by_one, TraversalKind::Auto, 0, true, false, true, false,
                  "exact")
SIZES;
// Several surfaces in packets against one ray at a time.
BENCHMARK_CAPTURE(BM_CastCThead, skin_and_bone_one_by_one, TraversalKind::Flat, 0, false, true, true, false)
SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_skin_and_bone, TraversalKind::Auto, 0, true, true) SIZES;
BENCHMARK_CAPTURE(BM_CastCThead, buffer_skin_and_bone_one_by_one, TraversalKind::Flat, 0, true, true, true,
                  false)
SIZES;
BENCHMARK_CAPTURE(BM_CastPartsCThead, first_cube, CastPart::FirstCube) SIZES;
BENCHMARK_CAPTURE(BM_CastPartsCThead, first_hit, CastPart::FirstHit) SIZES;
BENCHMARK_CAPTURE(BM_CastPartsCThead, unshaded, CastPart::Unshaded) SIZES;
BENCHMARK_CAPTURE(BM_CastPartsCThead, shaded, CastPart::Shaded) SIZES;
BENCHMARK_CAPTURE(BM_RayBoundsCThead, skin, false) SIZES;
BENCHMARK_CAPTURE(BM_RayBoundsCThead, skin_and_bone, true) SIZES;
#define EXTRACT_SIZES ->Arg(300)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK_CAPTURE(BM_ExtractCThead, uncut, 0, 0) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut1, 1, 0) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut2, 2, 0) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut3, 3, 0) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut1_caps, 1, 0, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut2_caps, 2, 0, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut1_translucent, 1, 0, false, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, uncut_cold, 0, 0, false, false, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut1_cold, 1, 0, false, false, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut2_cold, 2, 0, false, false, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractFloorCThead, floor_first_hit, false) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractFloorCThead, floor_copy, true) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, uncut_single_thread, 0, 1) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut1_single_thread, 1, 1) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut2_single_thread, 2, 1) EXTRACT_SIZES;
BENCHMARK_CAPTURE(BM_ExtractCThead, cut3_single_thread, 3, 1) EXTRACT_SIZES;

}  // namespace
}  // namespace isocut

BENCHMARK_MAIN();
