// The row kernels (cut/row_kernels.h) on every SIMD target Highway compiled
// them for and this CPU runs, each forced in turn, against a plain scalar
// reference written here from cut_view.h's definitions; the reference itself
// is checked against the same quantities in double precision. Random inputs,
// and adversarial ones: planes parallel to the ray at the tolerance exactly
// and one float either side, zero and signed-zero denominators and numerators,
// infinities and NaNs, ties between planes, widths around every vector size.
// Equal means the same bits, except that any NaN equals any NaN (sameValue).
#include "cut/cut_view.h"
#include "cut/row_kernels.h"
#include "cut_testing.h"
#include "hwy_targets.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace isocut {
namespace {

using cutrow::PlaneRow;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kTol = CutView::kParallelTolerance;

bool sameBits(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// The same bits, or both NaN. When both operands of an add are NaN, x86
// returns the first one's, and compilers commute a + b freely, so which NaN
// (its sign, its payload) comes out is the compiler's choice, not the
// source's: clang at -O1 swaps operands that GCC keeps. Real cuts never get
// there: their coefficients come from finite cameras and planes.
bool sameValue(float a, float b)
{
    return sameBits(a, b) || (std::isnan(a) && std::isnan(b));
}

template <class Body> std::vector<std::string> forEachTarget(Body body)
{
    return testing::forEachTarget(cutrow::rowKernelTarget, body);
}

// ---- The scalar reference, straight from cut_view.h ----

float refLength(float bx, float by, float bz, float ax, float ay, float az, std::size_t x)
{
    const float fx = float(x);
    const float cx = bx + ax * fx;
    const float cy = by + ay * fx;
    const float cz = bz + az * fx;
    const float sum = (cx * cx + cy * cy) + cz * cz;
    return std::sqrt(sum);
}

struct Bounds {
    float lower, upper;
};

// A keep plane keeps lower <= t <= upper, a carve plane removes lower < t <
// upper. Parallel (|den| <= tol L): keep keeps all when num <= 0 (origin on
// or above), none otherwise; carve the reverse.
Bounds refPlane(bool keep, const PlaneRow& p, float len, std::size_t x)
{
    const float fx = float(x);
    const float num = p.rn + p.bn * fx;
    const float den = p.rd + p.bd * fx;
    const bool parallel = std::fabs(den) <= kTol * len;
    if (parallel) {
        // The whole ray kept (keep), or inside the carved half-space (carve).
        const bool originAbove = !(num > 0.0f);
        const bool whole = keep ? originAbove : !originAbove;
        return whole ? Bounds{-kInf, kInf} : Bounds{kInf, -kInf};
    }
    const float t = num * len / den;
    Bounds b{-kInf, kInf};
    const bool entering = keep ? den > 0.0f : den < 0.0f;  // t bounds from below
    const bool leaving = keep ? den < 0.0f : den > 0.0f;   // t bounds from above
    if (entering) b.lower = t;
    if (leaving) b.upper = t;
    return b;
}

// Max and min keeping the accumulator only when strictly beyond: the second
// operand on ties and NaN.
void refFold(bool keep, const float* len, std::size_t W, const std::vector<PlaneRow>& planes, float lower0,
             float upper0, std::vector<float>& lower, std::vector<float>& upper)
{
    lower.assign(W, lower0);
    upper.assign(W, upper0);
    for (std::size_t x = 0; x < W; ++x)
        for (const PlaneRow& p : planes) {
            const Bounds b = refPlane(keep, p, len[x], x);
            if (!(lower[x] > b.lower)) lower[x] = b.lower;
            if (!(upper[x] < b.upper)) upper[x] = b.upper;
        }
}

// The reference against the same plane in double precision: where the
// classification is clear (|den| away from the tolerance, no NaN), the same
// bound is infinite, and finite ones agree to float rounding.
void checkReferenceInDouble(bool keep, const PlaneRow& p, float len, std::size_t x)
{
    const double fx = double(x), num = double(p.rn) + double(p.bn) * fx,
                 den = double(p.rd) + double(p.bd) * fx;
    const double tol = double(kTol) * double(len);
    if (!std::isfinite(num) || !std::isfinite(den) || !std::isfinite(double(len))) return;
    // Too close to call in float: |den| at the tolerance, or num or den a
    // cancellation of much larger terms (float may then differ in sign).
    if (std::fabs(std::fabs(den) - tol) <= 1e-5 * (std::fabs(den) + tol) + 1e-30) return;
    if (std::fabs(num) <= 1e-2 * (std::fabs(double(p.rn)) + std::fabs(double(p.bn)) * fx)) return;
    if (std::fabs(den) <= 1e-2 * (std::fabs(double(p.rd)) + std::fabs(double(p.bd)) * fx)) return;
    const Bounds f = refPlane(keep, p, len, x);
    double lower = -HUGE_VAL, upper = HUGE_VAL;
    if (std::fabs(den) <= tol) {
        const bool whole = keep ? num <= 0.0 : num > 0.0;
        if (!whole) std::swap(lower, upper);
    } else {
        const double t = num * double(len) / den;
        if ((den > 0.0) == keep)
            lower = t;
        else
            upper = t;
    }
    for (auto [fv, dv] : {std::pair{f.lower, lower}, std::pair{f.upper, upper}}) {
        if (std::isinf(dv) || std::fabs(dv) > 1e38) {
            if (std::isinf(dv)) {
                ASSERT_EQ(double(fv), dv) << "x " << x;
            }
            continue;
        }
        ASSERT_NEAR(double(fv), dv, 1e-4 * std::fabs(dv) + 1e-30) << "x " << x;
    }
}

// ---- Inputs ----

struct Case {
    std::vector<float> len;
    std::vector<PlaneRow> planes;
    float lower0, upper0;
};

std::vector<float> randomLengths(std::mt19937& rng, std::size_t W)
{
    std::uniform_real_distribution<float> u(0.5f, 2.0f);
    std::vector<float> len(W);
    for (float& l : len) l = u(rng);
    return len;
}

PlaneRow randomPlane(std::mt19937& rng)
{
    std::uniform_real_distribution<float> u(-3.0f, 3.0f), slope(-0.05f, 0.05f);
    return {u(rng), u(rng), slope(rng), slope(rng)};
}

// Planes whose den sits at the tolerance exactly (den = tol L), one float
// inside or outside it, zero or signed zero, or crosses zero within the row;
// numerators zero of either sign, on the plane, infinite or NaN; copies of
// one plane (ties); a plane giving t = -0 against the accumulator's +0.
std::vector<PlaneRow> adversarialPlanes(std::mt19937& rng, const std::vector<float>& len)
{
    const float l0 = len.empty() ? 1.0f : len[0];
    const float edge = kTol * l0;
    std::vector<float> dens = {edge,
                               -edge,
                               std::nextafter(edge, kInf),
                               std::nextafter(edge, 0.0f),
                               -std::nextafter(edge, kInf),
                               0.0f,
                               -0.0f,
                               1e-30f,
                               -1e-45f,
                               kInf,
                               -kInf,
                               kNaN};
    std::vector<float> nums = {0.0f, -0.0f, 1.0f, -1.0f, 1e-38f, kInf, -kInf, kNaN, 3e38f};
    std::vector<PlaneRow> planes;
    std::uniform_int_distribution<std::size_t> pickDen(0, dens.size() - 1), pickNum(0, nums.size() - 1);
    std::uniform_int_distribution<int> kind(0, 5);
    std::uniform_real_distribution<float> slope(-0.1f, 0.1f);
    const int n = std::uniform_int_distribution<int>(1, 12)(rng);
    for (int k = 0; k < n; ++k) {
        PlaneRow p = randomPlane(rng);
        switch (kind(rng)) {
        case 0:  // den at one of the edge values at x = 0 and all along the row
            p.rd = dens[pickDen(rng)];
            p.bd = 0.0f;
            p.rn = nums[pickNum(rng)];
            break;
        case 1: {  // den crosses zero at some pixel: exactly 0 there
            const float x0 = float(std::uniform_int_distribution<int>(0, 40)(rng));
            p.bd = slope(rng);
            p.rd = -p.bd * x0;
            break;
        }
        case 2:  // num = -0 or 0 with den > 0: t = ±0 against lower0 = 0
            p.rn = k % 2 ? -0.0f : 0.0f;
            p.bn = 0.0f;
            p.bd = std::fabs(p.bd);
            p.rd = std::fabs(p.rd) + 0.5f;
            break;
        case 3:  // a copy of the previous plane: a tie
            if (!planes.empty()) p = planes.back();
            break;
        case 4:  // slopes that are infinite, NaN-producing at x = 0 (inf * 0)
            p.bn = k % 2 ? kInf : -kInf;
            if (k % 3 == 0) {  // den NaN all along: inf + -inf
                p.rd = kInf;
                p.bd = -kInf;
            }
            break;
        default:
            break;
        }
        planes.push_back(p);
    }
    return planes;
}

// Odd lengths here and there, or one length all along the row (so that a
// den at the tolerance of len[0] is at it on every pixel).
std::vector<float> adversarialLengths(std::mt19937& rng, std::size_t W)
{
    if (std::uniform_int_distribution<int>(0, 2)(rng) == 0)
        return std::vector<float>(W, std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0f : 0.7f);
    std::vector<float> len = randomLengths(rng, W);
    const float odd[] = {1.0f, 0.0f, 1e-30f, 3e38f, kInf, std::nextafter(1.0f, 2.0f)};
    std::uniform_int_distribution<int> pick(0, 5), coin(0, 3);
    for (float& l : len)
        if (coin(rng) == 0) l = odd[pick(rng)];
    return len;
}

void runFoldCase(bool keep, const Case& c)
{
    const std::size_t W = c.len.size();
    std::vector<float> refLo, refHi;
    refFold(keep, c.len.data(), W, c.planes, c.lower0, c.upper0, refLo, refHi);
    // Guard cells either side: the kernel writes exactly [0, W).
    std::vector<float> lo(W + 2, 42.0f), hi(W + 2, 42.0f);
    cutrow::foldPlanes(keep, lo.data() + 1, hi.data() + 1, c.len.data(), W, c.planes.data(),
                       int(c.planes.size()), c.lower0, c.upper0);
    ASSERT_EQ(lo[0], 42.0f);
    ASSERT_EQ(lo[W + 1], 42.0f);
    ASSERT_EQ(hi[0], 42.0f);
    ASSERT_EQ(hi[W + 1], 42.0f);
    for (std::size_t x = 0; x < W; ++x) {
        ASSERT_TRUE(sameValue(lo[x + 1], refLo[x])) << "x " << x << " of " << W << ": " << lo[x + 1] << " vs "
                                                    << refLo[x] << (keep ? " keep" : " carve");
        ASSERT_TRUE(sameValue(hi[x + 1], refHi[x])) << "x " << x << " of " << W << ": " << hi[x + 1] << " vs "
                                                    << refHi[x] << (keep ? " keep" : " carve");
    }
}

TEST(RowKernels, ReferenceAgreesWithDoublePrecision)
{
    std::mt19937 rng(3);
    for (int trial = 0; trial < 2000; ++trial) {
        const bool keep = trial % 2 == 0;
        const PlaneRow p = trial % 3 ? randomPlane(rng) : adversarialPlanes(rng, {1.0f})[0];
        const std::vector<float> len = randomLengths(rng, 40);
        for (std::size_t x = 0; x < len.size(); ++x) checkReferenceInDouble(keep, p, len[x], x);
    }
}

TEST(RowKernels, FoldEqualsScalarReferenceOnEveryTarget)
{
    const std::vector<std::string> targets = forEachTarget([] {
        std::mt19937 rng(41);
        for (int trial = 0; trial < 600; ++trial) {
            const std::size_t W = std::size_t(trial % 70);  // every tail length of 4, 8 and 16 lanes
            Case c;
            if (trial % 2) {
                c.len = randomLengths(rng, W);
                const int n = std::uniform_int_distribution<int>(0, 9)(rng);
                for (int k = 0; k < n; ++k) c.planes.push_back(randomPlane(rng));
            } else {
                c.len = adversarialLengths(rng, W);
                c.planes = adversarialPlanes(rng, c.len);
            }
            for (const bool keep : {true, false}) {
                c.lower0 = keep ? 0.0f : -kInf;  // as evaluateRow starts them
                c.upper0 = kInf;
                runFoldCase(keep, c);
                if (HasFatalFailure()) return;
            }
        }
        // The most planes a group may have, over a long row.
        Case c;
        c.len = randomLengths(rng, 1031);
        for (int k = 0; k < CutSet::kMaxPlanes; ++k) c.planes.push_back(randomPlane(rng));
        c.lower0 = 0.0f;
        c.upper0 = kInf;
        runFoldCase(true, c);
        runFoldCase(false, c);
    });
    EXPECT_FALSE(targets.empty());
    std::string list;
    for (const std::string& t : targets) list += " " + t;
    std::printf("row kernels tested on:%s; dispatch picks %s\n", list.c_str(), cutrow::rowKernelTarget());
}

TEST(RowKernels, LengthEqualsScalarReferenceOnEveryTarget)
{
    forEachTarget([] {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-2.0f, 2.0f), slope(-0.01f, 0.01f);
        const float odd[] = {0.0f, -0.0f, kInf, -kInf, kNaN, 3e38f, 1e-30f};
        std::uniform_int_distribution<int> pick(0, 6), coin(0, 4);
        for (int trial = 0; trial < 400; ++trial) {
            const std::size_t W = std::size_t(trial % 70);
            float c[6] = {u(rng), u(rng), u(rng), slope(rng), slope(rng), slope(rng)};
            for (float& v : c)
                if (trial % 2 && coin(rng) == 0) v = odd[pick(rng)];
            std::vector<float> len(W + 2, 42.0f);
            cutrow::rowLength(len.data() + 1, W, c[0], c[1], c[2], c[3], c[4], c[5]);
            ASSERT_EQ(len[0], 42.0f);
            ASSERT_EQ(len[W + 1], 42.0f);
            for (std::size_t x = 0; x < W; ++x) {
                const float ref = refLength(c[0], c[1], c[2], c[3], c[4], c[5], x);
                ASSERT_TRUE(sameValue(len[x + 1], ref)) << "trial " << trial << " x " << x;
                const double dx = double(c[0]) + double(c[3]) * double(x),
                             dy = double(c[1]) + double(c[4]) * double(x),
                             dz = double(c[2]) + double(c[5]) * double(x);
                const double exact = std::sqrt(dx * dx + dy * dy + dz * dz);
                if (std::isfinite(exact) && exact < 1e18 && exact > 1e-18) {
                    ASSERT_NEAR(double(ref), exact, 1e-5 * exact);
                }
            }
        }
    });
}

// End to end on each target: rows of a view equal its single-pixel cuts with
// planes parallel to some pixel's ray give or take a hair (cut_view.h).
TEST(RowKernels, RowsEqualSinglePixelsOnEveryTarget)
{
    forEachTarget([] {
        std::mt19937 rng(12);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int trial = 0; trial < 40; ++trial) {
            const int w = 1 + trial * 3 % 37, h = 3;
            const Camera cam = trial % 2
                                   ? testing::orthoCamera(w, h)
                                   : testing::perspectiveCamera(w, h, testing::randomUnit(rng) * 6.0, 50);
            const RayGenerator gen(cam);
            std::vector<CutPlane> planes;
            for (int k = 0; k < 6; ++k) {
                const glm::dvec3 d = gen.pixelRay(k * 5 % w, k % h).dir;
                glm::dvec3 n = glm::cross(d, testing::randomUnit(rng));
                const double eps[] = {0.0, 1e-12, 1e-9, 1e-7, 1e-6, 1e-3};
                n = glm::normalize(n) + eps[k] * d;
                const glm::dvec3 p = k == 0 ? cam.eye : glm::dvec3(u(rng), u(rng), u(rng));
                planes.push_back({p, n, k % 2 ? CutMode::Carve : CutMode::Keep, k % 3, kAllSurfaces});
            }
            const CutView view(cam, CutSet(planes));
            CutView::Row row;
            for (int y = 0; y < h; ++y) {
                view.evaluateRow(y, row);
                for (int x = 0; x < w; ++x) {
                    const RayCut a = row.at(x), b = view.ray(x, y);
                    ASSERT_TRUE(sameBits(a.length(), b.length()));
                    for (int g = 0; g < a.groupCount(); ++g) {
                        ASSERT_TRUE(sameBits(a.near(g), b.near(g))) << trial << " " << x << "," << y;
                        ASSERT_TRUE(sameBits(a.far(g), b.far(g))) << trial << " " << x << "," << y;
                    }
                    for (int i = 0; i < a.removedCount(); ++i) {
                        ASSERT_TRUE(sameBits(a.removed(i).t0, b.removed(i).t0));
                        ASSERT_TRUE(sameBits(a.removed(i).t1, b.removed(i).t1));
                    }
                }
            }
        }
    });
}

}  // namespace
}  // namespace isocut
