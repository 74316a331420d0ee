// isocut-render: the offline renderer. A scene file (or flags) in; a PNG image,
// EXR depth and hit-count images out; or, in probe mode, every hit of given
// index-space rays as CSV.
#include "camera/camera_path.h"
#include "camera/turntable.h"
#include "hitbuffer/ibuf_file.h"
#include "image/image_file.h"
#include "measure/measurement.h"
#include "mpi/density_caps.h"
#include "mpi/distributed_cast.h"
#include "mpi/gather_image.h"
#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/probe.h"
#include "render/render_volume.h"
#include "render/scene_overrides.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"
#include "util/error.h"
#include "util/failure.h"
#include "util/format.h"
#include "util/memory_reserve.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

namespace fs = std::filesystem;
using namespace isocut;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// What the renderer holds for the volume, so a user sees where memory goes
// (the grid and masks follow the data; only the flat traversal's bits, built
// when it is used, follow the domain).
void printMemory(const RenderVolume& vol)
{
    const RenderMemory m = vol.memory();
    std::printf("memory     %s: grid %s, masks %s, flat bits %s%s\n", megabytes(m.total()).c_str(),
                megabytes(m.grid).c_str(), megabytes(m.masks).c_str(),
                m.flatBits ? megabytes(m.flatBits).c_str() : "none (not used)",
                m.denseSamples ? (", dense copy " + megabytes(m.denseSamples)).c_str() : "");
}

// The volume's source, its surfaces and what the renderer holds of it.
void printVolume(const PreparedScene& prepared)
{
    const RenderVolume& vol = *prepared.volume;
    std::printf("volume     %s, %zu surface%s (T =", prepared.source.c_str(), vol.surfaceCount(),
                vol.surfaceCount() > 1 ? "s" : "");
    for (float T : prepared.thresholds) std::printf(" %g", T);
    std::printf(")\n");
    printMemory(vol);
}

// --samples dense: the same scene read through a dense copy (measurements).
PreparedScene withSamples(PreparedScene prepared, const std::string& samples)
{
    if (samples == "dense")
        prepared.volume = std::make_shared<const RenderVolume>(
            prepared.volume->withSampleStorage(SampleStorage::DenseCopy));
    return prepared;
}

// The images a buffer gives: the scene's own cuts (unnamed), then each cut
// set, named by its name or its place.
struct ImageJob {
    std::string name;
    CutSet cuts;
};

std::vector<ImageJob> imageJobs(const Scene& scene, const CutSet& cuts)
{
    std::vector<ImageJob> jobs{{"", cuts}};
    for (std::size_t i = 0; i < scene.cutSets.size(); ++i) {
        const std::string name =
            scene.cutSets[i].name.empty() ? "cut" + std::to_string(i + 1) : scene.cutSets[i].name;
        jobs.push_back({name, sceneCuts(scene.cutSets[i].cuts)});
    }
    return jobs;
}

// out.png for the scene's cuts, out-<name>.png for a cut set's.
fs::path jobPath(const fs::path& p, const std::string& name)
{
    if (name.empty()) return p;
    return p.parent_path() / (p.stem().string() + "-" + name + p.extension().string());
}

void printExtract(const ImageJob& job, double seconds, const fs::path& out, const char* note = "")
{
    std::printf("extract    %-14s %3zu plane%s %8.3f ms%s  -> %s\n",
                job.name.empty() ? "(scene cuts)" : job.name.c_str(), job.cuts.planes().size(),
                job.cuts.planes().size() == 1 ? " " : "s", seconds * 1e3, note, out.string().c_str());
}

