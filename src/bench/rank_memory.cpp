// What each MPI rank holds at its peak when N ranks share a level set read
// from a .vdb (issue 18's memory bound): `mpirun -np N isocut-render` on
// OpenVDB's createLevelSetSphere (R = 500, voxel 1, half width 3: 249 MB of
// grid and masks in one process), for N = 2 .. 16, bricks as a grid and as
// slabs, balanced by memory. Each rank reads its brick by isocut's box read
// (volume/vdb_box_read.h) and, alternated with it in the same run, by
// OpenVDB's clip on read (delayed loading and Grid::clip, ISOCUT_VDB_CLIP=
// openvdb), the read a user of OpenVDB would write.
//
// The bound: each rank's peak RSS, less what the same command costs on a
// 4-voxel sphere at the same N (libraries, Open MPI, TBB: the baseline),
// at most 1.5 x an even share of the whole volume's grid and masks plus the
// rank's share of the merged hit buffer. Every run's buffer is compared with
// one process's, byte for byte.
#include "bench/child_process.h"
#include "bench/suite.h"
#include "util/error.h"
#include "volume/density_grid.h"

#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>

namespace isocut {

namespace {

namespace fs = std::filesystem;

struct RankRow {
    double heldMB = 0, openS = 0, peakMB = 0;
};

struct Run {
    std::vector<RankRow> ranks;
    std::string shape;  // "2x2x2"
    double heldMB = 0;  // one process: the "memory" line
    double bufferMB = 0;
};

std::vector<std::string> words(const std::string& line)
{
    std::istringstream in(line);
    return {std::istream_iterator<std::string>(in), {}};
}

double number(std::string s)
{
    s.erase(std::remove(s.begin(), s.end(), ','), s.end());
    return std::stod(s);
}

// The lines isocut-render prints: "bricks     8 as 2x2x2 by memory ...",
// "ranks      0  <cubes> <voxels> 31.18 MB  <open s> ... 105.56 MB" (peak
// RSS last), "memory     249.05 MB: ...", "buffer ... 1.58 MB (5 bytes/hit)",
// "peak RSS   at the end, by rank: 105.9 MB 106.2 MB ...".
Run parse(const std::string& output)
{
    Run r;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
        const std::vector<std::string> w = words(line);
        if (w.size() > 3 && w[0] == "bricks" && w[2] == "as") r.shape = w[3];
        if (w.size() > 14 && w[0] == "ranks" && std::isdigit(static_cast<unsigned char>(w[1][0])))
            r.ranks.push_back({number(w[4]), number(w[6]), number(w[w.size() - 2])});
        if (w.size() > 2 && w[0] == "memory") r.heldMB = number(w[1]);
        // The peaks at the end of the run (the images extracted and written)
        // replace the table's, taken after the merge.
        if (line.rfind("peak RSS   at the end, by rank:", 0) == 0)
            for (std::size_t i = 7, k = 0; i + 1 < w.size() && k < r.ranks.size(); i += 2, ++k)
                r.ranks[k].peakMB = std::max(r.ranks[k].peakMB, number(w[i]));
        if (!w.empty() && w[0] == "buffer" && line.find(" MB (") != std::string::npos) {
            const std::size_t at = line.rfind(" MB (");
            r.bufferMB = number(words(line.substr(0, at)).back());
        }
    }
    return r;
}

std::string bytesOf(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void writeSphere(const fs::path& file, float radius)
{
    auto grid =
        openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(radius, openvdb::Vec3f(0.f), 1.f, 3.f);
    grid->setName("density");
    openvdb::io::File f(file.string());
    f.write({grid});
}

}  // namespace

std::vector<Table> runRankMemory(const BenchOptions& opt)
{
    const fs::path render = siblingApp("isocut-render");
    if (render.empty()) throw Error("rank-memory: no isocut-render beside isocut-bench");
    initOpenVDB();
    const float radius = opt.quick ? 40.f : 500.f;
    const std::vector<int> counts = opt.quick ? std::vector<int>{2} : std::vector<int>{2, 4, 8, 16};
    const int image = opt.quick ? 128 : 512;
    const fs::path dir = fs::temp_directory_path() / ("isocut-rank-memory-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path sphere = dir / "sphere.vdb", tiny = dir / "tiny.vdb";
    opt.say("rank-memory: writing the level-set sphere R = " + std::to_string(int(radius)));
    writeSphere(sphere, radius);
    writeSphere(tiny, 4.f);

    const std::string size = std::to_string(image) + "x" + std::to_string(image);
    const auto renderArgs = [&](const fs::path& volume, const std::string& tag) {
        return std::vector<std::string>{"--volume",    volume.string(),
                                        "-T",          "0",
                                        "--traversal", "hdda",
                                        "--size",      size,
                                        "--buffer",    (dir / (tag + ".ibuf")).string(),
                                        "-o",          (dir / (tag + ".png")).string()};
    };
    const auto mpirun = [&](int n, const std::string& bricks, const fs::path& volume, bool openvdbClip) {
        std::vector<std::string> args{"-np", std::to_string(n), "--oversubscribe", "--bind-to", "none"};
        if (geteuid() == 0) args.push_back("--allow-run-as-root");
        args.push_back(render.string());
        for (const std::string& a : renderArgs(volume, "ranks")) args.push_back(a);
        for (const std::string& a :
             {std::string("--balance"), std::string("memory"), std::string("--bricks"), bricks})
            args.push_back(a);
        const ChildOutput out =
            runChild("mpirun", args,
                     {{"ISOCUT_NO_PROGRESS", "1"}, {"ISOCUT_VDB_CLIP", openvdbClip ? "openvdb" : "box"}});
        if (out.exitCode != 0)
            throw Error("rank-memory: mpirun -np " + std::to_string(n) + " isocut-render failed (exit " +
                        std::to_string(out.exitCode) + "):\n" + out.output);
        Run r = parse(out.output);
        if (int(r.ranks.size()) != n)
            throw Error("rank-memory: expected " + std::to_string(n) + " rank lines in:\n" + out.output);
        return r;
    };

    opt.say("rank-memory: one process");
    const ChildOutput one =
        runChild(render.string(), renderArgs(sphere, "one"), {{"ISOCUT_NO_PROGRESS", "1"}});
    if (one.exitCode != 0) throw Error("rank-memory: isocut-render failed:\n" + one.output);
    const Run whole = parse(one.output);
    const std::string oneBuffer = bytesOf(dir / "one.ibuf");

    Table t;
    t.name = "rank_memory";
    t.title = "Peak RSS per rank: mpirun -np N isocut-render on a level-set sphere R = " +
              std::to_string(int(radius)) + " read from a .vdb (" + size + ", balanced by memory)";
    t.columns = {"ranks",           "bricks",       "read",
                 "bound MB",        "baseline MB",  "largest above baseline MB",
                 "largest / bound", "ranks within", "largest held MB",
                 "slowest open s",  "identical"};
    for (int n : counts) {
        for (const std::string bricks : {"grid", "slab"}) {
            if (n == 2 && bricks == "slab") continue;  // two bricks are a slab either way
            opt.say("rank-memory: " + std::to_string(n) + " ranks as a " + bricks + ", the baseline");
            const Run base = mpirun(n, bricks, tiny, false);
            double baseline = 0;
            for (const RankRow& r : base.ranks) baseline += r.peakMB;
            baseline /= double(n);
            const double bound = whole.heldMB / double(n) * 1.5 + whole.bufferMB / double(n);
            for (const bool openvdbClip : {false, true}) {
                opt.say("rank-memory: " + std::to_string(n) + " ranks as a " + bricks + ", " +
                        (openvdbClip ? "OpenVDB's clip on read" : "the box read"));
                const Run r = mpirun(n, bricks, sphere, openvdbClip);
                double largest = 0, held = 0, open = 0;
                int within = 0;
                for (const RankRow& row : r.ranks) {
                    largest = std::max(largest, row.peakMB - baseline);
                    held = std::max(held, row.heldMB);
                    open = std::max(open, row.openS);
                    within += row.peakMB - baseline <= bound;
                }
                const bool same = bytesOf(dir / "ranks.ibuf") == oneBuffer;
                t.add({Cell::integer(n), Cell(r.shape), Cell(openvdbClip ? "OpenVDB clip" : "box read"),
                       Cell::number(bound, 3), Cell::number(baseline, 3), Cell::number(largest, 3),
                       Cell::number(largest / bound, 3),
                       Cell(std::to_string(within) + " of " + std::to_string(n)), Cell::number(held, 3),
                       Cell::number(open, 3), Cell(same ? "yes" : "NO")});
            }
        }
    }
    fs::remove_all(dir);
    t.notes = {
        "One process holds " + Cell::number(whole.heldMB, 4).text + " MB of grid and masks and a " +
            Cell::number(whole.bufferMB, 3).text +
            " MB hit buffer. bound: that / N x 1.5 + the buffer / N (issue 18). baseline: the mean rank's "
            "peak "
            "RSS for the same command on a sphere of R = 4 (the process's fixed cost). largest above "
            "baseline: the largest rank's peak RSS less the baseline.",
        "read: 'box read' builds only the tree's nodes that meet the brick (volume/vdb_box_read.h); 'OpenVDB "
        "clip' opens the file for delayed loading, reads the whole topology, then clips "
        "(ISOCUT_VDB_CLIP=openvdb). open: the slowest rank's read and classification. identical: the merged "
        "buffer byte for byte one process's."};
    return {t};
}

}  // namespace isocut
