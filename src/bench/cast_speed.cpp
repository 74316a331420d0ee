// The cast's speed-ups, each measured against the cast without it (issue 15:
// "measure each step"): the three paper datasets, both traversals, the cast
// image (shaded, first hit) and the cast buffer (every hit), at 300² and
// 1024², the two variants interleaved in one loop. The images and buffers are
// the same either way (tests/render/test_ray_bounds.cpp), so the ratio is
// what the technique buys. Then the tree's reads of the density against a
// dense copy of its box (issue 14's yardstick), the same way.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/suite.h"
#include "render/cast_buffer.h"
#include "render/ray_bounds.h"
#include "render/render_volume.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>

namespace isocut {

std::vector<Table> runCastSpeed(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;
    const std::vector<int> sizes = opt.quick ? std::vector<int>{64, 128} : std::vector<int>{300, 1024};
    std::vector<BenchDataset> sets;
    if (opt.quick) {  // a smoke test: small generated volumes
        for (const char* spec : {"torus:res=48", "nested:res=48", "noise:seed=3,res=40"})
            sets.push_back(generatedDataset(spec));
    } else {
        for (const std::string& name : paperDatasetNames()) {
            opt.say("cast: loading " + name);
            sets.push_back(paperDataset(name, opt.volumesDir));
        }
    }

    std::vector<Table> tables;
    for (int size : sizes) {
        Table t;
        t.name = "cast_speed_" + std::to_string(size);
        t.title = "Depth bounds per cell (start, end, culling) against every ray walking the volume's box (" +
                  std::to_string(size) + "², linear finder, shaded; interleaved)";
        t.columns = {"dataset",
                     "traversal",
                     "cast",
                     "from the box ms",
                     "with depth bounds ms",
                     "speed-up",
                     "steps/ray before → after",
                     "rays culled",
                     "bounds ms"};
        for (const BenchDataset& d : sets) {
            const Camera cam = d.camera(size);
            opt.say("cast: " + d.name + " " + std::to_string(size) + "²");
            const Timing build = timeRepeats(repeats, [&] { RayBounds s(*d.volume, cam); });
            const RayBounds bounds(*d.volume, cam);
            const double culled =
                double(bounds.emptyCells()) / double(std::max<std::uint64_t>(1, bounds.cellCount()));
            for (TraversalKind kind : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
                CastOptions on = paperCast("linear", kind);
                CastOptions off = on;
                off.rayBounds = false;
                CastStats sOff, sOn;
                BufferStats bOff, bOn;
                const std::vector<Timing> tm = timeSideBySide(
                    repeats, {caster(*d.volume, cam, off, &sOff), caster(*d.volume, cam, on, &sOn),
                              [&] { castBuffer(*d.volume, cam, off, &bOff); },
                              [&] { castBuffer(*d.volume, cam, on, &bOn); }});
                const auto steps = [](const CastStats& s) {
                    return Cell::number(double(s.traversal.cubesStepped) /
                                            double(std::max<std::uint64_t>(1, s.rays)),
                                        3)
                        .text;
                };
                const std::string label = d.name + (d.real ? "" : " (stand-in)");
                const char* trav = kind == TraversalKind::Flat ? "flat" : "hierarchical";
                t.add({label, trav, "image", Cell::ms(tm[0]), Cell::ms(tm[1]),
                       Cell::number(medianRatio(tm[0], tm[1])), steps(sOff) + " → " + steps(sOn),
                       Cell::percent(culled), Cell::ms(build)});
                t.add({label, trav, "buffer", Cell::ms(tm[2]), Cell::ms(tm[3]),
                       Cell::number(medianRatio(tm[2], tm[3])), steps(bOff.cast) + " → " + steps(bOn.cast),
                       Cell::percent(culled), Cell::ms(build)});
            }
        }
        t.notes = {"speed-up: median over rounds of (from the box) / (with depth bounds); the bounds' "
                   "own time is inside the second column. rays culled: cells of 4x4 pixels no occupied "
                   "leaf covers, whose rays are never traced."};
        tables.push_back(std::move(t));
    }

    // Issue 14: the tree's reads against the dense copy the renderer read
    // before, the same cast in one loop (render/tree_samples.h).
    for (int size : sizes) {
        Table t;
        t.name = "cast_tree_reads_" + std::to_string(size);
        t.title = "The density read from the tree against a dense copy of its box (" + std::to_string(size) +
                  "², linear finder, shaded; interleaved)";
        t.columns = {"dataset", "traversal",    "cast",    "dense copy ms",
                     "tree ms", "tree / dense", "outputs", "dense copy MB"};
        for (const BenchDataset& d : sets) {
            const Camera cam = d.camera(size);
            opt.say("cast: " + d.name + " " + std::to_string(size) + "², tree against dense copy");
            const RenderVolume& tree = *d.volume;
            const RenderVolume dense = tree.withSampleStorage(SampleStorage::DenseCopy);
            for (TraversalKind kind : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
                const CastOptions o = paperCast("linear", kind);
                const std::vector<Timing> tm = timeSideBySide(
                    repeats, {caster(dense, cam, o), caster(tree, cam, o), [&] { castBuffer(dense, cam, o); },
                              [&] { castBuffer(tree, cam, o); }});
                // The same outputs, checked outside the timed loop.
                const bool sameImage = castImage(dense, cam, o).colour == castImage(tree, cam, o).colour;
                const HitBuffer bd = castBuffer(dense, cam, o), bt = castBuffer(tree, cam, o);
                const auto sameDepths = [](std::span<const float> a, std::span<const float> b) {
                    return a.size() == b.size() &&
                           std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) {
                               return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
                           });
                };
                const bool sameBuffer = std::ranges::equal(bd.offsets(), bt.offsets()) &&
                                        sameDepths(bd.depth(), bt.depth()) &&
                                        std::ranges::equal(bd.intensity(), bt.intensity());
                const std::string label = d.name + (d.real ? "" : " (stand-in)");
                const char* trav = kind == TraversalKind::Flat ? "flat" : "hierarchical";
                const Cell mb = Cell::number(double(dense.memory().denseSamples) / 1e6);
                t.add({label, trav, "image", Cell::ms(tm[0]), Cell::ms(tm[1]),
                       Cell::number(medianRatio(tm[1], tm[0])), sameImage ? "identical" : "DIFFER", mb});
                t.add({label, trav, "buffer", Cell::ms(tm[2]), Cell::ms(tm[3]),
                       Cell::number(medianRatio(tm[3], tm[2])), sameBuffer ? "identical" : "DIFFER", mb});
            }
        }
        t.notes = {
            "tree / dense: median over rounds of the tree's time over the dense copy's (issue 14's "
            "target: at most 1.10). Dense copy: SampleStorage::DenseCopy, the density's box copied "
            "once (tools::copyToDense), read with plain strides as the renderer did before it read the "
            "tree; everything else (masks, bits, traversal, finder, shading) is shared. outputs: the "
            "image's pixels and the buffer's offsets, depths and intensities compared bit for bit."};
        tables.push_back(std::move(t));
    }
    return tables;
}

}  // namespace isocut