// With cut sets (or a buffer to save or reopen): one cast into the
// intersection buffer, then every image — the scene's own cuts, then each cut
// set — extracted from it by comparisons alone.
int renderFromBuffer(const Scene& scene, const PreparedScene& prepared, const std::string& output,
                     const std::string& depth, const std::string& saveBuffer, const std::string& loadBuffer,
                     double tLoad, bool quiet)
{
    const RenderVolume& vol = *prepared.volume;
    const std::uint64_t fp = bufferFingerprint(scene, prepared.camera);
    CastOptions opts = prepared.cast;
    opts.depth = !depth.empty() || !scene.output.depth.empty();

    auto t0 = Clock::now();
    HitBuffer buffer;
    BufferStats stats;
    if (!loadBuffer.empty()) {
        buffer = loadHitBuffer(loadBuffer, fp);
    } else {
        buffer = castBuffer(vol, prepared.camera, opts, &stats);
    }
    const double tBuffer = secondsSince(t0);
    if (!saveBuffer.empty()) saveHitBuffer(saveBuffer, buffer, fp);

    const fs::path imagePath = !output.empty() ? fs::path(output) : scene.output.image;
    const fs::path depthPath = !depth.empty() ? fs::path(depth) : scene.output.depth;

    if (!quiet) {
        printVolume(prepared);
        const double pixels = double(buffer.pixelCount());
        if (loadBuffer.empty())
            std::printf(
                "buffer     cast %dx%d in %.4f s (finder %s, traversal %s): %s hits, %.2f hits/pixel, "
                "%s (%d bytes/hit)%s\n",
                buffer.width(), buffer.height(), tBuffer, opts.finder.name().c_str(),
                traversalName(stats.cast.traversalUsed).c_str(), withCommas(buffer.hitCount()).c_str(),
                double(buffer.hitCount()) / pixels, megabytes(buffer.size()).c_str(), buffer.bytesPerHit(),
                stats.droppedHits ? (", " + withCommas(stats.droppedHits) + " dropped").c_str() : "");
        else
            std::printf("buffer     loaded %s in %.4f s: %s hits, %s\n", loadBuffer.c_str(), tBuffer,
                        withCommas(buffer.hitCount()).c_str(), megabytes(buffer.size()).c_str());
        if (!saveBuffer.empty()) std::printf("saved      %s\n", saveBuffer.c_str());
    }
    // One style for every image: only the cuts differ between them.
    const ExtractSettings settings(vol, opts);
    CutImage img;
    for (const ImageJob& job : imageJobs(scene, opts.cuts)) {
        t0 = Clock::now();
        extractImage(buffer, prepared.camera, job.cuts, settings, img);
        const double tExtract = secondsSince(t0);
        const fs::path out = jobPath(imagePath, job.name);
        drawMeasurements(img.colour, prepared.camera, scene.measurements);
        writePng(out, img.colour);
        if (opts.depth) writeExr(jobPath(depthPath, job.name), img.depth);
        if (!quiet) printExtract(job, tExtract, out);
    }
    if (!quiet) std::printf("times      load+classify %.3f s, buffer %.4f s\n", tLoad, tBuffer);
    return 0;
}

