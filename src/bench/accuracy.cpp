// What each hit finder and normal method gets right, against two references:
// the true trilinear surface (the interpolant the volume defines, found here
// independently of the finders by fine sampling and bisection in double) and
// the analytic surface of the field the volume was sampled from. Per field:
// depth errors (RMS, max) in voxels, missed and extra first hits, the normal's
// angle to the analytic normal, and the time per frame, so that error can be
// read against cost.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/suite.h"
#include "camera/framing.h"
#include "render/hit_normal.h"
#include "render/index_ray.h"
#include "render/ray_loop.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace isocut {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// First side change of the trilinear interpolant along an index ray: 256
// samples per transverse cube, then bisection to ~1e-15. Misses only a pair
// of crossings closer together than 1/256 of a cube.
double trilinearFirstCrossing(const RenderVolume& v, const IndexRay& ray, double T)
{
    const FlatDda dda = v.flatTraversal();
    SampleReader samples(v.samples());
    double found = kInf;
    int state = -1;  // inside-ness at the previous sample; -1 = none yet
    dda.traverse(ray, [&](const CubeSpan& s) {
        const CubeCorners c = samples.corners(s.cube);
        const openvdb::math::Vec3d o = ray.origin - openvdb::math::Vec3d(s.cube[0], s.cube[1], s.cube[2]);
        auto inside = [&](double t) { return trilinear(c, o + ray.dir * t) > T ? 1 : 0; };
        constexpr int N = 256;
        double a = s.tIn;
        if (state < 0) state = inside(a);
        for (int i = 1; i <= N; ++i) {
            double b = i == N ? s.tOut : s.tIn + (s.tOut - s.tIn) * (double(i) / N);
            if (inside(b) != state) {
                for (int it = 0; it < 80; ++it) {
                    const double m = 0.5 * (a + b);
                    if (m <= a || m >= b) break;
                    (inside(m) == state ? a : b) = m;
                }
                found = b;
                return false;
            }
            a = b;
        }
        return true;
    });
    return found;
}

struct Truth {
    double tri = kInf, ana = kInf;
};

struct Measured {
    double t = kInf;
    double angle[2] = {0, 0};  // paper, analytic normals: degrees to the analytic normal
};

struct Errors {
    double sumSqTri = 0, maxTri = 0, sumSqAna = 0, maxAna = 0;
    std::uint64_t nTri = 0, nAna = 0, refHits = 0, missed = 0, extra = 0, nAngle = 0;
    double sumAngle[2] = {0, 0};
    void add(const Errors& o)
    {
        sumSqTri += o.sumSqTri;
        sumSqAna += o.sumSqAna;
        maxTri = std::max(maxTri, o.maxTri);
        maxAna = std::max(maxAna, o.maxAna);
        nTri += o.nTri;
        nAna += o.nAna;
        refHits += o.refHits;
        missed += o.missed;
        extra += o.extra;
        nAngle += o.nAngle;
        sumAngle[0] += o.sumAngle[0];
        sumAngle[1] += o.sumAngle[1];
    }
    double rmsTri() const { return nTri ? std::sqrt(sumSqTri / double(nTri)) : 0; }
    double rmsAna() const { return nAna ? std::sqrt(sumSqAna / double(nAna)) : 0; }
};

double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    const double la = glm::length(a), lb = glm::length(b);
    if (!(la > 0 && lb > 0)) return 0;
    return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0)) * 180.0 / kPi;
}

