// Flat Amanatides–Woo DDA against the hierarchical DDA over the VDB tree:
// per dataset, on a sparsity sweep (from nearly empty to nearly every cube
// transverse) and on a size sweep, for first-hit and all-hit casting, with
// the work counters that explain the times and the choice `auto` makes.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/mask_stats.h"
#include "bench/suite.h"
#include "render/render_volume.h"

#include <algorithm>

namespace isocut {

namespace {

const std::vector<std::string> kColumns{
    "volume",         "transverse %",   "leaf occupancy %", "box %",     "box occupancy %",
    "mode",           "flat ms",        "hdda ms",          "hdda/flat", "flat steps/ray",
    "hdda steps/ray", "hdda skips/ray", "transverse/ray",   "auto",      "auto/best"};

// One volume, both modes: four casts interleaved so the ratios are fair.
void measure(Table& table, const std::string& label, const BenchDataset& d, int imageSize, int repeats)
{
    const Camera cam = d.camera(imageSize);
    CastOptions first;
    first.finder = HitFinder::parse("linear");
    first.shading = false;
    first.depth = true;
    CastOptions all = first;
    all.hitCount = true;
    std::vector<CastStats> stats(4);
    std::vector<std::function<void()>> fns;
    for (int m = 0; m < 2; ++m)
        for (TraversalKind k : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
            CastOptions o = m == 0 ? first : all;
            o.traversal = k;
            fns.push_back(caster(*d.volume, cam, o, &stats[fns.size()]));
        }
    const std::vector<Timing> t = timeSideBySide(repeats, fns);
    const MaskStats ms = maskStats(*d.volume);
    for (int m = 0; m < 2; ++m) {
        const TraversalKind chosen =
            resolveTraversal(*d.volume, TraversalKind::Auto, m == 0 ? RayHits::First : RayHits::All);
        const Timing& tf = t[std::size_t(2 * m)];
        const Timing& th = t[std::size_t(2 * m + 1)];
        const CastStats& sf = stats[std::size_t(2 * m)];
        const CastStats& sh = stats[std::size_t(2 * m + 1)];
        const double rays = double(std::max<std::uint64_t>(1, sf.rays));
        const double best = std::min(tf.median, th.median);
        const double autoT = chosen == TraversalKind::Flat ? tf.median : th.median;
        table.add({label, Cell::number(100 * ms.transverseFraction(), 3),
                   Cell::number(100 * ms.leafOccupancy(), 3), Cell::number(100 * ms.boxFraction(), 3),
                   Cell::number(100 * ms.boxOccupancy(), 3), m == 0 ? "first hit" : "all hits", Cell::ms(tf),
                   Cell::ms(th), Cell::number(medianRatio(th, tf), 3),
                   Cell::number(double(sf.traversal.cubesStepped) / rays, 4),
                   Cell::number(double(sh.traversal.cubesStepped) / rays, 4),
                   Cell::number(double(sh.traversal.nodesSkipped) / rays, 3),
                   Cell::number(double(sf.traversal.cubesVisited) / rays, 3), traversalName(chosen),
                   Cell::number(autoT / best, 3)});
    }
}

Table makeTable(const std::string& name, const std::string& title)
{
    Table t;
    t.name = name;
    t.title = title;
    t.columns = kColumns;
    return t;
}

}  // namespace

std::vector<Table> runTraversal(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;
    const int image = opt.quick ? 128 : 512;

    Table perDataset =
        makeTable("traversal_datasets", "Flat DDA against hierarchical DDA on the datasets (" +
                                            std::to_string(image) + "², linear finder, no shading)");
    for (const std::string& name : paperDatasetNames()) {
        opt.say("traversal: " + name);
        const BenchDataset d = paperDataset(name, opt.volumesDir);
        measure(perDataset, d.real ? name : name + " (stand-in)", d, image, repeats);
    }

    // Sparsity: a small sphere (almost nothing transverse), then value noise
    // of rising frequency, until almost every cube holds surface.
    const int res = opt.quick ? 64 : 256;
    Table sweep = makeTable("traversal_sparsity", "Sparsity sweep at " + std::to_string(res) + "³ (" +
                                                      std::to_string(image) + "²)");
    std::vector<std::string> specs{"sphere:r=0.08", "sphere:r=0.6"};
    for (double f : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0})
        if (f <= res / 2.0) specs.push_back("noise:seed=3,octaves=1,freq=" + Cell::number(f, 3).text);
    for (const std::string& s : specs) {
        opt.say("traversal: sparsity " + s);
        const BenchDataset d = generatedDataset(s + ",res=" + std::to_string(res));
        measure(sweep, s, d, image, repeats);
    }

    // Size: a torus (its surface, and so the transverse cubes, grow as n² in
    // a domain of n³) and noise whose features keep their size in voxels.
    Table sizes = makeTable("traversal_size", "Size sweep (" + std::to_string(image) + "²)");
    for (int n = 64; n <= (opt.quick ? 128 : opt.maxVolume); n *= 2) {
        for (const std::string& s :
             {std::string("torus:res=") + std::to_string(n),
              "noise:seed=3,octaves=1,freq=" + std::to_string(n / 32) + ",res=" + std::to_string(n)}) {
            opt.say("traversal: size " + s);
            const BenchDataset d = generatedDataset(s);
            measure(sizes, s, d, image, repeats);
        }
    }
    for (Table* t : {&perDataset, &sweep, &sizes})
        t->notes = {
            "steps/ray: cells the voxel-level DDA stepped through; skips/ray: empty tree nodes (8³ or "
            "larger) skipped whole; transverse/ray: cubes handed to the hit finder (equal for both). "
            "auto/best: the `auto` traversal's time over the faster of the two (1 = it chose the "
            "winner)."};
    return {perDataset, sweep, sizes};
}

}  // namespace isocut
