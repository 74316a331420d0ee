#include "bench/table1_buffer.h"

#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/paper_cuts.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"

#include <algorithm>

namespace isocut {

BufferColumns bufferColumns(const BenchDataset& d, const Camera& cam, int repeats)
{
    const CastOptions o = paperCast("linear");
    HitBuffer buffer;
    const Timing cast = timeRepeats(repeats, [&] { buffer = castBuffer(*d.volume, cam, o); });

    BufferColumns b;
    b.cells.push_back(Cell::ms(cast));
    b.castBufferMs = cast.median * 1e3;
    // Extraction is sub-millisecond: more runs, each interleaved with casting
    // the same cut directly, so the ratio is taken under the same load.
    std::vector<NamedCut> cuts{{"uncut", CutSet()}};
    for (auto& c : paperCuts(d)) cuts.push_back(std::move(c));
    std::vector<double> ratios;
    for (const NamedCut& c : cuts) {
        CastOptions direct = o;
        direct.cuts = c.cuts;
        const auto t = timeSideBySide(
            std::max(repeats, 5) * 3,
            {[&] { (void)extractImage(*d.volume, buffer, cam, c.cuts, o); }, caster(*d.volume, cam, direct)});
        // The direct cast is 1000x slower: a few of its runs are enough, but
        // interleaving needs equal counts; the cost is seconds at most.
        b.cells.push_back(Cell::ms(t[0]));
        ratios.push_back(medianRatio(t[1], t[0]));
        if (!b.extractText.empty()) b.extractText += " / ";
        b.extractText += Cell::number(t[0].median * 1e3, 3).text;
    }
    std::sort(ratios.begin(), ratios.end());
    b.castOverExtract = ratios.front();
    b.bufferMB = double(buffer.size()) / 1e6;
    b.cells.push_back(Cell::number(*b.bufferMB, 3));
    b.cells.push_back(Cell::number(double(buffer.hitCount()) / double(buffer.pixelCount()), 3));
    b.bytesPerHit = buffer.bytesPerHit();
    return b;
}

std::vector<std::string> bufferNotes()
{
    return {"cast buffer: every hit of every ray kept (depth + intensity, the paper's layout); extract: the "
            "uncut view and three cuts (near half removed, corner carved towards the eye, a band kept) "
            "extracted from that buffer by comparisons alone, depth-buffer construction included; "
            "cast/extract: the smallest over the four of (direct cast of that cut) / (its extraction), "
            "interleaved. buffer MB counts channels and per-pixel offsets."};
}

}  // namespace isocut
