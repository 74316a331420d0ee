// The distributed cast's costs, measured side by side in one process (issue
// 18: "a model for N nodes from measured per-brick cast times and measured
// merge/transfer costs"): for N bricks of a volume, each brick's partial
// buffer cast with this machine's cores (what one node of N would do), the
// whole volume's cast beside them, the merge of every band, and the bytes
// each rank would send. The model of N nodes is then
//
//   T(N) = slowest brick's cast + (its bytes sent + its band to rank 0) / link
//          + merge / N
//
// with the link's bandwidth an assumption the table states. The bricks'
// merged buffer is checked against the whole volume's in the same run.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/suite.h"
#include "distrib/brick_merge.h"
#include "distrib/brick_plan.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

namespace isocut {

namespace {

// A link of 100 Gb/s (InfiniBand EDR, 100 GbE): the model's transfer rate.
constexpr double kLinkBytesPerSecond = 12.5e9;

// What a brick must hold for the hierarchical cast this suite times: the
// density and the masks. The flat traversal's bits are left out: built only
// where `auto`'s probe or a flat cast asks for them, which differs between a
// volume and its bricks, they would compare a volume that has them with
// bricks that may not (the table gives their sizes in a column of their own).
std::size_t dataBytes(const RenderVolume& v)
{
    const RenderMemory m = v.memory();
    return m.grid + m.masks;
}

// A brick read as the readers read it: its voxels widened out to leaf faces
// (volume/open_volume.h: a box ending inside a leaf would split the constant
// tiles it crosses into leaves).
std::shared_ptr<const RenderVolume> clippedBrick(const RenderVolume& whole, const std::vector<float>& Ts,
                                                 const openvdb::CoordBBox& domain,
                                                 const openvdb::CoordBBox& voxels, const CubeBox& owned)
{
    openvdb::FloatGrid::Ptr g = whole.density().deepCopy();
    if (voxels.empty())
        g->clear();
    else
        g->clip(openvdb::CoordBBox(voxels.min() & ~7, voxels.max() | 7));
    return std::make_shared<const RenderVolume>(g, Ts, BrickRegion{domain, owned});
}

}  // namespace

std::vector<Table> runBricks(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;
    const int size = opt.quick ? 64 : 512;
    const std::vector<int> counts = opt.quick ? std::vector<int>{1, 2, 3, 4} : std::vector<int>{1, 2, 4, 8};
    struct Layout {
        int n;
        BrickShape shape;
        BrickBalance balance;
    };
    std::vector<Layout> layouts;
    for (int n : counts)
        for (BrickShape shape : {BrickShape::Slab, BrickShape::Grid})
            for (BrickBalance b : {BrickBalance::Work, BrickBalance::Memory})
                if (n > 1 || (b == BrickBalance::Work && shape == BrickShape::Slab))
                    layouts.push_back({n, shape, b});  // one brick is the whole either way
    std::vector<BenchDataset> sets;
    if (opt.quick) {
        for (const char* spec : {"torus:res=48", "nested:res=40"}) sets.push_back(generatedDataset(spec));
    } else {
        for (const std::string& name : paperDatasetNames()) {
            opt.say("bricks: loading " + name);
            sets.push_back(paperDataset(name, opt.volumesDir, name == "CThead"));
        }
        // A sparse volume: a narrow-band level set, R = 300 voxels.
        opt.say("bricks: a level-set sphere");
        auto ls =
            openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(300.f, openvdb::Vec3f(0), 1.f, 3.f);
        BenchDataset d;
        d.name = "level set R=300";
        d.source = "createLevelSetSphere";
        d.thresholds = {0.f};
        d.volume = std::make_shared<const RenderVolume>(ls, d.thresholds);
        d.viewFrom = {0.6, -0.8, 0.4};
        d.up = {0, 0, 1};
        sets.push_back(std::move(d));
    }

    Table t;
    t.name = "bricks";
    t.title = "The cast over N bricks, measured brick by brick in one process (" + std::to_string(size) +
              "², linear finder, every hit), and the model of N nodes";
    t.columns = {"dataset",
                 "bricks",
                 "shape",
                 "balance",
                 "whole ms",
                 "slowest brick ms",
                 "bricks' sum ms",
                 "merge ms",
                 "sent bytes/pixel",
                 "largest brick memory",
                 "largest / (1/N)",
                 "bricks' memory",
                 "largest flat bits / whole's",
                 "model ms",
                 "model speed-up",
                 "identical"};
    for (const BenchDataset& d : sets) {
        const RenderVolume& whole = *d.volume;
        const Camera cam = d.camera(size);
        CastOptions o = paperCast("linear", TraversalKind::Hierarchical);
        const HitBuffer reference = castBuffer(whole, cam, o);
        const CubeBox cubes = whole.cubeBox();
        const openvdb::CoordBBox domain = whole.density().evalActiveVoxelBoundingBox();
        std::vector<float> Ts;
        for (const RenderSurface& s : whole.surfaces()) Ts.push_back(s.threshold);
        const auto signs = raySigns(whole, cam, 0, cam.height);
        std::array<std::vector<std::uint64_t>, 3> weights[2];  // [memory][axis]
        for (int a = 0; a < 3; ++a)
            for (BrickBalance b : {BrickBalance::Work, BrickBalance::Memory})
                weights[b == BrickBalance::Memory][std::size_t(a)] = layerWeights(whole, cubes, a, b);
        for (const auto& [n, shape, balance] : layouts) {
            std::array<int, 3> slab{1, 1, 1};
            slab[std::size_t(longestAxis(cubes))] = n;
            const std::array<int, 3> grid = shape == BrickShape::Grid ? gridShape(cubes, n) : slab;
            const std::string shapeText =
                std::to_string(grid[0]) + "×" + std::to_string(grid[1]) + "×" + std::to_string(grid[2]);
            // A grid that is the slab (a prime n) was measured as the slab.
            if (shape == BrickShape::Grid && grid == slab) continue;
            opt.say("bricks: " + d.name + ", " + std::to_string(n) + " bricks as " + shapeText + " by " +
                    brickBalanceName(balance));
            const BrickPlan plan = balancedBricks(cubes, weights[balance == BrickBalance::Memory], grid);
            std::vector<std::shared_ptr<const RenderVolume>> bricks;
            std::size_t largest = 0, held = 0, largestBits = 0;
            for (int b = 0; b < n; ++b) {
                bricks.push_back(
                    clippedBrick(whole, Ts, domain, plan.voxels(b, domain), plan.owned(b, cubes)));
                largest = std::max(largest, dataBytes(*bricks.back()));
                held += dataBytes(*bricks.back());
                largestBits = std::max(largestBits, bricks.back()->flatBitsBytes());
            }
            const auto orders = brickOrders(plan);
            std::vector<HitBuffer> parts(static_cast<std::size_t>(n));
            std::vector<std::function<void()>> fns{[&] { castBuffer(whole, cam, o); }};
            for (int b = 0; b < n; ++b)
                fns.push_back(
                    [&, b] { parts[std::size_t(b)] = castBuffer(*bricks[std::size_t(b)], cam, o); });
            const std::vector<Timing> tm = timeSideBySide(repeats, fns);
            HitBuffer merged;
            const Timing merge =
                timeRepeats(repeats, [&] { merged = mergeBricks(parts, signs, orders, o.maxHitsPerRay); });
            double slowest = 0, sum = 0;
            std::size_t sentMax = 0;
            for (int b = 0; b < n; ++b) {
                slowest = std::max(slowest, tm[std::size_t(b) + 1].median);
                sum += tm[std::size_t(b) + 1].median;
                // Every band but its own goes to another rank.
                const std::size_t bytes = packBuffer(parts[std::size_t(b)]).size();
                sentMax = std::max(sentMax, bytes - bytes / std::size_t(n));
            }
            const double gatherBytes = double(packBuffer(merged).size()) / n;
            const double model =
                slowest + (double(sentMax) + gatherBytes) / kLinkBytesPerSecond + merge.median / n;
            const double pixels = double(cam.width) * cam.height;
            const double wholeBytes = double(std::max<std::size_t>(1, dataBytes(whole)));
            t.add(
                {d.name + (d.real || d.source == "createLevelSetSphere" ? "" : " (stand-in)"),
                 Cell::integer(n), shapeText, brickBalanceName(balance), Cell::ms(tm[0]),
                 Cell::number(slowest * 1e3), Cell::number(sum * 1e3), Cell::ms(merge),
                 Cell::number(double(sentMax) / pixels), Cell::percent(double(largest) / wholeBytes),
                 Cell::number(double(largest) * n / wholeBytes), Cell::number(double(held) / wholeBytes),
                 Cell::number(double(largestBits) / double(std::max<std::size_t>(1, whole.flatBitsBytes()))),
                 Cell::number(model * 1e3), Cell::number(tm[0].median / model),
                 bitwiseEqual(merged, reference) ? "yes" : "NO"});
        }
    }
    t.notes = {
        "Each brick is cast alone with every core of this machine, as one node of N would; the whole "
        "volume's cast is timed in the same rounds. shape: bricks along x × y × z, the slab along the "
        "longest axis or the grid with the smallest cut faces (distrib/brick_plan.h: gridShape; a grid "
        "that is the slab is not repeated), each cut axis balanced on its own layer weights. model ms = "
        "slowest brick + (its bytes sent + its "
        "share of the gather) / 12.5 GB/s (a 100 Gb/s link, assumed) + merge / N. balance: what the "
        "plan shares evenly (distrib/brick_plan.h: work, the transverse cubes; memory, the density's "
        "leaves). largest brick memory: its density grid and masks against the whole volume's (the flat "
        "traversal's bits, built on demand, left out); largest / "
        "(1/N): the same against an even share (1 is ideal; the issue's target is at most 1.5); bricks' "
        "memory: all bricks' bytes over the whole one's (what the ghost layers add). largest flat bits / "
        "whole's: the flat traversal's bit volume of the largest brick against the whole volume's, the "
        "size each would take (each covers its own transverse cubes' box). identical: the merged "
        "buffer equals the whole volume's, bit for bit."};
    return {t};
}

}  // namespace isocut
