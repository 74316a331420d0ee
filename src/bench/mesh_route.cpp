// isocut against the mesh route, the peer a user would pick instead (issue
// 15): the isosurface meshed by OpenVDB's volumeToMesh, an Embree BVH over the
// triangles, one primary-ray frame with the same camera — timed interleaved
// with isocut's cast image, cast buffer and extraction of the same view and
// cut, printed as ratios isocut / mesh. Three comparisons per dataset:
//
//   frame        a view change: isocut's whole cast against one Embree frame
//                on the finished BVH, shaded and unshaded (hit + depth);
//   new cut      an extraction from the hit buffer against clipping the mesh
//                by the cut plane, rebuilding the BVH and drawing the frame;
//                and the extraction against the first-hit floor (bench_cast's
//                floor_first_hit, extract_floor.h);
//   first image  from the file on disk: read, classify, cast 300² against
//                read, volumeToMesh, BVH build, one frame.
//
// Quick mode runs generated stand-ins (48³, written to a raw file and read
// back, so the first image is still timed from a file) at 64² and 128².
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/embree_frame.h"
#include "bench/embree_scene.h"
#include "bench/extract_floor.h"
#include "bench/first_cube_walk.h"
#include "bench/frame_agreement.h"
#include "bench/isosurface_mesh.h"
#include "bench/mesh_clip.h"
#include "bench/paper_cuts.h"
#include "bench/picture_pair.h"
#include "bench/stand_in_file.h"
#include "bench/suite.h"
#include "image/image_file.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include <glm/geometric.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>

namespace isocut {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Stage times recorded inside interleaved runs: timeSideBySide's first round
// is its untimed warm-up, so its entry is dropped.
std::vector<double> timedRounds(std::vector<double> v)
{
    if (!v.empty()) v.erase(v.begin());
    return v;
}

struct RouteDataset {
    BenchDataset d;
    VolumeRequest file;   // how to read it from disk again
    float threshold = 0;  // surface 0's, as the renderer holds it
    std::string label;
};

RouteDataset openDataset(const std::string& name, const BenchOptions& opt,
                         const std::filesystem::path& scratch)
{
    RouteDataset r;
    if (!opt.quick && paperDatasetRequest(name, opt.volumesDir, r.file)) {
        r.d = paperDataset(name, opt.volumesDir);
        r.label = name;
    } else {
        const std::string spec = paperDatasetStandIn(name);
        GeneratorSpec g = parseGeneratorSpec(spec);
        if (opt.quick) g.grid.res = {48, 48, 48};
        r.file = writeStandInFile(generate(g), scratch, name);
        initOpenVDB();
        r.d.name = name;
        r.d.source = "generate:" + spec + (opt.quick ? " at 48³" : "") + " (stand-in, read from " +
                     r.file.path.string() + ")";
        r.d.thresholds = {float(g.threshold)};
        r.d.volume = std::make_shared<const RenderVolume>(openVolume(r.file), r.d.thresholds);
        r.d.viewFrom = {0.6, 0.45, 1.0};
        r.d.up = {0, 1, 0};
        r.label = name + " (stand-in)";
    }
    r.threshold = r.d.volume->surfaces()[0].threshold;
    return r;
}

// The smallest voxel edge in world units, to state depth differences in voxels.
double voxelSize(const RenderVolume& v)
{
    const glm::dmat4& m = v.indexToWorld();
    return std::min(
        {glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])), glm::length(glm::dvec3(m[2]))});
}

std::string sizeLabel(int size)
{
    return std::to_string(size) + "²";
}

// What the targets table judges, per dataset and image size.
struct Measured {
    double castOverShaded = 0;         // cast image / Embree shaded frame
    double rebuildOverExtract = 0;     // (clip + rebuild) / extraction
    double rebuildOverFloor = 0;       // (clip + rebuild) / floor_first_hit: the most any extraction reaches
    double extractOverFloor = 0;       // extraction / floor_first_hit
    std::optional<double> firstImage;  // isocut / mesh route
};

