// The distributed cast measured where it runs (issue 18: "the same entry for
// isocut-bench"): under `mpirun -np N isocut-bench distributed`, every round
// casts the scene over the N ranks (castDistributed: each rank opens its
// brick, casts, exchanges bands, merges; rank 0 gathers) and then, while the
// other ranks sleep, casts it on rank 0 alone as one process would, with
// every core rank 0 may use. Both in the same rounds, so their ratio is
// measured, not modelled; the merged buffer is compared with the one
// process's bit for bit.
#include "bench/suite.h"
#include "bench/timing.h"
#include "mpi/density_caps.h"
#include "mpi/distributed_cast.h"
#include "mpi/gather_image.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "scene/scene_file.h"
#include "util/error.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace isocut {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

std::vector<Table> runDistributed(const BenchOptions& opt)
{
    if (!opt.mpi)
        throw Error("distributed: run it under mpirun, e.g. mpirun -np 2 isocut-bench distributed "
                    "--scene volumes/scenes/cthead.json");
    MpiSession& mpi = *opt.mpi;
    const int repeats = opt.quick ? 2 : opt.repeats;
    const int size = opt.quick ? 96 : 512;
    const BrickBalance balance = parseBrickBalance(opt.balance);
    const BrickShape shape = parseBrickShape(opt.bricks);
    std::vector<std::pair<std::string, Scene>> scenes;
    for (const auto& p : opt.scenes)
        scenes.emplace_back(p.filename().string(), loadScene(p, std::filesystem::current_path()));
    if (scenes.empty()) {
        Scene s;
        s.volume.generate = opt.quick ? "torus:res=64" : "nested:res=256";
        scenes.emplace_back(s.volume.generate, s);
    }

    Table t;
    t.name = "distributed";
    t.title = "mpirun -np " + std::to_string(mpi.size()) +
              ": the cast over the ranks against one process on rank 0 (" + std::to_string(size) +
              "², every hit, bricks as a " + brickShapeName(shape) + " by " + brickBalanceName(balance) +
              "; median of " + std::to_string(repeats) + " interleaved rounds)";
    t.columns = {"scene",
                 "ranks",
                 "threads a rank",
                 "one process ms",
                 "ranks ms",
                 "speed-up",
                 "open ms",
                 "cast ms",
                 "exchange ms",
                 "merge ms",
                 "gather ms",
                 "sent bytes/pixel",
                 "peak RSS MB",
                 "identical",
                 "extract, one process ms",
                 "extract, slowest band ms",
                 "image rows to rank 0 ms",
                 "image identical"};
    for (auto& [name, scene] : scenes) {
        scene.camera.width = scene.camera.height = size;
        opt.say("distributed: " + name);
        // Rank 0's whole volume, for the reference cast (prepared once).
        std::shared_ptr<const PreparedScene> whole;
        if (mpi.rank() == 0) whole = std::make_shared<const PreparedScene>(prepareScene(scene));
        std::vector<double> one, ranks, open, cast, exchange, merge, gather, oneExtract, bandExtract, rows;
        double sent = 0, rss = 0;
        bool identical = true, sameImage = true;
        for (int round = 0; round <= repeats; ++round) {  // round 0 warms up
            mpi.idleBarrier();
            const DistributedCast d = castDistributed(mpi, scene, false, balance, shape);
            mpi.idleBarrier();
            double tOne = 0;
            HitBuffer reference;
            if (mpi.rank() == 0) {
                mpi.setThreads(mpi.boundCores());
                const auto t0 = Clock::now();
                reference = castBuffer(*whole->volume, whole->camera, whole->cast);
                tOne = secondsSince(t0);
                mpi.setThreads(0);
            }
            // The scene's cut image: each rank extracts its band, rank 0 stacks
            // the rows; then rank 0 alone, with its cores, the whole image
            // from the whole buffer. Caps coloured by density take the whole
            // volume's range and each cap point's density from its owner
            // (mpi/density_caps.h): the band's time then holds that exchange.
            const CastOptions& opts = d.prepared.cast;
            const bool densityCaps = opts.caps && opts.capColour == CapColour::Density;
            const ValueRange capRange = densityCaps ? distributedCapRange(mpi, d).range : ValueRange{};
            CutImage band;
            mpi.idleBarrier();
            auto t1 = Clock::now();
            if (densityCaps) {
                (void)extractRowsWithDensityCaps(mpi, d, opts.cuts, opts, capRange, band);
            } else {
                const ExtractSettings settings(*d.prepared.volume, opts);
                extractImageRows(d.band, d.bandFirstRow, d.prepared.camera, opts.cuts, settings, band);
            }
            const double tBand = maxOverRanks(mpi, secondsSince(t1));
            t1 = Clock::now();
            const CutImage stacked = gatherImage(mpi, band, size, size);
            const double tRows = secondsSince(t1);
            double tOneExtract = 0;
            CutImage wholeImage;
            if (mpi.rank() == 0) {
                const ExtractSettings wholeSettings(*whole->volume, whole->cast);
                mpi.setThreads(mpi.boundCores());
                t1 = Clock::now();
                extractImage(reference, whole->camera, whole->cast.cuts, wholeSettings, wholeImage);
                tOneExtract = secondsSince(t1);
                mpi.setThreads(0);
            }
            mpi.idleBarrier();
            if (mpi.rank() != 0 || round == 0) continue;
            identical = identical && bitwiseEqual(d.buffer, reference);
            sameImage = sameImage && stacked.colour.rgb == wholeImage.colour.rgb;
            oneExtract.push_back(tOneExtract);
            bandExtract.push_back(tBand);
            rows.push_back(tRows);
            double o = 0, c = 0, e = 0, m = 0, g = 0, work = 0;
            for (const RankReport& r : d.reports) {
                o = std::max(o, r.open);
                c = std::max(c, r.cast);
                e = std::max(e, r.exchange);
                m = std::max(m, r.merge);
                g = std::max(g, r.gather);
                work = std::max(work, r.cast + r.exchange + r.merge + r.gather);
                sent = std::max(sent, double(r.bytesSent) / (double(size) * size));
                rss = std::max(rss, double(r.peakRssBytes) / (1 << 20));
            }
            one.push_back(tOne);
            ranks.push_back(work);
            open.push_back(o);
            cast.push_back(c);
            exchange.push_back(e);
            merge.push_back(m);
            gather.push_back(g);
        }
        if (mpi.rank() != 0) continue;
        t.add({name, Cell::integer(mpi.size()), Cell::integer(mpi.threads()), Cell::number(median(one) * 1e3),
               Cell::number(median(ranks) * 1e3), Cell::number(median(one) / std::max(1e-12, median(ranks))),
               Cell::number(median(open) * 1e3), Cell::number(median(cast) * 1e3),
               Cell::number(median(exchange) * 1e3), Cell::number(median(merge) * 1e3),
               Cell::number(median(gather) * 1e3), Cell::number(sent), Cell::number(rss),
               identical ? "yes" : "NO", Cell::number(median(oneExtract) * 1e3),
               Cell::number(median(bandExtract) * 1e3), Cell::number(median(rows) * 1e3),
               sameImage ? "yes" : "NO"});
    }
    t.notes = {"one process: rank 0 casts the whole scene with every core it is bound to while the other "
               "ranks sleep; ranks: the slowest rank's cast + exchange + merge + gather (the brick's open "
               "is apart, in open ms), each rank with its share of the node's cores. Phase columns: the "
               "slowest rank's, medians over rounds. identical: the merged buffer equals the one process's.",
               "extract: the scene's cut image, by the ranks each from its band (the slowest band) and by "
               "rank 0 alone with its cores from the whole buffer; image rows to rank 0: the bands' rows "
               "stacked on rank 0 (mpi/gather_image.h); image identical: the stacked image equals the one "
               "process's, byte for byte."};
    return {t};
}

}  // namespace isocut
