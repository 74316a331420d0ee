// How memory and time grow with a sparse volume's extent: narrow-band
// level-set spheres written by OpenVDB's own tools::createLevelSetSphere
// (voxel size 1, half width 3), R = 100 .. 2000 voxels (bounding boxes up to
// 4001^3, far past what a dense copy could hold). Per sphere, side by side in
// one run: the time OpenVDB takes to read the file against the time isocut
// takes to open it (read, inside-out for a level set, classify, choose the
// traversal), the renderer's memory against the grid's memUsage, a 1024²
// cast, and the peak RSS of isocut-render itself rendering the file (a child
// process, so each sphere's peak is its own). Memory must grow with the
// surface (active voxels, ~R²), not the box (~R³): the fitted exponents say.
#include "bench/cast_timing.h"
#include "bench/child_process.h"
#include "bench/suite.h"
#include "camera/framing.h"
#include "render/render_volume.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"

#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace isocut {

namespace {

double secondsOf(const std::function<void()>& fn)
{
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double mb(double bytes)
{
    return bytes / double(1 << 20);
}

}  // namespace

std::vector<Table> runSparseScaling(const BenchOptions& opt)
{
    const std::vector<double> radii =
        opt.quick ? std::vector<double>{16, 32} : std::vector<double>{100, 200, 500, 900, 1400, 2000};
    const int image = opt.quick ? 128 : 1024;
    const int repeats = opt.quick ? 1 : std::max(1, opt.repeats / 3);
    initOpenVDB();
    const std::filesystem::path render = siblingApp("isocut-render");
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("isocut-sparse-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);

    Table t;
    t.name = "scaling_sparse";
    t.title = "Sparse extents: level-set spheres (createLevelSetSphere, half width 3), " +
              std::to_string(image) + "² casts";
    t.columns = {"R",      "box voxels", "active voxels", "grid MB", "renderer MB", "renderer/grid",
                 "read s", "open s",     "open/read",     "cast ms", "peak RSS MB", "peak/grid"};
    std::vector<double> active, box, memory, cast, extent;
    for (double R : radii) {
        opt.say("scaling: level-set sphere R = " + std::to_string(int(R)));
        const std::filesystem::path file = dir / ("sphere-" + std::to_string(int(R)) + ".vdb");
        std::uint64_t activeVoxels = 0;
        double gridBytes = 0;
        {
            auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
                float(R), openvdb::Vec3f(0.f), 1.f, 3.f);
            grid->setName("density");
            activeVoxels = grid->activeVoxelCount();
            gridBytes = double(grid->memUsage());
            openvdb::io::File f(file.string());
            f.write({grid});
        }
        // OpenVDB reading the whole file (no delayed loading, as isocut reads
        // it: every leaf is touched anyway): the baseline of open.
        const double tRead = secondsOf([&] {
            openvdb::io::File f(file.string());
            f.open(false);
            auto g = f.readGrid("density");
            f.close();
        });
        std::shared_ptr<const RenderVolume> vol;
        const double tOpen = secondsOf([&] {
            VolumeRequest req;
            req.path = file;
            auto g = openVolume(req);
            vol = std::make_shared<const RenderVolume>(g, std::vector<float>{thresholdFor(*g, 0.f)});
        });
        Camera cam;
        cam.width = cam.height = image;
        cam = frameBox(cam, vol->worldBox(), {0.6, -0.5, 0.7});
        CastStats st;
        const Timing tc = timeRepeats(repeats, caster(*vol, cam, paperCast("linear"), &st));
        const RenderMemory m = vol->memory();
        const auto& d = vol->samples().dims();
        const double boxVoxels = double(d[0]) * double(d[1]) * double(d[2]);
        vol.reset();
        std::size_t peak = 0;
        if (!render.empty()) {
            opt.say("scaling: isocut-render on R = " + std::to_string(int(R)) + " (peak RSS)");
            const std::string size = std::to_string(image) + "x" + std::to_string(image);
            peak = childPeakRss(render, {"--volume", file.string(), "-T", "0", "--size", size, "-o",
                                         (dir / "out.png").string(), "-q"});
        }
        std::filesystem::remove(file);
        active.push_back(double(activeVoxels));
        box.push_back(boxVoxels);
        extent.push_back(double(d[0]));
        memory.push_back(double(m.total()));
        cast.push_back(tc.median);
        t.add({Cell::integer((long long)R), Cell::integer((long long)boxVoxels),
               Cell::integer((long long)activeVoxels), Cell::number(mb(gridBytes), 4),
               Cell::number(mb(double(m.total())), 4), Cell::number(double(m.total()) / gridBytes, 3),
               Cell::number(tRead, 3), Cell::number(tOpen, 3), Cell::number(tOpen / tRead, 3), Cell::ms(tc),
               peak ? Cell::number(mb(double(peak)), 4) : Cell::missing("no isocut-render beside the bench"),
               peak ? Cell::number(double(peak) / gridBytes, 3) : Cell::missing()});
    }
    std::filesystem::remove_all(dir);
    t.notes = {
        "fitted exponents: renderer memory ~ active voxels^" +
            Cell::number(fittedExponent(active, memory), 3).text + ", ~ box voxels^" +
            Cell::number(fittedExponent(box, memory), 3).text + "; cast time ~ extent^" +
            Cell::number(fittedExponent(extent, cast), 3).text + ", ~ active voxels^" +
            Cell::number(fittedExponent(active, cast), 3).text + ".",
        "open: openVolume (OpenVDB's read, the level set turned inside-out) + RenderVolume (classification, "
        "auto traversal); read: OpenVDB's io::File::readGrid alone. Peak RSS: isocut-render rendering the "
        "file at the same size, a child process (its own peak, with the image and the process's fixed "
        "cost)."};
    return {t};
}

}  // namespace isocut