std::string judged(bool met, bool quick)
{
    if (quick) return "(quick: not the target's size or data)";
    return met ? "met" : "not met";
}

}  // namespace

std::vector<Table> runMeshRoute(const BenchOptions& opt)
{
    const std::vector<int> sizes = opt.quick ? std::vector<int>{64, 128} : std::vector<int>{300, 1024};
    const int firstSize = opt.quick ? 128 : 300;
    const int repeats = opt.quick ? 3 : opt.repeats;
    const std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("isocut-mesh-route-" + std::to_string(getpid()));
    struct RemoveScratch {
        std::filesystem::path dir;
        ~RemoveScratch()
        {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } removeScratch{scratch};

    const CastOptions shaded = paperCast("linear");
    CastOptions oneByOne = shaded;
    oneByOne.packets = false;
    CastOptions flat = shaded;
    flat.shading = false;
    flat.depth = true;
    MeshFrameOptions meshShaded;  // the same default light and material as CastOptions'
    MeshFrameOptions meshFlat;
    meshFlat.shading = false;
    meshFlat.depth = true;
    const ShadeTable floorShade(std::span<const Rgb8>(), toRgb8(SurfaceLook{}.colour));

    Table frames;
    frames.name = "mesh_route_frame";
    frames.title = "A view change: isocut's cast against an Embree frame on the finished mesh (ms, median "
                   "(min–max) of " +
                   std::to_string(repeats) + " interleaved rounds; ratios isocut / mesh)";
    frames.columns = {"dataset",
                      "image",
                      "triangles",
                      "cast image",
                      "Embree shaded",
                      "cast / Embree shaded",
                      "cast unshaded",
                      "Embree unshaded",
                      "unshaded ratio",
                      "cast buffer",
                      "buffer / Embree shaded",
                      "walk to first cube",
                      "walk / Embree shaded",
                      "walk to first hit",
                      "first hit / Embree shaded",
                      "cast, one ray at a time",
                      "packets / one ray at a time",
                      "coverage differs",
                      "median Δdepth, voxels",
                      "p99 Δdepth, voxels"};
    Table cuts;
    cuts.name = "mesh_route_cut";
    cuts.title = "A new cut (near half removed): extraction from the hit buffer against clip + BVH rebuild + "
                 "frame on the mesh (ms)";
    cuts.columns = {"dataset",
                    "image",
                    "extract (warm)",
                    "floor_first_hit",
                    "extract / floor",
                    "hits/pixel",
                    "floor + depths",
                    "extract / (floor + depths)",
                    "extract (after a rebuild)",
                    "clip",
                    "BVH rebuild",
                    "frame",
                    "clip + rebuild + frame",
                    "isocut / mesh",
                    "(clip + rebuild) / extract",
                    "kept triangles"};
    Table first;
    first.name = "mesh_route_first_image";
    first.title = "Time to the first image from the file on disk, " + sizeLabel(firstSize) +
                  " (ms; stages are medians, totals per-round sums, interleaved)";
    first.columns = {"dataset",      "isocut read", "classify", "cast",       "isocut total", "mesh read",
                     "volumeToMesh", "BVH build",   "frame",    "mesh total", "isocut / mesh"};

    if (!opt.picturesDir.empty()) std::filesystem::create_directories(opt.picturesDir);
    std::map<std::string, std::map<int, Measured>> measured;
    std::vector<std::string> labels;
    for (const std::string& name : paperDatasetNames()) {
        opt.say("mesh-route: loading " + name);
        const RouteDataset r = openDataset(name, opt, scratch);
        labels.push_back(r.label);
        const RenderVolume& volume = *r.d.volume;
        opt.say("mesh-route: " + name + " mesh and BVH");
        const TriangleMesh mesh = isosurfaceMesh(volume.density(), r.threshold);
        const EmbreeScene scene(mesh);
        const CutSet cut = paperCuts(r.d).front().cuts;
        const CutPlane plane = cut.planes().front();

        for (int size : sizes) {
            opt.say("mesh-route: " + name + " " + sizeLabel(size) + " frames");
            const Camera cam = r.d.camera(size);
            CastImage shadedImage, flatImage;
            MeshFrame shadedFrame, flatFrame;
            HitBuffer buffer;
            const auto t =
                timeSideBySide(repeats, {[&] { shadedImage = castImage(volume, cam, shaded); },
                                         [&] { renderMeshFrame(scene, cam, meshShaded, shadedFrame); },
                                         [&] { flatImage = castImage(volume, cam, flat); },
                                         [&] { renderMeshFrame(scene, cam, meshFlat, flatFrame); },
                                         [&] { buffer = castBuffer(volume, cam, shaded); },
                                         [&] { (void)walkToFirstCube(volume, cam); },
                                         [&] { (void)walkToFirstHit(volume, cam, shaded.finder); },
                                         [&] { (void)castImage(volume, cam, oneByOne); }});
            const FrameAgreement agree = compareDepths(flatImage.depth, flatFrame.depth);
            const double voxel = voxelSize(volume);
            Measured& m = measured[r.label][size];
            m.castOverShaded = medianRatio(t[0], t[1]);
            frames.add({r.label,
                        sizeLabel(size),
                        Cell::integer((long long)mesh.triangles.size()),
                        Cell::ms(t[0]),
                        Cell::ms(t[1]),
                        Cell::number(m.castOverShaded, 3),
                        Cell::ms(t[2]),
                        Cell::ms(t[3]),
                        Cell::number(medianRatio(t[2], t[3]), 3),
                        Cell::ms(t[4]),
                        Cell::number(medianRatio(t[4], t[1]), 3),
                        Cell::ms(t[5]),
                        Cell::number(medianRatio(t[5], t[1]), 3),
                        Cell::ms(t[6]),
                        Cell::number(medianRatio(t[6], t[1]), 3),
                        Cell::ms(t[7]),
                        Cell::number(medianRatio(t[0], t[7]), 3),
                        Cell::percent(agree.coverageMismatch, 2),
                        Cell::number(agree.medianDepthDiff / voxel, 2),
                        Cell::number(agree.p99DepthDiff / voxel, 2)});

            opt.say("mesh-route: " + name + " " + sizeLabel(size) + " new cut");
            CutImage extracted;
            Rgb8Image floor(size, size);
            // Warm, as a dragged cut's frames are: the two alternate with
            // nothing else in between.
            const auto warm = timeSideBySide(
                repeats * 5, {[&] { extractImage(volume, buffer, cam, cut, shaded, extracted); },
                              [&] { extractFloorFirstHit(buffer, floorShade, floor); },
                              [&] { extractFloorWithDepths(buffer, floorShade, floor); }});
            std::vector<double> clipS, buildS, frameS;
            MeshFrame cutFrame;
            std::size_t kept = 0;
            const auto cold =
                timeSideBySide(repeats, {[&] { extractImage(volume, buffer, cam, cut, shaded, extracted); },
                                         [&] {
                                             const auto t0 = Clock::now();
                                             const TriangleMesh clipped = clipMesh(mesh, plane);
                                             const auto t1 = Clock::now();
                                             const EmbreeScene rebuilt(clipped);
                                             const auto t2 = Clock::now();
                                             renderMeshFrame(rebuilt, cam, meshShaded, cutFrame);
                                             frameS.push_back(since(t2));
                                             buildS.push_back(std::chrono::duration<double>(t2 - t1).count());
                                             clipS.push_back(std::chrono::duration<double>(t1 - t0).count());
                                             kept = clipped.triangles.size();
                                         }});
            const std::vector<double> clipR = timedRounds(clipS), buildR = timedRounds(buildS);
            std::vector<double> rebuildOver;
            for (std::size_t i = 0; i < clipR.size(); ++i)
                rebuildOver.push_back((clipR[i] + buildR[i]) / cold[0].seconds[i]);
            m.rebuildOverExtract = Timing::of(rebuildOver).median;
            std::vector<double> rebuildSum;
            for (std::size_t i = 0; i < clipR.size(); ++i) rebuildSum.push_back(clipR[i] + buildR[i]);
            m.rebuildOverFloor = Timing::of(rebuildSum).median / warm[1].median;
            m.extractOverFloor = medianRatio(warm[0], warm[1]);
            cuts.add({r.label, sizeLabel(size), Cell::ms(warm[0]), Cell::ms(warm[1]),
                      Cell::number(m.extractOverFloor, 3),
                      Cell::number(double(buffer.hitCount()) / (double(size) * size), 3), Cell::ms(warm[2]),
                      Cell::number(medianRatio(warm[0], warm[2]), 3), Cell::ms(cold[0]),
                      Cell::ms(Timing::of(clipR)), Cell::ms(Timing::of(buildR)),
                      Cell::ms(Timing::of(timedRounds(frameS))), Cell::ms(cold[1]),
                      Cell::number(medianRatio(cold[0], cold[1]), 3), Cell::number(m.rebuildOverExtract, 4),
                      Cell::integer((long long)kept)});

            if (!opt.picturesDir.empty()) {
                const std::string stem = "mesh_route_" + name + "_" + std::to_string(size);
                writePng(opt.picturesDir / (stem + ".png"),
                         sideBySide(shadedImage.colour, shadedFrame.colour));
                writePng(opt.picturesDir / (stem + "_cut.png"),
                         sideBySide(extracted.colour, cutFrame.colour));
            }
        }

        opt.say("mesh-route: " + name + " first image from the file");
        const Camera cam = r.d.camera(firstSize);
        std::vector<double> iRead, iClassify, iCast, mRead, mMesh, mBuild, mFrame;
        (void)timeSideBySide(std::max(3, repeats),
                             {[&] {
                                  const auto t0 = Clock::now();
                                  const openvdb::FloatGrid::Ptr grid = openVolume(r.file);
                                  const auto t1 = Clock::now();
                                  const RenderVolume v(grid, r.d.thresholds);
                                  const auto t2 = Clock::now();
                                  (void)castImage(v, cam, shaded);
                                  iCast.push_back(since(t2));
                                  iClassify.push_back(std::chrono::duration<double>(t2 - t1).count());
                                  iRead.push_back(std::chrono::duration<double>(t1 - t0).count());
                              },
                              [&] {
                                  const auto t0 = Clock::now();
                                  const openvdb::FloatGrid::Ptr grid = openVolume(r.file);
                                  const auto t1 = Clock::now();
                                  const TriangleMesh m = isosurfaceMesh(*grid, r.threshold);
                                  const auto t2 = Clock::now();
                                  const EmbreeScene s(m);
                                  const auto t3 = Clock::now();
                                  MeshFrame f;
                                  renderMeshFrame(s, cam, meshShaded, f);
                                  mFrame.push_back(since(t3));
                                  mBuild.push_back(std::chrono::duration<double>(t3 - t2).count());
                                  mMesh.push_back(std::chrono::duration<double>(t2 - t1).count());
                                  mRead.push_back(std::chrono::duration<double>(t1 - t0).count());
                              }});
        // Totals as per-round sums of the stages: what a user waits for, without
        // the teardown (freeing the grid, the BVH) that the lambdas also pay.
        const auto rounds = [](std::vector<std::vector<double>> parts) {
            std::vector<double> sum;
            for (auto& p : parts) p = timedRounds(p);
            for (std::size_t i = 0; i < parts[0].size(); ++i) {
                double s = 0;
                for (const auto& p : parts) s += p[i];
                sum.push_back(s);
            }
            return Timing::of(sum);
        };
        const Timing iTotal = rounds({iRead, iClassify, iCast}),
                     mTotal = rounds({mRead, mMesh, mBuild, mFrame});
        const double ratio = medianRatio(iTotal, mTotal);
        measured[r.label][sizes.front()].firstImage = ratio;
        first.add({r.label, Cell::ms(Timing::of(timedRounds(iRead))),
                   Cell::ms(Timing::of(timedRounds(iClassify))), Cell::ms(Timing::of(timedRounds(iCast))),
                   Cell::ms(iTotal), Cell::ms(Timing::of(timedRounds(mRead))),
                   Cell::ms(Timing::of(timedRounds(mMesh))), Cell::ms(Timing::of(timedRounds(mBuild))),
                   Cell::ms(Timing::of(timedRounds(mFrame))), Cell::ms(mTotal), Cell::number(ratio, 3)});
    }

    Table targets;
    targets.name = "mesh_route_targets";
    targets.title = "Issue 15's targets, measured in this run";
    targets.columns = {"target", "dataset", "measured", "judged"};
    const int small = sizes.front(), large = sizes.back();
    for (const std::string& label : labels) {
        const Measured& s = measured[label][small];
        const Measured& l = measured[label][large];
        targets.add({"cast image " + sizeLabel(large) + " ≤ 1.5× Embree's shaded frame", label,
                     Cell::number(l.castOverShaded, 3), judged(l.castOverShaded <= 1.5, opt.quick)});
        targets.add({"cast image " + sizeLabel(small) + " ≤ 1.5× Embree's shaded frame", label,
                     Cell::number(s.castOverShaded, 3), judged(s.castOverShaded <= 1.5, opt.quick)});
        if (s.firstImage)
            targets.add({"first image ≤ 0.5× (read + volumeToMesh + BVH + frame)", label,
                         Cell::number(*s.firstImage, 3), judged(*s.firstImage <= 0.5, opt.quick)});
        // Restated in the sixth session (BENCHMARKS.md): the rebuild does not
        // grow with the image and the extraction does, so at the large image
        // even an extraction at the floor falls short of 300×.
        // Where the mesh is small its rebuild is short: when even the floor
        // (one lookup and one write per pixel, warm) is not 300× faster, no
        // extraction can be, and the row says so with that ceiling (restated
        // in the fifteenth session, BENCHMARKS.md).
        const bool reachable = s.rebuildOverFloor >= 300;
        targets.add({"new cut " + sizeLabel(small) + " ≥ 300× faster than clip + rebuild (restated from " +
                         sizeLabel(large) + ")",
                     label, Cell::number(s.rebuildOverExtract, 4),
                     reachable || opt.quick || s.rebuildOverExtract >= 300
                         ? judged(s.rebuildOverExtract >= 300, opt.quick)
                         : "out of reach: clip + rebuild is " + Cell::number(s.rebuildOverFloor, 3).text +
                               "× floor_first_hit"});
        targets.add({"new cut " + sizeLabel(large) + " within 2× of floor_first_hit", label,
                     Cell::number(l.extractOverFloor, 3), judged(l.extractOverFloor <= 2.0, opt.quick)});
    }

    frames.notes = {
        "cast image: isocut's castImage, the paper's linear finder and normals, shaded (one headlight, "
        "Blinn–Phong), `auto` traversal; Embree shaded: rtcIntersect8 packets over 4×2 pixel blocks, 16×16 "
        "tiles in parallel (TBB), the same camera's rays (RayGenerator), the same BlinnPhong headlight and "
        "material on the triangle's geometric normal, the same intensity byte and surface colour. Unshaded: "
        "hit or miss and the depth, on both sides (castImage with shading off and depth on).",
        "The mesh: OpenVDB tools::volumeToMesh at the surface's isovalue (no adaptivity), quads split in "
        "two; "
        "the BVH: rtcCommitScene with Embree's default build quality (MEDIUM), one Embree device for the "
        "process (made once, not timed). isocut allocates a fresh image per cast; the Embree frames reuse "
        "theirs.",
        "cast buffer: every hit of every pixel's ray (castBuffer), the buffer the new cut is extracted from. "
        "coverage differs: pixels one renderer hits and the other misses (silhouettes; volumeToMesh also "
        "closes surfaces at the domain's faces where isocut's stay open); Δdepth: the absolute "
        "difference of the first-hit depths where both hit (median, 99th percentile), in voxels (the "
        "smallest voxel edge).",
        "walk to first cube: every pixel's ray set up as the cast image's, walked alone (one ray at a "
        "time) to its first transverse cube and that cube's corners read (first_cube_walk.h): no finder, "
        "normal or shading. No cast one ray at a time over this traversal is faster; walk / Embree "
        "shaded is how much of a cast-to-Embree target the single ray's walk alone spends.",
        "walk to first hit: the same rays on to the first hit the cast's finder reports, writing its "
        "depth only (first_cube_walk.h); the cast one ray at a time less this is its own work per pixel "
        "(its cut, shader and pixel writes).",
        "cast image: its rays go in packets of 4x4 pixels where they can (CastOptions::packets: sweeping "
        "the flat traversal's bits together, traverse/packet_sweep.h) and where a pixel is small against "
        "the cubes (castsImageInPackets: at most 0.8 cubes apart at the volume's middle: at 1024², and at "
        "300² on hydrogen only); one ray at a time: the same cast with packets off (the same image, bit "
        "for bit). "
        "The buffer goes in packets at both sizes.",
        "All eight timed columns alternate in one loop (A, B, C, D, E, F, G, H, A, ...); each ratio is the "
        "median of per-round ratios.",
    };
    cuts.notes = {
        "The cut: table1's first, a keep plane through the centre that removes the half towards the eye. "
        "isocut: extractImage from the frame's hit buffer into the same image frame after frame. Warm: "
        "alternated with floor_first_hit (extract_floor.h; bench_cast's floor) and floor + depths (the same "
        "floor reading every cache line of each row's depths once, the traffic a cut adds: the floor reads "
        "no depth) and nothing else, as a dragged cut's frames run. hits/pixel: the buffer's. After a "
        "rebuild: alternated with the mesh route's cut, so each extraction follows a BVH build that has "
        "flushed the caches.",
        "Mesh route: clipMesh (keep side (X − P)·N ≥ 0, crossing triangles split, one thread), a new "
        "EmbreeScene (buffers copied, rtcCommitScene), one shaded frame. isocut / mesh: extraction (after a "
        "rebuild) over clip + rebuild + frame, per round; (clip + rebuild) / extract: the issue's ratio, "
        "without the frame.",
    };
    first.notes = {
        "isocut: openVolume of the file (the reader, the density grid), RenderVolume (classification of the "
        "one surface, the `auto` probe), castImage shaded. Mesh route: the same openVolume, volumeToMesh "
        "and the quad split, EmbreeScene (copy + rtcCommitScene), one shaded Embree frame. The two "
        "alternate, each reading the file again (from the page cache after the first round).",
    };
    targets.notes = {"Ratios from the tables above: cast image / Embree shaded; first image isocut / mesh; "
                     "the new cut (clip + rebuild) / extraction after a rebuild, and the warm extraction / "
                     "floor_first_hit. Out of reach: even floor_first_hit (warm) is not 300× faster than "
                     "the mesh's clip + rebuild, so no extraction can be; the 2× floor target then "
                     "stands for it."};
    if (opt.quick) targets.notes.push_back("Quick mode: 48³ stand-ins at 64² and 128²; nothing is judged.");
    return {frames, cuts, first, targets};
}

}  // namespace isocut
