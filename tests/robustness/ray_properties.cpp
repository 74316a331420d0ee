#include "ray_properties.h"

#include "replay.h"

#include "intersect/hit_finder.h"
#include "render/hit_normal.h"
#include "render/probe.h"
#include "render/ray_tracer.h"
#include "render/render_volume.h"
#include "transverse/classify.h"
#include "volume/density_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace isocut::robustness {
namespace {

using openvdb::math::Vec3d;
constexpr double kEps = 0x1p-52;

bool finite3(const Vec3d& v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool sameSpan(const CubeSpan& a, const CubeSpan& b)
{
    return a.cube == b.cube && a.tIn == b.tIn && a.tOut == b.tOut;
}

bool sameHit(const SurfaceHit& a, const SurfaceHit& b)
{
    return a.t == b.t && a.surface == b.surface && a.kind == b.kind && a.cube == b.cube && a.local == b.local;
}

const char* kindName(HitKind k)
{
    return k == HitKind::Enter ? "enter" : k == HitKind::Exit ? "exit" : "touch";
}

std::string describeHit(const SurfaceHit& h)
{
    char buf[256];
    std::snprintf(buf, sizeof buf, "{t=%a s=%d %s cube=(%d,%d,%d) local=(%a,%a,%a)}", h.t, h.surface,
                  kindName(h.kind), h.cube[0], h.cube[1], h.cube[2], h.local[0], h.local[1], h.local[2]);
    return buf;
}

// The trilinear interpolant minus T, in long double with T subtracted first.
long double refValue(const CubeCorners& c, long double x, long double y, long double z, double T)
{
    long double v[8];
    for (int b = 0; b < 8; ++b) v[b] = (long double)c.v[b] - (long double)T;
    const long double e00 = v[0] + x * (v[1] - v[0]), e10 = v[2] + x * (v[3] - v[2]);
    const long double e01 = v[4] + x * (v[5] - v[4]), e11 = v[6] + x * (v[7] - v[6]);
    const long double f0 = e00 + y * (e10 - e00), f1 = e01 + y * (e11 - e01);
    return f0 + z * (f1 - f0);
}

double cornerScale(const CubeCorners& c, double T)
{
    double s = 0;
    for (int b = 0; b < 8; ++b) s = std::max(s, std::fabs(double(c.v[b]) - T));
    return s;
}

// The tolerance of property 3 for a point o + t d in cube-local coordinates.
double valueTolerance(double scale, const Vec3d& localOrigin, const Vec3d& dir, double t)
{
    double m = 0;
    for (int a = 0; a < 3; ++a) m = std::max(m, std::fabs(localOrigin[a]) + std::fabs(t * dir[a]));
    return scale * (kValueTolerance + 24 * kEps * m);
}

// Whether a cube-local LD point lies well inside a cube whose corners all
// equal T (a plateau at T, where F is T exactly whatever the rounding of the
// point): clearly outside. Well inside, 1e-9 from its faces: a crossing into
// or out of the plateau lies on a face, and its t may round an ulp or two
// past the point a sample finds exactly on that face.
bool insidePlateauAtT(const CubeCorners& c, const long double p[3], double T)
{
    for (int b = 0; b < 8; ++b)
        if (double(c.v[b]) != T) return false;
    for (int a = 0; a < 3; ++a)
        if (!(p[a] > 1e-9L && p[a] < 1 - 1e-9L)) return false;
    return true;
}

struct RefPoint {
    double t;
    bool inside;
    std::size_t span;  // index of its span along the ray
    bool atStart;      // u = 0: hits of its own span at the same t come after it
};

}  // namespace

struct RayChecker::Impl {
    HardField field;
    RenderVolume volume;
    SampleReader samples;
    // The flat traversal as the renderers have it (bits over the surfaces'
    // active box), and over bits of the whole domain: a smaller box must not
    // change one span (ray_cells.h).
    FlatDda flat;
    CubeBits wholeBits;
    FlatDda wholeFlat;
    HierarchicalDda hier;
    RayTracer<ExactFinder> exactFlat, exactHier;
    RayTracer<LinearFinder> linearFlat, linearHier;
    RayTracer<SampledFinder> sampledFlat, sampledHier;
    bool closed;
    PropertyStats stats;
    std::uint64_t stepLimit;

    std::vector<CubeSpan> spansFlat, spansHier, spansWhole;
    std::vector<SurfaceHit> hitsA, hitsB;
    std::vector<RefPoint> refPoints;
    std::vector<std::size_t> hitSpans;