// Under mpirun: each rank casts its brick and the ranks merge by bands of rows
// (mpi/distributed_cast.h); then each rank extracts its rows of every image
// from its band and rank 0 stacks them and writes the files
// (mpi/gather_image.h): byte for byte what one process writes. Density-coloured
// caps take the whole volume's range and each cap point's density from the
// rank that owns it (mpi/density_caps.h). Rank 0 gathers the whole buffer
// only to save it (--buffer). What needs the whole volume in one process is
// refused before anything is read.
int renderDistributed(const MpiSession& mpi, const Scene& scene, const std::string& output,
                      const std::string& depth, const std::string& saveBuffer, bool quiet,
                      BrickBalance balance, BrickShape shape)
{
    const auto t0 = Clock::now();
    const DistributedCast d = castDistributed(mpi, scene, !quiet, balance, shape, !saveBuffer.empty());
    const double tAll = secondsSince(t0);
    const bool speaks = mpi.rank() == 0 && !quiet;
    const PreparedScene& prepared = d.prepared;
    const int W = prepared.camera.width, H = prepared.camera.height;
    double tOpen = 0;
    for (const RankReport& r : d.reports) tOpen = std::max(tOpen, r.open);
    if (speaks) {
        std::printf("ranks      %-4s %-27s %11s %9s %8s %8s %9s %8s %8s %11s %10s %9s\n", "rank", "cubes",
                    "voxels", "held", "open s", "cast s", "exchange", "merge s", "gather", "hits", "sent",
                    "peak RSS");
        for (const RankReport& r : d.reports) {
            char box[64];
            std::snprintf(box, sizeof box, "%d,%d,%d..%d,%d,%d", r.owned.lo[0], r.owned.lo[1], r.owned.lo[2],
                          r.owned.hi[0], r.owned.hi[1], r.owned.hi[2]);
            std::printf("ranks      %-4d %-27s %11s %9s %8.3f %8.3f %9.3f %8.3f %8.3f %11s %10s %9s\n",
                        r.rank, box, withCommas(r.voxelsHeld).c_str(), megabytes(r.heldBytes).c_str(), r.open,
                        r.cast, r.exchange, r.merge, r.gather, withCommas(r.hits).c_str(),
                        megabytes(r.bytesSent).c_str(), megabytes(r.peakRssBytes).c_str());
        }
        printVolume(prepared);
        std::uint64_t hits = 0, dropped = 0, bytes = 0;
        for (const RankReport& r : d.reports) {
            hits += r.bandHits;
            dropped += r.bandDropped;
            bytes += r.bandBytes;
        }
        std::printf("buffer     merged %dx%d from the bricks in %.4f s: %s hits, %.2f hits/pixel, %s (%d "
                    "bytes/hit) in %d bands%s\n",
                    W, H, tAll - tOpen, withCommas(hits).c_str(), double(hits) / (double(W) * double(H)),
                    megabytes(bytes).c_str(), d.band.bytesPerHit(), mpi.size(),
                    dropped ? (", " + withCommas(dropped) + " dropped").c_str() : "");
    }
    // Rank 0 alone writes; a failure there (an unwritable path) must reach
    // the ranks waiting for the next image, not leave them in a collective.
    const auto onRank0 = [&](const std::function<void()>& write) {
        std::string error;
        if (mpi.rank() == 0) try {
                write();
            } catch (const std::exception& e) {
                error = e.what();
            }
        agree(mpi, error.empty(), error);
    };
    if (!saveBuffer.empty()) {
        onRank0([&] { saveHitBuffer(saveBuffer, d.buffer, bufferFingerprint(scene, prepared.camera)); });
        if (speaks) std::printf("saved      %s\n", saveBuffer.c_str());
    }

    CastOptions opts = prepared.cast;
    opts.depth = !depth.empty() || !scene.output.depth.empty();
    const bool densityCaps = opts.caps && opts.capColour == CapColour::Density;
    // A brick's settings cannot colour caps by density (its range is not the
    // whole volume's): then every image goes through the cap exchange.
    std::optional<ExtractSettings> settings;
    DistributedCapRange capRange;
    if (densityCaps) {
        capRange = distributedCapRange(mpi, d);
        if (speaks)
            std::printf("caps       by density, range %g..%g: lattice stride %d, %s (value, weight) pairs "
                        "gathered, %.3f s\n",
                        double(capRange.range.lo), double(capRange.range.hi), capRange.stride,
                        withCommas(capRange.gathered).c_str(), capRange.seconds);
    } else {
        settings.emplace(*prepared.volume, opts);
    }
    const fs::path imagePath = !output.empty() ? fs::path(output) : scene.output.image;
    const fs::path depthPath = !depth.empty() ? fs::path(depth) : scene.output.depth;
    CutImage band;
    for (const ImageJob& job : imageJobs(scene, opts.cuts)) {
        auto t = Clock::now();
        double tExtract = 0;
        std::string capNote;
        if (densityCaps) {
            const CapExchange x = extractRowsWithDensityCaps(mpi, d, job.cuts, opts, capRange.range, band);
            tExtract = x.extract;
            char note[160];
            std::snprintf(note, sizeof note, "; cap exchange %.3f ms, %s points (%s remote), %s sent",
                          x.seconds * 1e3, withCommas(x.points).c_str(), withCommas(x.remote).c_str(),
                          megabytes(x.bytesSent).c_str());
            capNote = note;
        } else {
            std::string error;
            try {
                extractImageRows(d.band, d.bandFirstRow, prepared.camera, job.cuts, *settings, band);
            } catch (const std::exception& e) {
                error = e.what();
            }
            agree(mpi, error.empty(), error);
            tExtract = maxOverRanks(mpi, secondsSince(t));
        }
        t = Clock::now();
        CutImage img = gatherImage(mpi, band, W, H);
        const double tGather = secondsSince(t);
        const fs::path out = jobPath(imagePath, job.name);
        onRank0([&] {
            drawMeasurements(img.colour, prepared.camera, scene.measurements);
            writePng(out, img.colour);
            if (opts.depth) writeExr(jobPath(depthPath, job.name), img.depth);
        });
        if (speaks) {
            char note[256];
            std::snprintf(note, sizeof note, " (slowest band; rows to rank 0 %.3f ms%s)", tGather * 1e3,
                          capNote.c_str());
            printExtract(job, tExtract, out, note);
        }
    }
    const std::vector<std::uint64_t> peaks = peakRssByRank(mpi);
    if (speaks) {
        std::printf("peak RSS   at the end, by rank:");
        for (std::uint64_t p : peaks) std::printf(" %s", megabytes(p).c_str());
        std::printf("\n");
        std::printf("times      load+classify %.3f s, buffer %.4f s\n", tOpen, tAll - tOpen);
    }
    return 0;
}

