// The paper's Table 1 on today's machine: cast image, cast buffer, extract
// image (uncut and three cuts), buffer size, a mesher's time and mesh size,
// per dataset, at 300² (the paper's image) and 1024², with the paper's
// figures beside ours.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/marching_cubes.h"
#include "bench/suite.h"
#include "bench/table1_buffer.h"
#include "render/render_volume.h"

#include <cmath>

namespace isocut {

std::vector<Table> runTable1(const BenchOptions& opt)
{
    const std::vector<int> sizes = opt.quick ? std::vector<int>{300} : std::vector<int>{300, 1024};
    const int repeats = opt.quick ? 3 : opt.repeats;

    Table ours;
    ours.name = "table1";
    ours.title = "Table 1 today: cast, buffer, extract, mesh (times in ms, median (min–max) of " +
                 std::to_string(repeats) + " runs)";
    ours.columns = {"dataset",     "image",         "cast image",    "cast exact",    "exact/linear",
                    "cast buffer", "extract uncut", "extract cut 1", "extract cut 2", "extract cut 3",
                    "buffer MB",   "hits/pixel",    "cold extract",  "cast/extract",  "mesh ms",
                    "mesh MB",     "triangles"};
    Table paper;
    paper.name = "table1_paper";
    paper.title = "Against the paper (DEC Alpha 3000/400, 300², 1995): speed-up = paper time / ours, at 300²";
    paper.columns = {"dataset",         "paper cast s",    "ours cast ms",    "speed-up cast",
                     "paper buffer s",  "ours buffer ms",  "speed-up buffer", "paper extract s (uncut/cuts)",
                     "ours extract ms", "paper buffer MB", "ours buffer MB",  "paper MC s",
                     "ours mesh ms",    "paper mesh MB",   "ours mesh MB"};

    for (const std::string& name : paperDatasetNames()) {
        opt.say("table1: loading " + name);
        const BenchDataset d = paperDataset(name, opt.volumesDir);
        opt.say("table1: " + name + " mesh");
        MeshStats mesh;
        {
            std::vector<double> s;
            for (int r = 0; r < std::max(1, repeats / 2); ++r) {
                mesh = meshIsosurface(*d.volume, d.thresholds[0]);
                s.push_back(mesh.seconds);
            }
            mesh.seconds = Timing::of(s).median;
        }
        for (int size : sizes) {
            opt.say("table1: " + name + " " + std::to_string(size) + "² cast");
            const Camera cam = d.camera(size);
            const auto t = timeSideBySide(repeats, {caster(*d.volume, cam, paperCast("linear")),
                                                    caster(*d.volume, cam, paperCast("exact"))});
            opt.say("table1: " + name + " " + std::to_string(size) + "² buffer and cuts");
            const BufferColumns b = bufferColumns(d, cam, repeats);
            const std::string label = d.real ? name : name + " (stand-in)";
            std::vector<Cell> row{label, std::to_string(size) + "²", Cell::ms(t[0]), Cell::ms(t[1]),
                                  Cell::number(medianRatio(t[1], t[0]), 3)};
            for (const Cell& c : b.cells) row.push_back(c);
            row.push_back(b.castOverExtract ? Cell::number(*b.castOverExtract, 4) : Cell::missing("pending"));
            row.push_back(Cell::number(double(mesh.seconds) * 1e3, 3));
            row.push_back(Cell::number(double(mesh.bytes()) / 1e6, 3));
            row.push_back(Cell::integer((long long)mesh.triangleCount()));
            ours.add(row);

            if (size == 300 && d.paper) {
                const PaperRow& p = *d.paper;
                char ex[96];
                std::snprintf(ex, sizeof ex, "%.3g / %.3g / %.3g / %.3g", p.extract[0], p.extract[1],
                              p.extract[2], p.extract[3]);
                paper.add({label, Cell::number(p.castImage, 4), Cell::ms(t[0]),
                           Cell::number(p.castImage / t[0].median, 3), Cell::number(p.castBuffer, 4),
                           b.castBufferMs ? Cell::number(*b.castBufferMs, 3) : Cell::missing("pending"),
                           b.castBufferMs ? Cell::number(p.castBuffer / (*b.castBufferMs * 1e-3), 3)
                                          : Cell::missing("pending"),
                           Cell(ex), b.extractText.empty() ? Cell::missing("pending") : Cell(b.extractText),
                           Cell::number(p.bufferMB, 3),
                           b.bufferMB ? Cell::number(*b.bufferMB, 3) : Cell::missing("pending"),
                           Cell::number(p.mcSeconds, 4), Cell::number(mesh.seconds * 1e3, 3),
                           Cell::number(p.meshMB, 4), Cell::number(double(mesh.bytes()) / 1e6, 3)});
            }
        }
    }
    ours.notes = {
        "cast image: the paper's linear span test and normals, shaded, `auto` traversal; cast exact: the "
        "cubic's "
        "roots instead, timed interleaved with it (exact/linear is the median of per-round ratios).",
        "mesh: OpenVDB's tools::volumeToMesh at the same isovalue (a modern multithreaded mesher that shares "
        "vertices, not 1987's marching cubes); size as an indexed mesh (12 B per point, 4 B per index).",
    };
    for (const auto& n : bufferNotes()) ours.notes.push_back(n);
    return {ours, paper};
}

}  // namespace isocut