    explicit Impl(const HardField& f)
        : field(f), volume(makeDensityGrid(f.volume), f.thresholds), samples(volume.samples()),
          flat(volume.flatTraversal()), wholeBits(wholeDomainBits(volume)), wholeFlat(wholeBits),
          hier(volume.hierarchical()), exactFlat(volume, TraversalKind::Flat, ExactFinder{}),
          exactHier(volume, TraversalKind::Hierarchical, ExactFinder{}),
          linearFlat(volume, TraversalKind::Flat, LinearFinder{}),
          linearHier(volume, TraversalKind::Hierarchical, LinearFinder{}),
          sampledFlat(volume, TraversalKind::Flat, SampledFinder{4}),
          sampledHier(volume, TraversalKind::Hierarchical, SampledFinder{4}), closed(f.closed())
    {
        const auto& d = f.volume.dims;
        stepLimit = std::uint64_t(d[0] + d[1] + d[2]) + 3;
    }

    std::string fail(const std::string& what, const HardRay& r) const
    {
        return what + "\n" + replayText(field, r);
    }

    bool parityApplies(const HardRay& r) const
    {
        if (!closed || r.tMax != std::numeric_limits<double>::infinity()) return false;
        if (r.tMin == -std::numeric_limits<double>::infinity()) return true;
        if (r.tMin > 0) return false;
        const auto& d = field.volume.dims;
        for (int a = 0; a < 3; ++a)
            if (!(0.0 < r.ray.origin[a] && r.ray.origin[a] < double(d[a] - 1))) return true;
        return false;  // starts strictly inside the domain
    }

    static CubeBits wholeDomainBits(const RenderVolume& v)
    {
        const CubeBox& d = v.cubeBox();
        if (d.empty()) return {};
        return toCubeBits(v.unionMask(),
                          openvdb::CoordBBox(openvdb::Coord(d.lo.data()), openvdb::Coord(d.hi.data())));
    }

    // Whether two traversals' spans are the same sequence, bit for bit.
    static bool sameSpans(const std::vector<CubeSpan>& a, const std::vector<CubeSpan>& b, std::size_t& at)
    {
        for (at = 0; at < std::min(a.size(), b.size()); ++at)
            if (!sameSpan(a[at], b[at])) return false;
        return a.size() == b.size();
    }

    std::string checkSpans(const HardRay& r)
    {
        const auto record = [&](auto& traversal, std::vector<CubeSpan>& out) {
            out.clear();
            return traversal.traverse(
                r.ray,
                [&](const CubeSpan& s) {
                    out.push_back(s);
                    return true;
                },
                r.tMin, r.tMax);
        };
        const TraversalCounters a = record(flat, spansFlat);
        const TraversalCounters b = record(hier, spansHier);
        const TraversalCounters w = record(wholeFlat, spansWhole);
        std::ostringstream e;
        std::size_t at = 0;
        if (w.overruns)
            e << "the whole domain's flat traversal overran its step bound";
        else if (!sameSpans(spansFlat, spansWhole, at))
            e << "flat over the surfaces' box and over the whole domain's differ at cube " << at << " (of "
              << spansFlat.size() << " and " << spansWhole.size() << ")";
        if (!e.str().empty()) return e.str();
        if (a.overruns || b.overruns)
            e << "traversal overran its step bound (flat " << a.overruns << ", hierarchical " << b.overruns
              << ")";
        else if (a.cubesStepped > stepLimit || b.cubesStepped > stepLimit)
            e << "cubes stepped " << a.cubesStepped << " / " << b.cubesStepped << " exceed the box bound "
              << stepLimit;
        else if (spansFlat.size() != spansHier.size() || a.cubesVisited != b.cubesVisited)
            e << "flat visits " << spansFlat.size() << " cubes, hierarchical " << spansHier.size();
        else if (!sameSpans(spansFlat, spansHier, at))
            e << "cube " << at << " differs between the traversals";
        if (!e.str().empty()) return e.str();
        const auto& d = field.volume.dims;
        const CubeBox domain{{0, 0, 0}, {d[0] - 2, d[1] - 2, d[2] - 2}};
        double last = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < spansFlat.size(); ++i) {
            const CubeSpan& s = spansFlat[i];
            if (!std::isfinite(s.tIn) || !std::isfinite(s.tOut) || !(s.tIn < s.tOut) || s.tIn < last ||
                s.tIn < r.tMin || s.tOut > r.tMax || !domain.contains(s.cube)) {
                char buf[200];
                std::snprintf(buf, sizeof buf, "bad span %zu: cube (%d,%d,%d) [%a, %a), previous end %a", i,
                              s.cube[0], s.cube[1], s.cube[2], s.tIn, s.tOut, last);
                return buf;
            }
            last = s.tOut;
        }
        stats.cubes += spansFlat.size();
        return "";
    }