std::string shellQuote(const std::string& s)
{
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

// One frame per camera (a turntable's, or a recorded path's), each cast
// directly with the scene's cuts (fixed in the world, so they stay with the
// volume), to <image>-0000.png ...; then an MP4 beside them when ffmpeg is on
// the PATH.
int renderFrames(const Scene& scene, const PreparedScene& prepared, const fs::path& imagePath,
                 const std::vector<Camera>& cameras, const std::string& what, bool quiet)
{
    const int frames = int(cameras.size());
    const auto t0 = Clock::now();
    const fs::path dir = imagePath.parent_path();
    const std::string stem = imagePath.stem().string(), ext = imagePath.extension().string();
    auto frameName = [&](int k) {
        char n[16];
        std::snprintf(n, sizeof n, "-%04d", k);
        return dir / (stem + n + ext);
    };
    for (int k = 0; k < frames; ++k) {
        const Camera& c = cameras[std::size_t(k)];
        CastOptions o = prepared.cast;
        applySceneOptions(o, scene, c);  // lights at the eye follow it
        CastImage img = castImage(*prepared.volume, c, o);
        drawMeasurements(img.colour, c, scene.measurements);
        writePng(frameName(k), img.colour);
    }
    if (!quiet)
        std::printf("frames     %d (%s) in %.3f s -> %s ... %s\n", frames, what.c_str(), secondsSince(t0),
                    frameName(0).string().c_str(), frameName(frames - 1).string().c_str());
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
        if (!quiet)
            std::printf("mp4        not made: no ffmpeg on the PATH (the PNG frames are the movie)\n");
        return 0;
    }
    const fs::path mp4 = dir / (stem + ".mp4");
    const std::string cmd =
        "ffmpeg -y -loglevel error -framerate 30 -i " + shellQuote((dir / (stem + "-%04d" + ext)).string()) +
        " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " + shellQuote(mp4.string());
    if (std::system(cmd.c_str()) != 0)
        throw Error("ffmpeg failed making " + mp4.string() + " (the frames are there)");
    if (!quiet) std::printf("mp4        %s (ffmpeg)\n", mp4.string().c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    holdMemoryReserve();  // so that running out of memory ends with a message, not SIGABRT
    CLI::App app{
        "isocut-render: render the isosurfaces of a volume directly from its transverse cubes.\n\n"
        "Give a scene file (docs/SCENE.md) or flags; flags override the scene. With neither,\n"
        "the embedded default volume (nested spheres) is rendered.\n\n"
        "Under mpirun -np N the cast runs over N bricks and writes the same files as one process,\n"
        "caps coloured by density included (each cap point's density from the rank that owns it);\n"
        "--rays, --load-buffer, --turntable, --camera-path, --hits, --direct, --samples dense and\n"
        "textures need one process and are refused.\n\n"
        "Examples:\n"
        "  isocut-render volumes/scenes/torus.json -o torus.png\n"
        "  isocut-render -g torus:res=128 --size 512x512 -o torus.png --depth torus-depth.exr\n"
        "  isocut-render --volume cthead.vdb -T 600 --finder linear --traversal flat -o skin.png\n"
        "  isocut-render --volume cthead.vdb --rays rays.txt --csv hits.csv   # probe mode\n"
        "  mpirun -np 4 isocut-render scene.json --buffer s.ibuf   # over 4 bricks, the same output\n"};
    app.get_formatter()->column_width(34);
    std::string sceneFile, output, depth, hits, raysFile, csv;
    SceneOverrides overrides;
    bool quiet = false, direct = false;
    int scale = 1, turntable = 0;
    std::string axis = "up", cameraPath;
    std::string saveBuffer, loadBuffer;
    app.add_option("scene", sceneFile, "Scene file (JSON, docs/SCENE.md)");
    app.add_option("--volume", overrides.volume,
                   "Volume file instead of the scene's (any format isocut-convert reads)");
    app.add_option("-g,--generate", overrides.generate, "Generated volume instead, e.g. torus:res=128");
    app.add_option("--format", overrides.format,
                   "Force the input format: raw, stanford, nrrd, tiff, vdb, dicom, nifti, mha, vti, vtk");
    app.add_option("--series", overrides.series,
                   "DICOM: the series to read, by SeriesInstanceUID or index (default: the named file's, "
                   "else the largest; the list is printed when there are several)");
    app.add_flag(
        "--keep-tilt", overrides.keepTilt,
        "DICOM: keep a gantry tilt as a sheared grid, every voxel where it was scanned (no resampling; "
        "without it a tilted series is refused)");
    app.add_option("--frame", overrides.frame,
                   "NIfTI 4-D: the volume to read (0-based; required when there are several)");
    app.add_option("--grid", overrides.grid,
                   "VDB: the float grid to read (default 'density', else the first float grid)");
    app.add_option("-T,--threshold", overrides.thresholds,
                   "Surface threshold(s); replace the scene's surfaces");
    app.add_option("--finder", overrides.finder,
                   "Hit finder: linear (the paper), exact (cubic roots), sampled:N");
    app.add_option("--traversal", overrides.traversal,
                   "flat (Amanatides-Woo over bits), hdda (over the VDB tree), auto");
    app.add_option("--normals", overrides.normals,
                   "paper (central differences) or analytic (trilinear gradient)");
    app.add_option("--size", overrides.size, "Image size WxH, e.g. 300x300");
    app.add_flag("--no-shading", overrides.noShading, "Depth and hit counts only: no normals, flat colour");
    app.add_option("-o,--output", output, "PNG colour image (default: the scene's output.image)");
    app.add_option("--depth", depth, "EXR depth image: t of the first hit, +inf where none");
    app.add_option("--hits", hits, "EXR hit-count image: hits along each ray");
    app.add_option("--rays", raysFile, "Probe mode: rays in index space, one 'ox oy oz dx dy dz' per line");
    app.add_option("--csv", csv, "Probe mode output: ray,t,x,y,z,nx,ny,nz,surface (default: stdout)");
    app.add_option("--buffer", saveBuffer,
                   "Cast the intersection buffer (every hit of every ray) and save it as .ibuf");
    app.add_option("--load-buffer", loadBuffer,
                   "Reopen a saved .ibuf instead of casting (it must match the scene and camera)");
    app.add_flag("--direct", direct,
                 "Cast each image directly (the paper's 'cast image'), even when the scene has cut sets");
    double flatBudgetMb = double(kDefaultFlatBitsBudget >> 20);
    app.add_option(
           "--flat-budget", flatBudgetMb,
           "MB the flat traversal's dense bit volume may take; past it flat is refused (default 1024)")
        ->check(CLI::PositiveNumber);
    app.add_option("--scale", scale,
                   "Render at K times the scene's image size (1..16), e.g. a big screenshot");
    app.add_option(
        "--turntable", turntable,
        "N frames turning about the target, to <image>-0000.png ... (and <image>.mp4 with ffmpeg)");
    app.add_option("--axis", axis, "Turntable axis: x, y, z or up (the camera's up, default)");
    app.add_option("--camera-path", cameraPath,
                   "A recorded camera path (isocut-view 'v'): one frame per camera, <image>-0000.png ...");
    app.add_flag("-q,--quiet", quiet, "Print only errors");
    std::string samples = "tree";
    app.add_option("--samples", samples,
                   "For measurement: 'dense' reads the density from a dense copy of its box, as before the "
                   "renderer read the tree (the same images; the box's memory)")
        ->check(CLI::IsMember({"tree", "dense"}));
    bool noPackets = false;
    app.add_flag("--no-packets", noPackets,
                 "For measurement: trace one ray at a time instead of 4x4 packets (the same images)");
    std::string balance = "work";
    app.add_option("--balance", balance,
                   "Under mpirun: what the bricks share evenly, 'work' (the transverse cubes a cast walks) "
                   "or 'memory' (the density's leaves a rank holds; slabs: every node of the trees a rank "
                   "would hold, the largest slab the least)")
        ->check(CLI::IsMember({"work", "memory"}));
    std::string bricks = "grid";
    app.add_option("--bricks", bricks,
                   "Under mpirun: how the volume is cut into one brick a rank, 'grid' (the bricks whose cut "
                   "faces are smallest, so the fewest ghost voxels) or 'slab' (along one axis: z for a dense "
                   "file)")
        ->check(CLI::IsMember({"grid", "slab"}));
    // Under mpirun every rank parses the same arguments; MPI starts first so
    // that a rank's failure can reach the others.
    std::unique_ptr<MpiSession> mpi;
    if (launchedByMpi()) mpi = std::make_unique<MpiSession>(argc, argv);
    CLI11_PARSE(app, argc, argv);

    try {
        setFlatBitsBudget(std::size_t(flatBudgetMb * double(1 << 20)));
        auto t0 = Clock::now();
        Scene scene;
        // The scene's relative outputs (depth, hits, buffer) go beside the
        // image -o names, not into whatever directory the command ran in.
        if (!sceneFile.empty())
            scene = loadScene(sceneFile, output.empty() ? fs::current_path()
                                                        : fs::absolute(fs::path(output)).parent_path());
        applyOverrides(scene, overrides);
        if (scale < 1 || scale > 16) throw Error("--scale " + std::to_string(scale) + ": expected 1..16");
        if (long(scene.camera.width) * scale > 65536 || long(scene.camera.height) * scale > 65536)
            throw Error("--scale " + std::to_string(scale) + ": the image would pass 65536 pixels a side");
        scene.camera.width *= scale;
        scene.camera.height *= scale;
        if (turntable < 0 || turntable > 100000)
            throw Error("--turntable " + std::to_string(turntable) + ": expected 1..100000 frames");
        if ((turntable > 0 || !cameraPath.empty()) &&
            (!raysFile.empty() || !loadBuffer.empty() || !saveBuffer.empty()))
            throw Error(
                "--turntable and --camera-path render images: not with --rays, --buffer or --load-buffer");
        if (turntable > 0 && !cameraPath.empty()) throw Error("--turntable or --camera-path, not both");
        const std::vector<PathCamera> path =
            cameraPath.empty() ? std::vector<PathCamera>{} : loadCameraPath(cameraPath);
        if (turntable > 0)
            turntableAxis(Camera{}, axis == "up" ? "x" : axis);  // an unknown axis, before the load

        if (mpi) {
            const bool plain = raysFile.empty() && loadBuffer.empty() && turntable == 0 &&
                               cameraPath.empty() && hits.empty() && scene.output.hits.empty() && !direct &&
                               samples == "tree";
            agree(*mpi, plain,
                  "under mpirun isocut-render casts the intersection buffer and extracts its images: "
                  "--rays, --load-buffer, --turntable, --camera-path, --hits, --direct and "
                  "--samples dense need one process");
            if (saveBuffer.empty()) saveBuffer = scene.output.buffer;
            return renderDistributed(*mpi, scene, output, depth, saveBuffer, quiet,
                                     parseBrickBalance(balance), parseBrickShape(bricks));
        }
        PreparedScene prepared = withSamples(prepareScene(scene), samples);
        prepared.cast.packets = !noPackets;
        const RenderVolume& vol = *prepared.volume;
        const double tLoad = secondsSince(t0);

        if (!raysFile.empty()) {
            const auto rays = readRayFile(raysFile);
            ProbeOptions po;
            po.finder = prepared.cast.finder;
            po.traversal = resolveTraversal(vol, prepared.cast.traversal, RayHits::All);
            po.normals = prepared.cast.normals;
            t0 = Clock::now();
            const auto found = probeRays(vol, rays, po);
            const double tProbe = secondsSince(t0);
            if (csv.empty()) {
                std::printf("ray,t,x,y,z,nx,ny,nz,surface\n");
                for (const ProbeHit& h : found)
                    std::printf("%zu,%.17g,%.17g,%.17g,%.17g,%.9g,%.9g,%.9g,%d\n", h.ray, h.t, h.point.x(),
                                h.point.y(), h.point.z(), h.normal.x(), h.normal.y(), h.normal.z(),
                                h.surface);
            } else {
                writeProbeCsv(csv, found);
                if (!quiet)
                    std::printf("probe      %zu rays, %zu hits in %.3f s -> %s\n", rays.size(), found.size(),
                                tProbe, csv.c_str());
            }
            return 0;
        }

        const fs::path framesPath = !output.empty() ? fs::path(output) : scene.output.image;
        if (turntable > 0) {
            const glm::dvec3 ax = turntableAxis(prepared.camera, axis);
            std::vector<Camera> cams;
            for (int k = 0; k < turntable; ++k)
                cams.push_back(turntableFrame(prepared.camera, ax, k, turntable));
            return renderFrames(scene, prepared, framesPath, cams, "turntable about " + axis, quiet);
        }
        if (!path.empty()) {
            std::vector<Camera> cams;
            for (const PathCamera& p : path) cams.push_back(withPath(prepared.camera, p));
            return renderFrames(scene, prepared, framesPath, cams, "camera path " + cameraPath, quiet);
        }

        if (saveBuffer.empty() && !scene.output.buffer.empty() && loadBuffer.empty())
            saveBuffer = scene.output.buffer;
        const bool bufferMode =
            !direct && (!scene.cutSets.empty() || !saveBuffer.empty() || !loadBuffer.empty());
        if (bufferMode)
            return renderFromBuffer(scene, prepared, output, depth, saveBuffer, loadBuffer, tLoad, quiet);

        CastOptions opts = prepared.cast;
        opts.depth = !depth.empty() || !scene.output.depth.empty();
        opts.hitCount = !hits.empty() || !scene.output.hits.empty();
        t0 = Clock::now();
        CastImage img = castImage(vol, prepared.camera, opts);
        const double tCast = secondsSince(t0);

        t0 = Clock::now();
        const fs::path imagePath = !output.empty() ? fs::path(output) : scene.output.image;
        drawMeasurements(img.colour, prepared.camera, scene.measurements);
        writePng(imagePath, img.colour);
        const fs::path depthPath = !depth.empty() ? fs::path(depth) : scene.output.depth;
        if (opts.depth) writeExr(depthPath, img.depth);
        const fs::path hitsPath = !hits.empty() ? fs::path(hits) : scene.output.hits;
        if (opts.hitCount) writeExr(hitsPath, img.hitCount);
        const double tWrite = secondsSince(t0);

        if (!quiet) {
            const CastStats& s = img.stats;
            const double rays = double(s.rays);
            printVolume(prepared);
            std::printf("render     %dx%d, finder %s, traversal %s, normals %s%s\n", prepared.camera.width,
                        prepared.camera.height, opts.finder.name().c_str(),
                        traversalName(s.traversalUsed).c_str(), normalMethodName(opts.normals).c_str(),
                        opts.shading ? "" : ", no shading");
            std::printf(
                "cast       %.4f s: %.2f M rays/s, %.1f cubes stepped/ray, %.2f transverse cubes/ray, "
                "%.2f nodes skipped/ray, %s hits, %.0f%% of the rays in packets\n",
                tCast, rays / tCast / 1e6, double(s.traversal.cubesStepped) / rays,
                double(s.traversal.cubesVisited) / rays, double(s.traversal.nodesSkipped) / rays,
                withCommas(s.hits).c_str(), rays > 0 ? 100.0 * double(s.traversal.packetRays) / rays : 0.0);
            std::printf("times      load+classify %.3f s, cast %.4f s, write %.3f s\n", tLoad, tCast, tWrite);
            std::printf("output     %s", imagePath.string().c_str());
            if (opts.depth) std::printf(", %s", depthPath.string().c_str());
            if (opts.hitCount) std::printf(", %s", hitsPath.string().c_str());
            std::printf("\n");
        }
        return 0;
    } catch (const std::exception& e) {
        // Under mpirun rank 0 speaks for all (agree gathers every rank's message).
        if (!mpi || mpi->rank() == 0)
            std::fprintf(stderr, "isocut-render: error: %s\n", failureMessage(e).c_str());
    }
    return 1;
}
