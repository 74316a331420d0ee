#include "bench/effects_buffer.h"

#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/paper_cuts.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"

namespace isocut {

std::vector<std::vector<Cell>> bufferEffectRows(const BenchDataset& d, const Camera& cam, int repeats)
{
    const CastOptions plain = paperCast("linear");
    CastOptions normals = plain;
    normals.relight = true;
    CastOptions translucent = plain;
    translucent.translucency = true;
    translucent.looks = {SurfaceLook{{0.95f, 0.8f, 0.7f}, 0.5f}};
    CastOptions caps = plain;
    caps.caps = true;
    CastOptions densityCaps = caps;
    densityCaps.capColour = CapColour::Density;

    struct Row {
        std::string name;
        CastOptions o;
        HitBuffer buffer;
        Timing cast, extract;
    };
    std::vector<Row> rows{{"cast buffer (every hit: depth + intensity)", plain, {}, {}, {}},
                          {"cast buffer + stored normals (relighting)", normals, {}, {}, {}},
                          {"cast buffer + translucency (compositing at extraction)", translucent, {}, {}, {}},
                          {"cast buffer + caps (surface and crossing stored)", caps, {}, {}, {}},
                          {"cast buffer + caps coloured by density (Fig. 7 style)", densityCaps, {}, {}, {}}};
    std::vector<std::function<void()>> casts;
    for (Row& r : rows) casts.push_back([&] { r.buffer = castBuffer(*d.volume, cam, r.o); });
    const auto tc = timeSideBySide(repeats, casts);
    // One cut for every extraction: the near half removed (caps show there).
    const CutSet cut = paperCuts(d).front().cuts;
    std::vector<std::function<void()>> extracts;
    for (Row& r : rows) extracts.push_back([&] { (void)extractImage(*d.volume, r.buffer, cam, cut, r.o); });
    const auto te = timeSideBySide(std::max(repeats, 5) * 3, extracts);

    std::vector<std::vector<Cell>> out;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const HitBuffer& b = rows[i].buffer;
        const double hits = double(b.hitCount()) / double(std::max<std::size_t>(1, b.pixelCount()));
        out.push_back({rows[i].name, Cell::ms(tc[i]), Cell::missing("–"),
                       Cell::number(double(b.size()) / 1e6, 3), Cell::number(hits, 3)});
        out.push_back({"  extract one cut from it (" + std::to_string(b.bytesPerHit()) + " B/hit)",
                       Cell::ms(te[i]), Cell::number(medianRatio(te[i], te[0]), 3), Cell::number(0.0, 3),
                       Cell::number(hits, 3)});
    }
    return out;
}

std::vector<std::string> bufferEffectNotes()
{
    return {
        "buffer rows: extra MB is the buffer's size (channels + offsets); the × bare of an extraction is "
        "against the plain extraction (first row pair), all extractions of the same cut (near half removed) "
        "interleaved."};
}

}  // namespace isocut
