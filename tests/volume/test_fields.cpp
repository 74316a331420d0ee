// Analytic fields: gradients, exact distances, and each field's documented shape.
#include "volume/any_field.h"
#include "volume/generate_spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <queue>
#include <random>
#include <vector>

namespace isocut {
namespace {

using std::numbers::pi;

// Uniform double in [lo, hi) from the raw engine output, so the test's points
// do not depend on the standard library's distribution implementation.
struct Rng {
    std::mt19937_64 e;
    explicit Rng(std::uint64_t seed) : e(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * double(e() >> 11) * 0x1.0p-53; }
    Vec3d inBox(Bounds b)
    {
        return Vec3d(uniform(b.min[0], b.max[0]), uniform(b.min[1], b.max[1]), uniform(b.min[2], b.max[2]));
    }
};

std::vector<Field> everyField()
{
    std::vector<Field> f;
    for (const auto& name : generatorNames()) f.push_back(parseGeneratorSpec(name).field);
    return f;
}

// Points where a field's gradient is undefined or its value has a kink, where
// central differences do not converge to anything.
bool nearSingular(const Field& field, Vec3d p)
{
    if (const auto* s = std::get_if<SphereField>(&field)) return (p - s->centre).length() < 1e-3;
    if (const auto* n = std::get_if<NestedSpheresField>(&field)) {
        const double rho = (p - n->centre).length();
        const double mid = 0.5 * (n->shellInner + n->outer);
        return rho < 1e-3 || std::abs(rho - n->kink()) < 1e-3 || std::abs(rho - mid) < 1e-3;
    }
    if (const auto* t = std::get_if<TorusField>(&field)) {
        const Vec3d q = p - t->centre;
        const double rho = std::hypot(q.x(), q.y());
        return rho < 1e-3 || std::hypot(rho - t->R, q.z()) < 1e-3;
    }
    return false;
}

TEST(Fields, GradientMatchesCentralDifferences)
{
    // Step 1e-6 of the bounds' size: truncation h^2 f''' stays below ~1e-7 even
    // for Marschner-Lobb (f''' ~ 2e4) and fine noise; rounding eps/h ~ 1e-10
    // times the value scale. Tolerance 1e-5 relative to (1 + |gradient|).
    Rng rng(11);
    for (const Field& field : everyField()) {
        const Bounds b = defaultBounds(field);
        const double h = 1e-6 * (b.max - b.min).length();
        int checked = 0;
        for (int n = 0; n < 400; ++n) {
            const Vec3d p = rng.inBox(b);
            if (nearSingular(field, p)) continue;
            const Vec3d g = fieldGradient(field, p);
            for (int a = 0; a < 3; ++a) {
                Vec3d e(0.0);
                e[a] = h;
                const double fd = (fieldValue(field, p + e) - fieldValue(field, p - e)) / (2.0 * h);
                EXPECT_NEAR(g[a], fd, 1e-5 * (1.0 + g.length()))
                    << fieldName(field) << " axis " << a << " at " << p;
            }
            ++checked;
        }
        EXPECT_GT(checked, 350) << fieldName(field);
    }
}

// Points on each distance field's level set T, sampled by its parametrisation.
std::vector<Vec3d> surfaceSamples(const Field& field, double T, int nu, int nv)
{
    std::vector<Vec3d> pts;
    const auto sphere = [&](Vec3d c, double radius) {
        for (int i = 0; i < nu; ++i)
            for (int j = 0; j <= nv; ++j) {
                const double th = 2 * pi * i / nu, ph = pi * j / nv;
                pts.push_back(c +
                              Vec3d(std::cos(th) * std::sin(ph), std::sin(th) * std::sin(ph), std::cos(ph)) *
                                  radius);
            }
    };
    if (const auto* s = std::get_if<SphereField>(&field)) sphere(s->centre, s->radius - T);
    if (const auto* n = std::get_if<NestedSpheresField>(&field))
        for (double radius : {n->inner - T, n->shellInner + T, n->outer - T}) sphere(n->centre, radius);
    if (const auto* t = std::get_if<TorusField>(&field)) {
        const double a = t->r - T;
        for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) {
                const double th = 2 * pi * i / nu, ph = 2 * pi * j / nv;
                const double w = t->R + a * std::cos(ph);
                pts.push_back(t->centre + Vec3d(w * std::cos(th), w * std::sin(th), a * std::sin(ph)));
            }
    }
    return pts;
}

TEST(Fields, SignedDistanceIsTheDistanceToTheSurface)
{
    // No point of the surface may be nearer than the claimed distance (exact up
    // to rounding), and the nearest sample is within the sampling's spacing.
    Rng rng(5);
    const std::vector<Field> fields{SphereField{}, SphereField{Vec3d(0.1, -0.2, 0.05), 0.5}, TorusField{},
                                    TorusField{Vec3d(0.0, 0.1, -0.1), 0.5, 0.3}, NestedSpheresField{}};
    for (const Field& field : fields) {
        for (double T : {0.0, 0.05, -0.05}) {
            const auto samples = surfaceSamples(field, T, 600, 300);
            // Neighbouring samples are under 0.009 apart on these surfaces, so every
            // surface point has a sample within 0.01.
            const double spacing = 0.01;
            for (int n = 0; n < 15; ++n) {
                const Vec3d p = rng.inBox(defaultBounds(field));
                const auto sd = signedDistance(field, p, T);
                ASSERT_TRUE(sd.has_value());
                EXPECT_NEAR(*sd, fieldValue(field, p) - T, 1e-12);  // positive exactly where inside
                double nearest = 1e9;
                for (const Vec3d& s : samples) nearest = std::min(nearest, (p - s).length());
                EXPECT_GE(nearest, std::abs(*sd) - 1e-12) << fieldName(field) << " T=" << T << " at " << p;
                EXPECT_LE(nearest, std::abs(*sd) + spacing) << fieldName(field) << " T=" << T << " at " << p;
            }
        }
    }
}

TEST(Fields, MarschnerLobbMatchesTheClosedForm)
{
    // rho = (1 - sin(pi z/2) + a (1 + cos(2 pi fM cos(pi r/2)))) / (2 (1 + a)), written out here.
    const MarschnerLobbField ml;
    ASSERT_EQ(ml.alpha, 0.25);
    ASSERT_EQ(ml.fM, 6.0);
    const auto reference = [](double x, double y, double z) {
        const double a = 0.25, fm = 6.0, r = std::sqrt(x * x + y * y);
        return (1.0 - std::sin(pi * z / 2.0) + a * (1.0 + std::cos(2.0 * pi * fm * std::cos(pi * r / 2.0)))) /
               (2.0 * (1.0 + a));
    };
    for (const Vec3d p : {Vec3d(0, 0, 0), Vec3d(0.3, -0.4, 0.1), Vec3d(-1, -1, -1), Vec3d(1, 0.5, 0.9),
                          Vec3d(0.05, 0.0, -0.7), Vec3d(-0.66, 0.21, 0.33)})
        EXPECT_NEAR(ml.value(p), reference(p.x(), p.y(), p.z()), 1e-14) << p;
    // By hand: at the origin rho_r = cos(12 pi) = 1, so (1 - 0 + 0.5) / 2.5; at
    // (0,0,1) the z term removes the 1.
    EXPECT_NEAR(ml.value(Vec3d(0, 0, 0)), 0.6, 1e-15);
    EXPECT_NEAR(ml.value(Vec3d(0, 0, 1)), 0.2, 1e-15);
    EXPECT_EQ(ml.defaultThreshold(), 0.5);
    const Bounds b = ml.defaultBounds();
    EXPECT_EQ(b.min, Vec3d(-1.0));
    EXPECT_EQ(b.max, Vec3d(1.0));
}

TEST(Fields, SaddleHasManyCornersExactlyAtTheThreshold)
{
    const GeneratorSpec spec = parseGeneratorSpec("saddle:res=33,c=0.5");
    const DenseVolume v = generate(spec);
    ASSERT_EQ(v.spacing[0], 1.0);  // integer lattice
    // Count lattice points with x*y = z/2 in integers, independently of the field.
    long expected = 0;
    for (int z = -16; z <= 16; ++z)
        for (int y = -16; y <= 16; ++y)
            for (int x = -16; x <= 16; ++x) expected += (2 * x * y == z);
    long equal = 0, above = 0;
    for (float x : v.values) {
        equal += (x == float(spec.threshold));
        above += (x > float(spec.threshold));
    }
    EXPECT_EQ(equal, expected);
    EXPECT_GT(equal, 100);  // "many": over a hundred cube corners
    EXPECT_GT(above, 0);
    EXPECT_LT(above, long(v.values.size()) - equal);
}

// 6-connected components of the voxels above T.
int insideComponents(const DenseVolume& v, float T)
{
    std::vector<char> seen(v.values.size(), 0);
    int components = 0;
    const auto [nx, ny, nz] = v.dims;
    for (std::size_t start = 0; start < v.values.size(); ++start) {
        if (seen[start] || !(v.values[start] > T)) continue;
        ++components;
        std::queue<std::size_t> q;
        q.push(start);
        seen[start] = 1;
        while (!q.empty()) {
            const std::size_t n = q.front();
            q.pop();
            const int i = int(n % nx), j = int((n / nx) % ny), k = int(n / (std::size_t(nx) * ny));
            const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                  {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
            for (const auto& c : nb) {
                if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= nx || c[1] >= ny || c[2] >= nz) continue;
                const std::size_t m = v.index(c[0], c[1], c[2]);
                if (!seen[m] && v.values[m] > T) {
                    seen[m] = 1;
                    q.push(m);
                }
            }
        }
    }
    return components;
}

TEST(Fields, HydrogenHasTwoLobesAndARing)
{
    const HydrogenField h;
    const double a = h.scale;
    // Peaks: lobes on the z axis at r = 6a, value 1; the ring in z = 0 at r = 6a, value 1/4.
    EXPECT_NEAR(h.value(Vec3d(0, 0, 6 * a)), 1.0, 1e-14);
    EXPECT_NEAR(h.value(Vec3d(0, 0, -6 * a)), 1.0, 1e-14);
    EXPECT_NEAR(h.value(Vec3d(6 * a, 0, 0)), 0.25, 1e-14);
    EXPECT_NEAR(h.value(Vec3d(0, -6 * a, 0)), 0.25, 1e-14);
    EXPECT_LT(h.value(Vec3d(0, 0, 5.9 * a)), 1.0);
    EXPECT_LT(h.value(Vec3d(0, 0, 6.1 * a)), 1.0);
    EXPECT_NEAR(h.gradient(Vec3d(0, 0, 6 * a)).length(), 0.0, 1e-12);
    // Nodal cone cos^2(theta) = 1/3: z = r/sqrt(3) with x^2 + y^2 = 2 z^2.
    EXPECT_NEAR(h.value(Vec3d(std::sqrt(2.0) * 4 * a, 0, 4 * a)), 0.0, 1e-15);
    // Symmetric under z -> -z and rotation about z.
    const Vec3d p(0.11, 0.07, 0.2);
    EXPECT_NEAR(h.value(p), h.value(Vec3d(p.x(), p.y(), -p.z())), 1e-15);
    EXPECT_NEAR(h.value(p), h.value(Vec3d(-p.y(), p.x(), p.z())), 1e-15);
    // Range [0, 1] and, at the default threshold, exactly three solids.
    const GeneratorSpec spec = parseGeneratorSpec("hydrogen:res=64");
    const DenseVolume v = generate(spec);
    const auto range = valueRange(v);
    EXPECT_GE(range.min, 0.0f);
    EXPECT_LE(range.max, 1.0f);
    EXPECT_EQ(insideComponents(v, float(spec.threshold)), 3);
    // The surface stays inside the default bounds: the border is outside.
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            EXPECT_LE(v.at(i, j, 0), float(spec.threshold));
            EXPECT_LE(v.at(i, j, 63), float(spec.threshold));
        }
}