    // Property 2 (and 3 for the exact finder) on one finder's hits.
    std::string checkHits(const std::vector<SurfaceHit>& hits, const char* name, bool exact, const HardRay& r)
    {
        const int nS = int(field.thresholds.size());
        std::size_t span = 0;
        double lastT = -std::numeric_limits<double>::infinity();
        std::vector<int> crossings(std::size_t(nS), 0);
        std::vector<HitKind> lastKind(std::size_t(nS), HitKind::Touch);
        const bool parity = parityApplies(r);
        for (const SurfaceHit& h : hits) {
            const std::string where = std::string(name) + " hit " + describeHit(h) + ": ";
            if (!std::isfinite(h.t) || !finite3(h.local)) return where + "not finite";
            if (h.t < lastT) return where + "not sorted by t";
            lastT = h.t;
            for (int a = 0; a < 3; ++a)
                if (!(h.local[a] >= 0.0 && h.local[a] <= 1.0)) return where + "local point outside [0,1]^3";
            while (span < spansFlat.size() && spansFlat[span].cube != h.cube) ++span;
            if (span == spansFlat.size()) return where + "its cube is not on the ray (or out of order)";
            const CubeSpan& s = spansFlat[span];
            // hit.h attributes an Enter to [tIn, tOut) and an Exit to
            // (tIn, tOut]; a root a few ulps of u inside the span can round
            // onto the wrong end in t, which is harmless as long as no
            // crossing is reported twice (the alternation check below).
            // Those are counted, not failed; the closed span is required.
            if ((h.kind == HitKind::Enter && h.t == s.tOut) || (h.kind == HitKind::Exit && h.t == s.tIn))
                ++stats.endAttributions;
            if (!(s.tIn <= h.t && h.t <= s.tOut)) {
                char buf[120];
                std::snprintf(buf, sizeof buf, "outside its cube's span [%a, %a]", s.tIn, s.tOut);
                return where + buf;
            }
            const double T = field.thresholds[std::size_t(h.surface)];
            const CubeCorners c = samples.corners(h.cube);
            if (exact) {
                const Vec3d lo = r.ray.origin - Vec3d(h.cube[0], h.cube[1], h.cube[2]);
                const double tol = valueTolerance(cornerScale(c, T), lo, r.ray.dir, h.t);
                const long double g = refValue(c, h.local[0], h.local[1], h.local[2], T);
                if (!(std::fabs(double(g)) <= tol)) {
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "off the surface: F - T = %a, tolerance %a", double(g),
                                  tol);
                    return where + buf;
                }
                for (NormalMethod m : {NormalMethod::Paper, NormalMethod::Analytic})
                    if (!finite3(indexGradient(samples, m, h))) return where + "non-finite normal";
                if (h.kind == HitKind::Touch) ++stats.touches;
            }
            if (h.kind == HitKind::Touch) continue;
            HitKind& prev = lastKind[std::size_t(h.surface)];
            if (prev != HitKind::Touch && prev == h.kind) {
                std::string e = where + "Enter/Exit do not alternate; the ray's hits:";
                for (const SurfaceHit& x : hits) e += "\n  " + describeHit(x);
                return e;
            }
            if (prev == HitKind::Touch && parity && h.kind != HitKind::Enter)
                return where + "the first crossing of a ray from outside a closed surface is not an Enter";
            prev = h.kind;
            ++crossings[std::size_t(h.surface)];
        }
        if (parity) {
            ++stats.parityRays;
            for (int s = 0; s < nS; ++s)
                if (crossings[std::size_t(s)] % 2 != 0)
                    return std::string(name) + ": odd number of crossings (" +
                           std::to_string(crossings[std::size_t(s)]) + ") of closed surface " +
                           std::to_string(s);
        }
        return "";
    }

    // Property 4: no root the long-double reference is sure of goes missing.
    std::string checkReference(const std::vector<SurfaceHit>& hits, const HardRay& r)
    {
        const int nS = int(field.thresholds.size());
        for (int s = 0; s < nS; ++s) {
            const double T = field.thresholds[std::size_t(s)];
            refPoints.clear();
            for (std::size_t k = 0; k < spansFlat.size(); ++k) {
                const CubeSpan& span = spansFlat[k];
                const CubeCorners c = samples.corners(span.cube);
                const Vec3d lo = r.ray.origin - Vec3d(span.cube[0], span.cube[1], span.cube[2]);
                long double P[3], Q[3];
                for (int a = 0; a < 3; ++a) {
                    P[a] = std::clamp((long double)lo[a] + (long double)span.tIn * r.ray.dir[a], 0.0L, 1.0L);
                    Q[a] = std::clamp((long double)lo[a] + (long double)span.tOut * r.ray.dir[a], 0.0L, 1.0L);
                }
                auto g = [&](long double u) {
                    return refValue(c, P[0] + u * (Q[0] - P[0]), P[1] + u * (Q[1] - P[1]),
                                    P[2] + u * (Q[2] - P[2]), T);
                };
                // The cubic's coefficients from four samples, its extrema
                // from the derivative's roots.
                const long double g0 = g(0), g1 = g(1.0L / 3), g2 = g(2.0L / 3), g3 = g(1);
                const long double c1 = (-11 * g0 + 18 * g1 - 9 * g2 + 2 * g3) / 2;
                const long double c2 = (18 * g0 - 45 * g1 + 36 * g2 - 9 * g3) / 2;
                const long double c3 = (-9 * g0 + 27 * g1 - 27 * g2 + 9 * g3) / 2;
                long double us[4] = {0, 1, 2, 2};  // 2 = unused
                const long double A = 3 * c3, B = 2 * c2, C = c1;
                if (std::fabs(A) > 1e-30L * (std::fabs(B) + std::fabs(C))) {
                    const long double disc = B * B - 4 * A * C;
                    if (disc >= 0) {
                        const long double q = -0.5L * (B + std::copysign(std::sqrt(disc), B));
                        us[2] = q / A;
                        us[3] = q != 0 ? C / q : 2;
                    }
                } else if (B != 0) {
                    us[2] = -C / B;
                }
                std::sort(us, us + 4);
                const double tol = 10 * valueTolerance(cornerScale(c, T), lo, r.ray.dir, span.tOut);
                for (long double u : us) {
                    if (!(u >= 0 && u <= 1)) continue;
                    const long double v = g(u);
                    if (std::fabs(double(v)) <= tol) continue;
                    const double t = u == 0   ? span.tIn
                                     : u == 1 ? span.tOut
                                              : double(span.tIn + u * (span.tOut - span.tIn));
                    refPoints.push_back({t, v > 0, k, u == 0});
                }
            }
            // Each hit's span (hits come in span order): a root just past a
            // face can round onto the face's t, so order by (t, span).
            hitSpans.clear();
            std::size_t k = 0;
            for (const SurfaceHit& h : hits) {
                while (k < spansFlat.size() && spansFlat[k].cube != h.cube) ++k;
                hitSpans.push_back(k);
            }
            const auto after = [&](std::size_t i, const RefPoint& p) {
                const double t = hits[i].t;
                return t > p.t ||
                       (t == p.t && (hitSpans[i] > p.span || (hitSpans[i] == p.span && p.atStart)));
            };
            for (std::size_t i = 1; i < refPoints.size(); ++i) {
                const RefPoint a = refPoints[i - 1], b = refPoints[i];
                int n = 0;
                for (std::size_t j = 0; j < hits.size(); ++j)
                    if (hits[j].surface == s && hits[j].kind != HitKind::Touch && after(j, a) && !after(j, b))
                        ++n;
                ++stats.referencePairs;
                if ((n % 2 == 1) != (a.inside != b.inside)) {
                    char buf[220];
                    std::snprintf(
                        buf, sizeof buf,
                        "exact finder: %d crossings of surface %d in (%a, %a], the reference goes from "
                        "%s to %s",
                        n, s, a.t, b.t, a.inside ? "inside" : "outside", b.inside ? "inside" : "outside");
                    std::string e = buf;
                    for (const SurfaceHit& h : hits)
                        if (h.surface == s && a.t <= h.t && h.t <= b.t) e += "\n  " + describeHit(h);
                    return e;
                }
            }
        }
        return "";
    }

    // F - T at o + t d in long double, read from the cube holding the point
    // (the domain is closed: its upper faces read its last cubes), with the
    // cube's corners; false outside the domain.
    bool refAt(const HardRay& r, double t, double T, long double& g, CubeCorners& c, long double local[3],
               Vec3d& lo) const
    {
        const auto& d = field.volume.dims;
        std::array<int, 3> cube;
        for (int a = 0; a < 3; ++a) {
            const long double x = (long double)r.ray.origin[a] + (long double)t * r.ray.dir[a];
            if (!(x >= 0 && x <= d[a] - 1)) return false;
            cube[a] = std::min(int(std::floor(x)), d[a] - 2);
            local[a] = x - cube[a];
            lo[a] = r.ray.origin[a] - cube[a];
        }
        // From the field's own dense voxels, not the renderer's reader.
        for (int k = 0; k < 8; ++k)
            c.v[k] = field.volume.at(cube[0] + (k & 1), cube[1] + ((k >> 1) & 1), cube[2] + ((k >> 2) & 1));
        g = refValue(c, local[0], local[1], local[2], T);
        return true;
    }

    // Crossings of surface s that put the ray inside at depth t, mod 2: an
    // Enter at t is outside at t, an Exit at t too (hit.h).
    static int stateAt(const std::vector<SurfaceHit>& hits, int s, double t)
    {
        int n = 0;
        for (const SurfaceHit& h : hits)
            if (h.surface == s &&
                ((h.kind == HitKind::Enter && h.t < t) || (h.kind == HitKind::Exit && h.t <= t)))
                ++n;
        return n & 1;
    }

    // Property 6, brute force along the ray, independent of the traversal:
    // the exact finder's crossings up to a depth are odd exactly where the
    // long-double reference says the point is inside, relative between two
    // clear samples on every ray, and absolutely (from 0 at the start) on
    // rays from outside a closed field. Samples at T within rounding impose
    // nothing; a point that reads only corners equal to T (a plateau at T)
    // is clearly outside.
    std::string checkBruteParity(const std::vector<SurfaceHit>& hits, const HardRay& r)
    {
        const auto& d = field.volume.dims;
        long double t0 = r.tMin, t1 = r.tMax;
        for (int a = 0; a < 3; ++a) {
            const long double o = r.ray.origin[a], v = r.ray.dir[a], hi = d[a] - 1;
            if (v == 0) {
                if (!(o >= 0 && o <= hi)) return "";
                continue;
            }
            long double a0 = (0 - o) / v, a1 = (hi - o) / v;
            if (a0 > a1) std::swap(a0, a1);
            t0 = std::max(t0, a0);
            t1 = std::min(t1, a1);
        }
        if (!(t0 < t1) || !std::isfinite(double(t0)) || !std::isfinite(double(t1))) return "";
        const long double len = (t1 - t0) * std::sqrt((long double)r.ray.dir.lengthSqr());
        const int K = int(std::clamp(len * 8.0L, 16.0L, 600.0L));
        const bool absolute = parityApplies(r);
        for (int s = 0; s < int(field.thresholds.size()); ++s) {
            const double T = field.thresholds[std::size_t(s)];
            bool havePrev = absolute;
            bool prevInside = false;
            double prevT = -std::numeric_limits<double>::infinity();
            int prevState = 0;
            for (int k = 0; k < K; ++k) {
                const double t = double(t0 + (t1 - t0) * ((long double)k + 0.5L) / K);
                long double g, local[3];
                CubeCorners c;
                Vec3d lo;
                if (!refAt(r, t, T, g, c, local, lo)) continue;
                // A sample on a hit's very t cannot be ordered against it (a
                // root just past a face rounds onto the face's t).
                if (std::any_of(hits.begin(), hits.end(), [&](const SurfaceHit& h) { return h.t == t; }))
                    continue;
                const double scale = cornerScale(c, T);
                const double tol = 10 * valueTolerance(scale, lo, r.ray.dir, t);
                // Cubes beyond double's resolution (corners 12 orders of
                // magnitude apart around T, extreme-range) impose nothing.
                double smallest = INFINITY;
                for (int b = 0; b < 8; ++b)
                    if (double(c.v[b]) != T) smallest = std::min(smallest, std::fabs(double(c.v[b]) - T));
                if (smallest < 1e-12 * scale) {
                    havePrev = false;
                    continue;
                }
                bool inside;
                if (g > tol)
                    inside = true;
                else if (g < -tol || (g == 0 && insidePlateauAtT(c, local, T)))
                    inside = false;
                else
                    continue;
                const int state = stateAt(hits, s, t);
                ++stats.bruteSamples;
                if (havePrev && ((state != prevState) != (inside != prevInside))) {
                    char buf[260];
                    std::snprintf(buf, sizeof buf,
                                  "exact finder: crossing parity of surface %d in (%a, %a] is %d, the "
                                  "long-double reference goes from %s to %s%s",
                                  s, prevT, t, state ^ prevState, prevInside ? "inside" : "outside",
                                  inside ? "inside" : "outside",
                                  std::isfinite(prevT) ? "" : " (from outside the closed field)");
                    std::string e = buf;
                    for (const SurfaceHit& h : hits)
                        if (h.surface == s) e += "\n  " + describeHit(h);
                    return e;
                }
                havePrev = true;
                prevInside = inside;
                prevState = state;
                prevT = t;
            }
        }
        return "";
    }

    // Property 7, touches: a touch of T from inside (f >= T around a point
    // where f = T) is an Exit and an Enter at one t, bitwise; one from
    // outside gives no crossing. So an Exit and the next Enter closer than
    // 1e-6 cube units must be at the same t unless the reference dips
    // clearly below T between them, and an Enter followed that closely by an
    // Exit needs the reference clearly above T between them. Pairs within
    // 1e-11 cube units are counted (ulpPairs), not failed: that is the
    // rounding of the points themselves (o + t d, and spanSegment's 1e-12
    // snap onto faces), where a ray passes within ulps of a touch point
    // through sliver cubes whose every end reads T (the pair brackets them),
    // or crosses a sliver of the solid thinner than that (extreme-range,
    // u16-huge, denormal values).
    std::string checkTouchPairs(const std::vector<SurfaceHit>& hits, const char* name, const HardRay& r)
    {
        const double speed = std::sqrt(r.ray.dir.lengthSqr());
        for (int s = 0; s < int(field.thresholds.size()); ++s) {
            const double T = field.thresholds[std::size_t(s)];
            const SurfaceHit* prev = nullptr;
            for (const SurfaceHit& h : hits) {
                if (h.surface != s || h.kind == HitKind::Touch) continue;
                if (prev && prev->kind != h.kind && (h.t - prev->t) * speed <= 1e-6) {
                    const bool fromInside = prev->kind == HitKind::Exit;
                    if (fromInside && h.t == prev->t) {
                        ++stats.touchPairs;
                    } else if ((h.t - prev->t) * speed <= 1e-11) {
                        ++stats.ulpPairs;
                    } else {
                        long double extreme = fromInside ? INFINITY : -INFINITY;
                        double scale = 0, smallest = INFINITY;
                        // Nine samples and every face crossed between them
                        // (where F has its kinks).
                        std::vector<double> ts;
                        for (int k = 0; k <= 8; ++k) ts.push_back(prev->t + (h.t - prev->t) * k / 8.0);
                        for (const CubeSpan& sp : spansFlat)
                            if (sp.tIn > prev->t && sp.tIn < h.t) ts.push_back(sp.tIn);
                        for (const double t : ts) {
                            long double g, local[3];
                            CubeCorners c;
                            Vec3d lo;
                            if (!refAt(r, t, T, g, c, local, lo)) continue;
                            scale = std::max(scale, cornerScale(c, T));
                            for (int b = 0; b < 8; ++b)
                                if (double(c.v[b]) != T)
                                    smallest = std::min(smallest, std::fabs(double(c.v[b]) - T));
                            extreme = fromInside ? std::min(extreme, g) : std::max(extreme, g);
                        }
                        // The reference never crosses T between them (it may
                        // reach it), where the finder's arithmetic resolves
                        // the corners: not where values 1e12 apart meet in
                        // one cube (extreme-range), whose rounding in double
                        // is larger than the smaller values.
                        const bool resolved = smallest >= 1e-12 * scale;
                        if (resolved && (fromInside ? extreme > 0 : extreme < 0)) {
                            char buf[300];
                            std::snprintf(buf, sizeof buf,
                                          "%s: %s at %a and %s at %a (%g cube units apart), the reference "
                                          "stays %s T between them (extreme %Lg, scale %g): a touch of T "
                                          "from %s must give %s",
                                          name, kindName(prev->kind), prev->t, kindName(h.kind), h.t,
                                          (h.t - prev->t) * speed, fromInside ? "above" : "below", extreme,
                                          scale, fromInside ? "inside" : "outside",
                                          fromInside ? "an Exit and an Enter at one t" : "no crossing");
                            std::string e = buf;
                            for (const SurfaceHit& x : hits) e += "\n  " + describeHit(x);
                            return e;
                        }
                    }
                }
                prev = &h;
            }
        }
        return "";
    }

    template <class F>
    std::string traceBoth(RayTracer<F>& a, RayTracer<F>& b, const HardRay& r, const char* name, bool exact,
                          int slot)
    {
        hitsA.clear();
        hitsB.clear();
        const TraversalCounters ca = a.trace(
            r.ray,
            [&](const SurfaceHit& h) {
                hitsA.push_back(h);
                return true;
            },
            r.tMin, r.tMax);
        const TraversalCounters cb = b.trace(
            r.ray,
            [&](const SurfaceHit& h) {
                hitsB.push_back(h);
                return true;
            },
            r.tMin, r.tMax);
        if (ca.overruns || cb.overruns) return std::string(name) + ": RayTracer overran the step bound";
        if (hitsA.size() != hitsB.size())
            return std::string(name) + ": RayTracer flat finds " + std::to_string(hitsA.size()) +
                   " hits, hierarchical " + std::to_string(hitsB.size());
        for (std::size_t i = 0; i < hitsA.size(); ++i)
            if (!sameHit(hitsA[i], hitsB[i]))
                return std::string(name) + ": hit " + std::to_string(i) +
                       " differs between traversals: " + describeHit(hitsA[i]) + " vs " +
                       describeHit(hitsB[i]);
        stats.hits[slot] += hitsA.size();
        if (std::string e = checkHits(hitsA, name, exact, r); !e.empty()) return e;
        if (std::string e = checkTouchPairs(hitsA, name, r); !e.empty()) return e;
        if (!exact) return "";
        if (std::string e = checkReference(hitsA, r); !e.empty()) return e;
        return checkBruteParity(hitsA, r);
    }

    // Property 10: traceAll's span tests in lanes give trace()'s hits (hitsA,
    // the flat tracer's), bit for bit, on either traversal.
    std::vector<SurfaceHit> laneGot;
    std::string checkLanes(RayTracer<LinearFinder>& tracer, const HardRay& r)
    {
        laneGot.clear();
        (void)tracer.traceAll(r.ray, DepthRange{r.tMin, r.tMax}, [&](const SurfaceHit& h) {
            laneGot.push_back(h);
            return true;
        });
        if (laneGot.size() != hitsA.size())
            return "linear in lanes: " + std::to_string(laneGot.size()) + " hits, trace " +
                   std::to_string(hitsA.size());
        for (std::size_t i = 0; i < hitsA.size(); ++i)
            if (!sameHit(laneGot[i], hitsA[i]))
                return "linear in lanes: hit " + std::to_string(i) + " " + describeHit(laneGot[i]) +
                       ", trace " + describeHit(hitsA[i]);
        stats.laneHits += hitsA.size();
        for (const SurfaceHit& h : hitsA) stats.laterSurfaceHits += h.surface > 0;
        return "";
    }

    // Property 11: a packet of the ray and seven neighbours of it, swept
    // together (RayTracer::tracePacket), gives each of them trace()'s hits,
    // bit for bit: every hit, and up to the first (a first-hit image's sink);
    // with each finder (the linear one's spans in lanes, the others' one
    // visit at a time). The neighbours scale the direction's components a
    // little (zeros stay zero, signs stay) and shift the origin, as a pixel's
    // neighbours do.
    template <class Finder>
    std::string checkPackets(RayTracer<Finder>& tracer, const HardRay& r, const char* finder, int slot)
    {
        constexpr int n = 8;
        std::array<IndexRay, n> rays;
        std::array<DepthRange, n> depths;
        for (int k = 0; k < n; ++k) {
            rays[std::size_t(k)] = r.ray;
            for (int a = 0; a < 3; ++a) {
                rays[std::size_t(k)].dir[a] *= 1.0 + 1e-3 * double(k) * double(a + 1 - k % 2);
                rays[std::size_t(k)].origin[a] += 0.37 * double(k % 3) * double(a == k % 3);
            }
            depths[std::size_t(k)] = DepthRange{r.tMin, r.tMax};
        }
        for (const bool firstOnly : {false, true}) {
            // The stop at the first hit is the sweep's, whatever the finder:
            // the slower finders check every hit only.
            if (firstOnly && slot != 1) break;
            std::array<std::vector<SurfaceHit>, n> got;
            const TraversalCounters c =
                tracer.tracePacket(rays.data(), depths.data(), n, [&](int i, const SurfaceHit& h) {
                    got[std::size_t(i)].push_back(h);
                    return !firstOnly;
                });
            stats.packetRays[slot] += c.packetRays;
            for (int k = 0; k < n; ++k) {
                laneGot.clear();
                (void)tracer.trace(rays[std::size_t(k)], depths[std::size_t(k)], [&](const SurfaceHit& h) {
                    laneGot.push_back(h);
                    return !firstOnly;
                });
                const std::vector<SurfaceHit>& g = got[std::size_t(k)];
                const std::string what = std::string(finder) + " packet ray " + std::to_string(k) +
                                         (firstOnly ? " (to its first hit)" : "");
                if (g.size() != laneGot.size())
                    return what + ": " + std::to_string(g.size()) + " hits, trace " +
                           std::to_string(laneGot.size());
                for (std::size_t i = 0; i < g.size(); ++i)
                    if (!sameHit(g[i], laneGot[i]))
                        return what + ": hit " + std::to_string(i) + " " + describeHit(g[i]) + ", trace " +
                               describeHit(laneGot[i]);
                stats.packetHits[slot] += g.size();
                if (slot == 1)
                    for (const SurfaceHit& h : g) stats.laterSurfaceHits += h.surface > 0;
            }
        }
        return "";
    }

    std::string check(const HardRay& r)
    {
        ++stats.rays;
        ++stats.kinds[int(r.kind)];
        if (std::string e = checkSpans(r); !e.empty()) return fail(e, r);
        if (std::string e = traceBoth(exactFlat, exactHier, r, "exact", true, 0); !e.empty())
            return fail(e, r);
        if (std::string e = traceBoth(linearFlat, linearHier, r, "linear", false, 1); !e.empty())
            return fail(e, r);
        if (linearFlat.lanesApply()) {
            if (std::string e = checkLanes(linearFlat, r); !e.empty()) return fail(e, r);
            if (std::string e = checkLanes(linearHier, r); !e.empty()) return fail(e, r);
            if (std::string e = checkPackets(linearFlat, r, "linear", 1); !e.empty()) return fail(e, r);
        }
        // The slower finders' packets on every other ray (the suite's time).
        if (stats.rays % 2 == 0) {
            if (std::string e = checkPackets(exactFlat, r, "exact", 0); !e.empty()) return fail(e, r);
            if (std::string e = checkPackets(sampledFlat, r, "sampled:4", 2); !e.empty()) return fail(e, r);
        }
        if (std::string e = traceBoth(sampledFlat, sampledHier, r, "sampled:4", false, 2); !e.empty())
            return fail(e, r);
        return "";
    }
};