std::vector<Measured> measureFinder(const BenchDataset& d, const Camera& cam, const HitFinder& hf)
{
    const RenderVolume& v = *d.volume;
    const Field& field = d.generator->field;
    std::vector<Measured> out(std::size_t(cam.width) * std::size_t(cam.height));
    CastStats stats;
    runRayLoop(v, TraversalKind::Flat, hf, PixelRays(v, cam), {}, stats,
               [&](auto& tracer, CastTally& tally, auto&& rays) {
                   rays([&](const LoopRay& r) {
                       SurfaceHit first;
                       bool found = false;
                       tally.counters += tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
                           if (h.kind == HitKind::Touch) return true;
                           first = h;
                           found = true;
                           return false;
                       });
                       Measured& m = out[std::size_t(r.y) * std::size_t(cam.width) + std::size_t(r.x)];
                       if (!found) return;
                       m.t = first.t;
                       const openvdb::math::Vec3d ip = first.indexPoint();
                       const glm::dvec3 p(v.indexToWorld() * glm::dvec4(ip.x(), ip.y(), ip.z(), 1.0));
                       const Vec3d g = fieldGradient(field, Vec3d(p.x, p.y, p.z));
                       const glm::dvec3 outward(-g.x(), -g.y(), -g.z());
                       for (int k = 0; k < 2; ++k) {
                           // The shaded normal is -gradient carried to world space.
                           const openvdb::math::Vec3d gi =
                               indexGradient(tracer.samples(),
                                             k == 0 ? NormalMethod::Paper : NormalMethod::Analytic, first);
                           const glm::dvec3 n = -(v.gradientToWorld() * glm::dvec3(gi.x(), gi.y(), gi.z()));
                           m.angle[k] = angleDeg(n, outward);
                       }
                   });
               });
    return out;
}

std::vector<Truth> truths(const BenchDataset& d, const Camera& cam)
{
    const RenderVolume& v = *d.volume;
    const RayGenerator gen(cam);
    const Field& field = d.generator->field;
    const double T = d.thresholds[0];
    const WorldBox box = v.worldBox();
    std::vector<Truth> out(std::size_t(cam.width) * std::size_t(cam.height));
    tbb::parallel_for(0, cam.height, [&](int y) {
        for (int x = 0; x < cam.width; ++x) {
            const Ray world = gen.pixelRay(x, y);
            const IndexRay ray = indexRay(world, v.worldToIndex());
            Truth& t = out[std::size_t(y) * std::size_t(cam.width) + std::size_t(x)];
            t.tri = trilinearFirstCrossing(v, ray, T);
            // The analytic surface inside the sampled box only (the volume ends there).
            double t0 = 0, t1 = kInf;
            for (int a = 0; a < 3; ++a) {
                const double o = world.origin[a], dir = world.dir[a];
                if (dir == 0) {
                    if (o < box.lo[a] || o > box.hi[a]) t1 = -1;
                    continue;
                }
                double ta = (box.lo[a] - o) / dir, tb = (box.hi[a] - o) / dir;
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            if (t0 < t1)
                t.ana = firstCrossing(field, Vec3d(world.origin.x, world.origin.y, world.origin.z),
                                      Vec3d(world.dir.x, world.dir.y, world.dir.z), t0, t1, T);
        }
    });
    return out;
}

Errors compare(const std::vector<Truth>& truth, const std::vector<Measured>& got, double voxel)
{
    Errors e;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        const Truth& t = truth[i];
        const Measured& m = got[i];
        const bool hit = std::isfinite(m.t);
        if (std::isfinite(t.tri)) {
            ++e.refHits;
            if (!hit) ++e.missed;
        } else if (hit) {
            ++e.extra;
        }
        if (hit && std::isfinite(t.tri)) {
            const double err = std::fabs(m.t - t.tri) / voxel;
            e.sumSqTri += err * err;
            e.maxTri = std::max(e.maxTri, err);
            ++e.nTri;
        }
        if (hit && std::isfinite(t.ana)) {
            const double err = std::fabs(m.t - t.ana) / voxel;
            e.sumSqAna += err * err;
            e.maxAna = std::max(e.maxAna, err);
            ++e.nAna;
        }
        if (hit) {
            e.sumAngle[0] += m.angle[0];
            e.sumAngle[1] += m.angle[1];
            ++e.nAngle;
        }
    }
    return e;
}

}  // namespace