TEST(Fields, NestedSpheresAreABallInsideAShell)
{
    const NestedSpheresField n;
    // Along a radius: inside on [0, inner), outside to shellInner, inside to outer.
    const Vec3d dir = Vec3d(1, 2, -2) * (1.0 / 3.0);
    for (double rho = 0.0; rho < 1.0; rho += 0.01) {
        const bool inside = rho < n.inner || (rho > n.shellInner && rho < n.outer);
        if (std::abs(rho - n.inner) < 1e-9 || std::abs(rho - n.shellInner) < 1e-9 ||
            std::abs(rho - n.outer) < 1e-9)
            continue;
        EXPECT_EQ(n.value(dir * rho) > 0.0, inside) << rho;
    }
    EXPECT_NEAR(n.value(dir * n.inner), 0.0, 1e-15);
    EXPECT_NEAR(n.value(dir * n.shellInner), 0.0, 1e-15);
    EXPECT_NEAR(n.value(dir * n.outer), 0.0, 1e-15);
    const auto radii = n.surfaceRadii(0.0);
    ASSERT_EQ(radii.size(), 3u);
    EXPECT_DOUBLE_EQ(radii[0], n.inner);
    EXPECT_DOUBLE_EQ(radii[1], n.shellInner);
    EXPECT_DOUBLE_EQ(radii[2], n.outer);
    // Below the kink's value the ball and the shell merge into one ball.
    const auto merged = n.surfaceRadii(n.kinkValue() - 0.01);
    ASSERT_EQ(merged.size(), 1u);
    EXPECT_DOUBLE_EQ(merged[0], n.outer - (n.kinkValue() - 0.01));
    EXPECT_EQ(insideComponents(generate(parseGeneratorSpec("nested:res=64")), 0.0f), 2);
    EXPECT_EQ(insideComponents(generate(parseGeneratorSpec("torus:res=64")), 0.0f), 1);
}