RayChecker::RayChecker(const HardField& field) : impl_(std::make_unique<Impl>(field)) {}
RayChecker::~RayChecker() = default;

std::string RayChecker::check(const HardRay& ray)
{
    return impl_->check(ray);
}

std::string RayChecker::checkProbe(std::span<const HardRay> rays)
{
    std::vector<IndexRay> index;
    for (const HardRay& r : rays) index.push_back(r.ray);
    for (const char* name : {"exact", "linear", "sampled:3"}) {
        for (NormalMethod m : {NormalMethod::Paper, NormalMethod::Analytic}) {
            ProbeOptions a, b;
            a.finder = b.finder = HitFinder::parse(name);
            a.normals = b.normals = m;
            a.traversal = TraversalKind::Flat;
            b.traversal = TraversalKind::Hierarchical;
            const auto ha = probeRays(impl_->volume, index, a), hb = probeRays(impl_->volume, index, b);
            if (ha.size() != hb.size())
                return std::string("probeRays ") + name + ": flat " + std::to_string(ha.size()) +
                       " hits, hierarchical " + std::to_string(hb.size());
            for (std::size_t i = 0; i < ha.size(); ++i) {
                const ProbeHit &x = ha[i], &y = hb[i];
                if (!std::isfinite(x.t) || !finite3(x.point) || !finite3(x.normal))
                    return std::string("probeRays ") + name + ": non-finite output\n" +
                           impl_->fail("", rays[x.ray]);
                if (x.ray != y.ray || x.t != y.t || x.point != y.point || x.normal != y.normal ||
                    x.surface != y.surface)
                    return std::string("probeRays ") + name + ": traversals differ\n" +
                           impl_->fail("", rays[x.ray]);
            }
        }
    }
    return "";
}

const PropertyStats& RayChecker::stats() const
{
    return impl_->stats;
}
const HardField& RayChecker::field() const
{
    return impl_->field;
}

std::string checkReplay(std::string_view replay)
{
    const ReplayCase c = parseReplay(replay);
    RayChecker checker(c.field);
    return checker.check(c.ray);
}

}  // namespace isocut::robustness