std::vector<Table> runAccuracy(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;
    const int image = opt.quick ? 96 : 256;
    const int res = opt.quick ? 32 : 64;
    const std::vector<std::string> finders{"linear", "exact", "sampled:2", "sampled:4", "sampled:8"};
    const std::vector<std::string> fields{"sphere", "torus", "ml", "hydrogen", "saddle"};

    Table per;
    per.name = "accuracy";
    per.title = "Hit finders against the trilinear and the analytic surface (" + std::to_string(image) +
                "², depth errors in voxels)";
    per.columns = {"field",           "finder",           "ms (paper n)",
                   "ms (analytic n)", "rms vs trilinear", "max vs trilinear",
                   "rms vs analytic", "max vs analytic",  "missed %",
                   "extra %",         "normal° paper",    "normal° analytic"};
    std::vector<Errors> pooled(finders.size());
    std::vector<std::vector<double>> msPaper(finders.size()), msAnalytic(finders.size());

    for (const std::string& fname : fields) {
        const std::string spec = fname + ":res=" + std::to_string(fname == "ml" ? 41 : res);
        opt.say("accuracy: " + spec);
        const BenchDataset d = generatedDataset(spec);
        const Camera cam = d.camera(image);
        const double voxel = d.volume->indexToWorld()[0][0];
        const std::vector<Truth> truth = truths(d, cam);

        std::vector<std::function<void()>> fns;
        for (const std::string& f : finders)
            for (NormalMethod nm : {NormalMethod::Paper, NormalMethod::Analytic}) {
                CastOptions o = paperCast(f, TraversalKind::Flat);
                o.normals = nm;
                fns.push_back(caster(*d.volume, cam, o));
            }
        const std::vector<Timing> t = timeSideBySide(repeats, fns);
        for (std::size_t i = 0; i < finders.size(); ++i) {
            const Errors e = compare(truth, measureFinder(d, cam, HitFinder::parse(finders[i])), voxel);
            pooled[i].add(e);
            msPaper[i].push_back(t[2 * i].median);
            msAnalytic[i].push_back(t[2 * i + 1].median);
            const double hits = double(std::max<std::uint64_t>(1, e.nAngle));
            per.add(
                {fname, finders[i], Cell::ms(t[2 * i]), Cell::ms(t[2 * i + 1]), Cell::number(e.rmsTri(), 3),
                 Cell::number(e.maxTri, 3), Cell::number(e.rmsAna(), 3), Cell::number(e.maxAna, 3),
                 Cell::number(100.0 * double(e.missed) / double(std::max<std::uint64_t>(1, e.refHits)), 3),
                 Cell::number(100.0 * double(e.extra) / double(std::max<std::uint64_t>(1, e.refHits)), 3),
                 Cell::number(e.sumAngle[0] / hits, 3), Cell::number(e.sumAngle[1] / hits, 3)});
        }
    }
    per.notes = {
        "trilinear reference: 256 samples per transverse cube and bisection, in double, independent of "
        "the finders; analytic: the field's own first crossing inside the sampled box. missed/extra: "
        "first hits the finder lacks / has where the trilinear reference has none, in % of the "
        "reference's hits. normal°: mean angle between the shaded normal and the field's analytic "
        "normal at the finder's hit. Times: shaded casts, flat traversal, interleaved per field."};

    Table pareto;
    pareto.name = "accuracy_pareto";
    pareto.title = "Error against time, all fields pooled (time: sum over the fields of the median frame)";
    pareto.columns = {"finder",   "total ms",      "rms vs trilinear", "rms vs analytic",
                      "missed %", "normal° paper", "normal° analytic", "on the Pareto front"};
    std::vector<double> total(finders.size());
    for (std::size_t i = 0; i < finders.size(); ++i)
        for (double s : msPaper[i]) total[i] += s * 1e3;
    for (std::size_t i = 0; i < finders.size(); ++i) {
        bool dominated = false;
        for (std::size_t j = 0; j < finders.size(); ++j)
            if (j != i && total[j] <= total[i] && pooled[j].rmsTri() <= pooled[i].rmsTri() &&
                (total[j] < total[i] || pooled[j].rmsTri() < pooled[i].rmsTri()))
                dominated = true;
        const Errors& e = pooled[i];
        const double hits = double(std::max<std::uint64_t>(1, e.nAngle));
        pareto.add({finders[i], Cell::number(total[i], 3), Cell::number(e.rmsTri(), 3),
                    Cell::number(e.rmsAna(), 3),
                    Cell::number(100.0 * double(e.missed) / double(std::max<std::uint64_t>(1, e.refHits)), 3),
                    Cell::number(e.sumAngle[0] / hits, 3), Cell::number(e.sumAngle[1] / hits, 3),
                    dominated ? "no" : "yes"});
    }
    pareto.notes = {"Pareto front: no other finder is both at least as fast and at least as accurate (rms vs "
                    "the trilinear surface)."};
    return {per, pareto};
}

}  // namespace isocut
