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
    // Extraction as a user dragging a cut sees it: frame after frame from the
    // same buffer into the same image (warm caches, no allocation), in a loop
    // of its own. Cold: the first extraction after casting something else,
    // into a fresh image, interleaved with the direct cast of the same cut
    // (which also gives the cast time under the same load).
    std::vector<NamedCut> cuts{{"uncut", CutSet()}};
    for (auto& c : paperCuts(d)) cuts.push_back(std::move(c));
    std::vector<double> ratios;
    CutImage frame;
    double coldExtractMs = 0;  // the slowest cut's median
    for (const NamedCut& c : cuts) {
        CastOptions direct = o;
        direct.cuts = c.cuts;
        const Timing warm = timeRepeats(std::max(repeats, 5) * 5,
                                        [&] { extractImage(*d.volume, buffer, cam, c.cuts, o, frame); });
        const auto cold = timeSideBySide(
            std::max(repeats, 3),
            {[&] { (void)extractImage(*d.volume, buffer, cam, c.cuts, o); }, caster(*d.volume, cam, direct)});
        b.cells.push_back(Cell::ms(warm));
        coldExtractMs = std::max(coldExtractMs, cold[0].median * 1e3);
        ratios.push_back(cold[1].median / warm.median);
        if (!b.extractText.empty()) b.extractText += " / ";
        b.extractText += Cell::number(warm.median * 1e3, 3).text;
    }
    std::sort(ratios.begin(), ratios.end());
    b.castOverExtract = ratios.front();
    b.bufferMB = double(buffer.size()) / 1e6;
    b.cells.push_back(Cell::number(*b.bufferMB, 3));
    b.cells.push_back(Cell::number(double(buffer.hitCount()) / double(buffer.pixelCount()), 3));
    b.cells.push_back(Cell::number(coldExtractMs, 3));
    b.bytesPerHit = buffer.bytesPerHit();
    return b;
}

std::vector<std::string> bufferNotes()
{
    return {
        "cast buffer: every hit of every ray kept (depth + intensity, the paper's layout); extract: the "
        "uncut view and three cuts (near half removed, corner carved towards the eye, a band kept) "
        "extracted from that buffer by comparisons alone, depth-buffer construction included, frame after "
        "frame into the same image as the viewer does while a cut is dragged; cold extract: the slowest "
        "cut's median when each extraction follows a direct cast (caches cold) into a fresh image; "
        "cast/extract: the smallest over the four of (direct cast of that cut) / (its extraction). "
        "buffer MB counts channels and per-pixel offsets."};
}

}  // namespace isocut
