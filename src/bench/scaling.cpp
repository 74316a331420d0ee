// How cost grows: time per frame against image size (on CThead) and against
// volume size (a generated torus, and CThead up-sampled to twice its
// resolution per axis), with the exponent k of time ~ size^k fitted by least
// squares on log-log axes; and classification throughput, the one-off cost
// per volume before any ray.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/suite.h"
#include "render/render_volume.h"
#include "transverse/classify.h"

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

namespace isocut {

namespace {

// The volume's density resampled trilinearly to factor times as many
// voxels per axis (spacing divided by factor, the same world box), with the
// volume's full index -> world map: column a of it is index axis a's world
// step, so an oblique volume keeps its axes.
DenseVolume upsample(const RenderVolume& v, int factor)
{
    const TreeSamples& s = v.samples();
    const auto& origin = s.origin();
    DenseVolume out;
    for (int a = 0; a < 3; ++a) out.dims[a] = (s.dims()[a] - 1) * factor + 1;
    const glm::dmat4& m = v.indexToWorld();
    glm::dvec3 o(m[3]);
    for (int a = 0; a < 3; ++a) {
        const glm::dvec3 step(m[a]);
        out.spacing[a] = glm::length(step) / factor;
        for (int c = 0; c < 3; ++c) out.axes[std::size_t(a)][std::size_t(c)] = step[c] / glm::length(step);
        o += step * double(origin[a]);
    }
    for (int c = 0; c < 3; ++c) out.origin[std::size_t(c)] = o[c];
    out.values.resize(out.voxelCount());
    tbb::parallel_for(0, out.dims[2], [&](int k) {
        SampleReader r(s);
        for (int j = 0; j < out.dims[1]; ++j)
            for (int i = 0; i < out.dims[0]; ++i)
                out.at(i, j, k) = r.trilinear(origin[0] + double(i) / factor, origin[1] + double(j) / factor,
                                              origin[2] + double(k) / factor);
    });
    out.source = "up-sampled x" + std::to_string(factor);
    return out;
}

}  // namespace

std::vector<Table> runScaling(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;

    opt.say("scaling: loading CThead");
    const BenchDataset ct = paperDataset("CThead", opt.volumesDir);
    const std::string ctName = ct.real ? "CThead" : "CThead (stand-in)";
    Table images;
    images.name = "scaling_image";
    images.title = "Time against image size (" + ctName + ", linear finder, shaded, auto traversal)";
    images.columns = {"image", "pixels", "ms", "ns/pixel", "hits/pixel"};
    std::vector<double> px, tx;
    const std::vector<int> sizes =
        opt.quick ? std::vector<int>{64, 128, 256} : std::vector<int>{256, 512, 1024, 2048};
    for (int n : sizes) {
        opt.say("scaling: image " + std::to_string(n) + "²");
        CastStats st;
        const Timing t = timeRepeats(repeats, caster(*ct.volume, ct.camera(n), paperCast("linear"), &st));
        const double pixels = double(n) * n;
        px.push_back(pixels);
        tx.push_back(t.median);
        images.add({std::to_string(n) + "²", Cell::integer((long long)pixels), Cell::ms(t),
                    Cell::number(t.median / pixels * 1e9, 3), Cell::number(double(st.hits) / pixels, 3)});
    }
    images.notes = {"fitted exponent of time against pixel count: " +
                    Cell::number(fittedExponent(px, tx), 3).text};

    Table volumes;
    volumes.name = "scaling_volume";
    const int image = opt.quick ? 128 : 512;
    volumes.title = "Time against volume size (" + std::to_string(image) + "², linear finder, shaded)";
    volumes.columns = {"volume",  "voxels",  "classify ms",    "M voxels/s",    "flat ms",
                       "hdda ms", "auto ms", "flat steps/ray", "transverse/ray"};
    std::vector<double> nx, tf, th, ta;
    for (int n = opt.quick ? 32 : 64; n <= (opt.quick ? 128 : opt.maxVolume); n *= 2) {
        const std::string spec = "torus:res=" + std::to_string(n);
        opt.say("scaling: " + spec);
        const BenchDataset d = generatedDataset(spec);
        const Timing tc = timeRepeats(
            std::max(1, repeats / 2), [&] { classifyTransverse(d.volume->density(), d.thresholds[0]); }, 0);
        const Camera cam = d.camera(image);
        std::vector<CastStats> st(3);
        const auto t = timeSideBySide(
            repeats, {caster(*d.volume, cam, paperCast("linear", TraversalKind::Flat), &st[0]),
                      caster(*d.volume, cam, paperCast("linear", TraversalKind::Hierarchical), &st[1]),
                      caster(*d.volume, cam, paperCast("linear", TraversalKind::Auto), &st[2])});
        const double voxels = double(n) * n * n;
        const double rays = double(std::max<std::uint64_t>(1, st[0].rays));
        nx.push_back(n);
        tf.push_back(t[0].median);
        th.push_back(t[1].median);
        ta.push_back(t[2].median);
        volumes.add({spec, Cell::integer((long long)voxels), Cell::ms(tc),
                     Cell::number(voxels / tc.median / 1e6, 3), Cell::ms(t[0]), Cell::ms(t[1]),
                     Cell::ms(t[2]), Cell::number(double(st[0].traversal.cubesStepped) / rays, 4),
                     Cell::number(double(st[0].traversal.cubesVisited) / rays, 3)});
    }
    volumes.notes = {"fitted exponent of time against the edge n (n³ voxels): flat " +
                     Cell::number(fittedExponent(nx, tf), 3).text + ", hdda " +
                     Cell::number(fittedExponent(nx, th), 3).text + ", auto " +
                     Cell::number(fittedExponent(nx, ta), 3).text + "."};

    // CThead at twice its resolution per axis: 8x the voxels, the same surface.
    {
        opt.say("scaling: " + ctName + " up-sampled x2");
        const BenchDataset up = datasetFromVolume(ctName + " up-sampled x2", upsample(*ct.volume, 2),
                                                  ct.thresholds, ct.viewFrom, ct.up);
        for (const BenchDataset* d : {&ct, &up}) {
            const auto dims = d->volume->samples().dims();
            const double voxels = double(dims[0]) * dims[1] * dims[2];
            const Timing tc = timeRepeats(
                std::max(1, repeats / 2), [&] { classifyTransverse(d->volume->density(), d->thresholds[0]); },
                0);
            const Camera cam = d->camera(image);
            std::vector<CastStats> st(3);
            const auto t = timeSideBySide(
                repeats, {caster(*d->volume, cam, paperCast("linear", TraversalKind::Flat), &st[0]),
                          caster(*d->volume, cam, paperCast("linear", TraversalKind::Hierarchical), &st[1]),
                          caster(*d->volume, cam, paperCast("linear", TraversalKind::Auto), &st[2])});
            const double rays = double(std::max<std::uint64_t>(1, st[0].rays));
            volumes.add({d == &ct ? ctName : d->name, Cell::integer((long long)voxels), Cell::ms(tc),
                         Cell::number(voxels / tc.median / 1e6, 3), Cell::ms(t[0]), Cell::ms(t[1]),
                         Cell::ms(t[2]), Cell::number(double(st[0].traversal.cubesStepped) / rays, 4),
                         Cell::number(double(st[0].traversal.cubesVisited) / rays, 3)});
        }
    }
    std::vector<Table> out{images, volumes};
    for (Table& t : runSparseScaling(opt)) out.push_back(std::move(t));
    return out;
}

}  // namespace isocut