TEST(Fields, NoiseIsReproducibleAndInRange)
{
    const DenseVolume a = generate(parseGeneratorSpec("noise:seed=7,res=48"));
    const DenseVolume b = generate(parseGeneratorSpec("noise:seed=7,res=48"));
    const DenseVolume c = generate(parseGeneratorSpec("noise:seed=8,res=48"));
    ASSERT_EQ(a.values.size(), b.values.size());
    EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)), 0);
    std::size_t differ = 0;
    for (std::size_t n = 0; n < a.values.size(); ++n) differ += a.values[n] != c.values[n];
    EXPECT_GT(differ, a.values.size() * 9 / 10);
    // Documented range [0, 1], and spread across it rather than flat.
    double sum = 0.0, sum2 = 0.0;
    for (float x : a.values) {
        ASSERT_GE(x, 0.0f);
        ASSERT_LE(x, 1.0f);
        sum += x;
        sum2 += double(x) * x;
    }
    const double mean = sum / a.values.size();
    const double sd = std::sqrt(sum2 / a.values.size() - mean * mean);
    EXPECT_GT(sd, 0.05);
    EXPECT_GT(insideComponents(a, 0.5f), 3);

    // At a point on every octave's lattice the value is the weighted mean of
    // the lattice values there; double-precision evaluations repeat exactly.
    const NoiseField f{7, 4.0, 3};
    const double expected =
        (f.latticeValue(0, 0, 0, 0) + 0.5 * f.latticeValue(1, 0, 0, 0) + 0.25 * f.latticeValue(2, 0, 0, 0)) /
        1.75;
    EXPECT_NEAR(f.value(Vec3d(0.0)), expected, 1e-15);
    const Vec3d p(0.123, -0.456, 0.789);
    EXPECT_EQ(f.value(p), (NoiseField{7, 4.0, 3}.value(p)));
    EXPECT_NE(f.value(p), (NoiseField{8, 4.0, 3}.value(p)));
    EXPECT_NE(f.latticeValue(0, 1, 2, 3), f.latticeValue(0, 1, 2, 4));
}

}  // namespace
}  // namespace isocut
