#include "cut/cut_view.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace isocut {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Exactly what SSE's maxps/minps compute (the second operand on ties), so the
// scalar and the 4-wide paths agree even on the sign of a zero.
inline float maxf(float a, float b)
{
    return a > b ? a : b;
}
inline float minf(float a, float b)
{
    return a < b ? a : b;
}

// The bounds one plane puts on a ray, with num, den, L as in cut_view.h. The
// division never sees a zero (a parallel plane divides by 1 and discards it),
// so t is finite or ±inf and the selects below never meet a NaN.
struct Bounds {
    float lower, upper;
};

inline float planeDepth(float num, float den, float len, bool parallel)
{
    return num * len / (parallel ? 1.0f : den);
}

inline bool isParallel(float den, float len)
{
    return std::fabs(den) <= CutView::kParallelTolerance * len;
}

// Keep: kept where t >= lower and t <= upper. Parallel: all kept when the
// origin is on or above the plane (num <= 0), nothing otherwise.
inline Bounds keepBounds(float num, float den, float len)
{
    const bool par = isParallel(den, len);
    const float t = planeDepth(num, den, len, par);
    const bool below = num > 0.0f;
    return {par ? (below ? kInf : -kInf) : (den > 0.0f ? t : -kInf),
            par ? (below ? -kInf : kInf) : (den < 0.0f ? t : kInf)};
}

// Carve: inside the plane's negative half-space where lower < t < upper.
inline Bounds carveBounds(float num, float den, float len)
{
    const bool par = isParallel(den, len);
    const float t = planeDepth(num, den, len, par);
    const bool below = num > 0.0f;
    return {par ? (below ? -kInf : kInf) : (den < 0.0f ? t : -kInf),
            par ? (below ? kInf : -kInf) : (den > 0.0f ? t : kInf)};
}

// One plane on one row: num = rn + bn x, den = rd + bd x.
struct PlaneRow {
    float rn, rd, bn, bd;
};

// The row loops, 8 pixels at a time with AVX2 where the CPU has it, else 4
// with SSE2, then the same operations one pixel at a time. GCC does not
// vectorise these itself (sqrt may set errno, the selects defeat
// if-conversion), so the wide paths are spelled out. Each lane performs
// exactly the scalar expression, so every path gives the same bits. Blocks
// where no plane is parallel to any lane's ray (almost all) skip the
// parallel-plane selects.

#if defined(__x86_64__) && defined(__GNUC__)
#define ISOCUT_CUT_AVX2 1
#endif

#if defined(ISOCUT_CUT_AVX2)
__attribute__((target("avx2"))) std::size_t rowLengthAvx2(float* len, std::size_t W, float bx, float by,
                                                          float bz, float ax, float ay, float az)
{
    std::size_t x = 0;
    const __m256 lanes = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    for (; x + 8 <= W; x += 8) {
        const __m256 fx = _mm256_add_ps(_mm256_set1_ps(float(int(x))), lanes);
        const __m256 cx = _mm256_add_ps(_mm256_set1_ps(bx), _mm256_mul_ps(_mm256_set1_ps(ax), fx));
        const __m256 cy = _mm256_add_ps(_mm256_set1_ps(by), _mm256_mul_ps(_mm256_set1_ps(ay), fx));
        const __m256 cz = _mm256_add_ps(_mm256_set1_ps(bz), _mm256_mul_ps(_mm256_set1_ps(az), fx));
        const __m256 sum =
            _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(cx, cx), _mm256_mul_ps(cy, cy)), _mm256_mul_ps(cz, cz));
        _mm256_storeu_ps(len + x, _mm256_sqrt_ps(sum));
    }
    return x;
}

// One plane's bounds on 8 lanes (fx the lanes' x, l their ray lengths).
template <bool kKeep>
__attribute__((target("avx2"), always_inline)) inline void
blockBoundsAvx2(__m256 fx, __m256 l, float rn, float rd, float bn, float bd, __m256& lower, __m256& upper)
{
    const __m256 zero = _mm256_setzero_ps(), inf = _mm256_set1_ps(kInf), ninf = _mm256_set1_ps(-kInf);
    const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 tol = _mm256_set1_ps(CutView::kParallelTolerance);
    const __m256 num = _mm256_add_ps(_mm256_set1_ps(rn), _mm256_mul_ps(_mm256_set1_ps(bn), fx));
    const __m256 den = _mm256_add_ps(_mm256_set1_ps(rd), _mm256_mul_ps(_mm256_set1_ps(bd), fx));
    const __m256 par = _mm256_cmp_ps(_mm256_and_ps(den, absMask), _mm256_mul_ps(tol, l), _CMP_LE_OQ);
    const __m256 pos = _mm256_cmp_ps(den, zero, _CMP_GT_OQ);
    if (_mm256_movemask_ps(par) == 0) {
        const __m256 t = _mm256_div_ps(_mm256_mul_ps(num, l), den);
        lower = kKeep ? _mm256_blendv_ps(ninf, t, pos) : _mm256_blendv_ps(t, ninf, pos);
        upper = kKeep ? _mm256_blendv_ps(t, inf, pos) : _mm256_blendv_ps(inf, t, pos);
        return;
    }
    const __m256 t = _mm256_div_ps(_mm256_mul_ps(num, l), _mm256_blendv_ps(den, _mm256_set1_ps(1.0f), par));
    const __m256 below = _mm256_cmp_ps(num, zero, _CMP_GT_OQ);
    const __m256 neg = _mm256_cmp_ps(den, zero, _CMP_LT_OQ);
    if (kKeep) {
        lower = _mm256_blendv_ps(_mm256_blendv_ps(ninf, t, pos), _mm256_blendv_ps(ninf, inf, below), par);
        upper = _mm256_blendv_ps(_mm256_blendv_ps(inf, t, neg), _mm256_blendv_ps(inf, ninf, below), par);
    } else {
        lower = _mm256_blendv_ps(_mm256_blendv_ps(ninf, t, neg), _mm256_blendv_ps(inf, ninf, below), par);
        upper = _mm256_blendv_ps(_mm256_blendv_ps(inf, t, pos), _mm256_blendv_ps(ninf, inf, below), par);
    }
}

// Every plane of a group (or carved interval) folded over a row, 8 lanes at a
// time, the accumulators in registers: lower = max(lower0, plane 0, plane 1,
// ...), upper = min(...), in plane order, as the one-plane-at-a-time loops
// compute them. Returns how far it got (a multiple of 8).
template <bool kKeep>
__attribute__((target("avx2"))) std::size_t foldPlanesAvx2(float* lowerAcc, float* upperAcc, const float* len,
                                                           std::size_t W, const PlaneRow* planes, int count,
                                                           float lower0, float upper0)
{
    std::size_t x = 0;
    const __m256 lanes = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    for (; x + 8 <= W; x += 8) {
        const __m256 fx = _mm256_add_ps(_mm256_set1_ps(float(int(x))), lanes);
        const __m256 l = _mm256_loadu_ps(len + x);
        __m256 lo = _mm256_set1_ps(lower0), hi = _mm256_set1_ps(upper0);
        for (int k = 0; k < count; ++k) {
            const PlaneRow& p = planes[k];
            __m256 lower, upper;
            blockBoundsAvx2<kKeep>(fx, l, p.rn, p.rd, p.bn, p.bd, lower, upper);
            lo = _mm256_max_ps(lo, lower);
            hi = _mm256_min_ps(hi, upper);
        }
        _mm256_storeu_ps(lowerAcc + x, lo);
        _mm256_storeu_ps(upperAcc + x, hi);
    }
    return x;
}

const bool kHasAvx2 = __builtin_cpu_supports("avx2");
#endif

void rowLength(float* len, std::size_t W, float bx, float by, float bz, float ax, float ay, float az)
{
    std::size_t x = 0;
#if defined(ISOCUT_CUT_AVX2)
    if (kHasAvx2) x = rowLengthAvx2(len, W, bx, by, bz, ax, ay, az);
#endif
#if defined(__SSE2__)
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    for (; x + 4 <= W; x += 4) {
        const __m128 fx = _mm_add_ps(_mm_set1_ps(float(int(x))), lanes);
        const __m128 cx = _mm_add_ps(_mm_set1_ps(bx), _mm_mul_ps(_mm_set1_ps(ax), fx));
        const __m128 cy = _mm_add_ps(_mm_set1_ps(by), _mm_mul_ps(_mm_set1_ps(ay), fx));
        const __m128 cz = _mm_add_ps(_mm_set1_ps(bz), _mm_mul_ps(_mm_set1_ps(az), fx));
        const __m128 sum = _mm_add_ps(_mm_add_ps(_mm_mul_ps(cx, cx), _mm_mul_ps(cy, cy)), _mm_mul_ps(cz, cz));
        _mm_storeu_ps(len + x, _mm_sqrt_ps(sum));
    }
#endif
    for (; x < W; ++x) {
        const float fx = float(int(x));
        const float cx = bx + ax * fx, cy = by + ay * fx, cz = bz + az * fx;
        len[x] = std::sqrt(cx * cx + cy * cy + cz * cz);
    }
}

#if defined(__SSE2__)
inline __m128 select(__m128 mask, __m128 a, __m128 b)
{
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
#endif

// lowerAcc = max(lowerAcc, lower), upperAcc = min(upperAcc, upper) of one
// plane over a row from x on; num = rn + bn x, den = rd + bd x.
template <bool kKeep>
void foldRow(float* lowerAcc, float* upperAcc, const float* len, std::size_t W, std::size_t x, float rn,
             float rd, float bn, float bd)
{
#if defined(__SSE2__)
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    const __m128 zero = _mm_setzero_ps(), inf = _mm_set1_ps(kInf), ninf = _mm_set1_ps(-kInf);
    const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128 tol = _mm_set1_ps(CutView::kParallelTolerance);
    for (; x + 4 <= W; x += 4) {
        const __m128 fx = _mm_add_ps(_mm_set1_ps(float(int(x))), lanes);
        const __m128 num = _mm_add_ps(_mm_set1_ps(rn), _mm_mul_ps(_mm_set1_ps(bn), fx));
        const __m128 den = _mm_add_ps(_mm_set1_ps(rd), _mm_mul_ps(_mm_set1_ps(bd), fx));
        const __m128 l = _mm_loadu_ps(len + x);
        const __m128 par = _mm_cmple_ps(_mm_and_ps(den, absMask), _mm_mul_ps(tol, l));
        const __m128 pos = _mm_cmpgt_ps(den, zero);
        __m128 lower, upper;
        if (_mm_movemask_ps(par) == 0) {
            const __m128 t = _mm_div_ps(_mm_mul_ps(num, l), den);
            lower = kKeep ? select(pos, t, ninf) : select(pos, ninf, t);
            upper = kKeep ? select(pos, inf, t) : select(pos, t, inf);
        } else {
            const __m128 t = _mm_div_ps(_mm_mul_ps(num, l), select(par, _mm_set1_ps(1.0f), den));
            const __m128 below = _mm_cmpgt_ps(num, zero);
            const __m128 neg = _mm_cmplt_ps(den, zero);
            if (kKeep) {
                lower = select(par, select(below, inf, ninf), select(pos, t, ninf));
                upper = select(par, select(below, ninf, inf), select(neg, t, inf));
            } else {
                lower = select(par, select(below, ninf, inf), select(neg, t, ninf));
                upper = select(par, select(below, inf, ninf), select(pos, t, inf));
            }
        }
        _mm_storeu_ps(lowerAcc + x, _mm_max_ps(_mm_loadu_ps(lowerAcc + x), lower));
        _mm_storeu_ps(upperAcc + x, _mm_min_ps(_mm_loadu_ps(upperAcc + x), upper));
    }
#endif
    for (; x < W; ++x) {
        const float fx = float(int(x));
        const Bounds b = kKeep ? keepBounds(rn + bn * fx, rd + bd * fx, len[x])
                               : carveBounds(rn + bn * fx, rd + bd * fx, len[x]);
        lowerAcc[x] = maxf(lowerAcc[x], b.lower);
        upperAcc[x] = minf(upperAcc[x], b.upper);
    }
}

// lowerAcc = max(lower0, every plane's lower), upperAcc = min(upper0, ...)
// over a row: all planes per block with AVX2, then the rest of the row plane
// by plane.
template <bool kKeep>
void foldPlanes(float* lowerAcc, float* upperAcc, const float* len, std::size_t W, const PlaneRow* planes,
                int count, float lower0, float upper0)
{
    std::size_t x = 0;
#if defined(ISOCUT_CUT_AVX2)
    if (kHasAvx2) x = foldPlanesAvx2<kKeep>(lowerAcc, upperAcc, len, W, planes, count, lower0, upper0);
#endif
    std::fill(lowerAcc + x, lowerAcc + W, lower0);
    std::fill(upperAcc + x, upperAcc + W, upper0);
    for (int k = 0; k < count; ++k)
        foldRow<kKeep>(lowerAcc, upperAcc, len, W, x, planes[k].rn, planes[k].rd, planes[k].bn, planes[k].bd);
}

}  // namespace

CutView::CutView(const Camera& camera, const CutSet& cuts)
    : cuts_(cuts), rays_(camera), width_(camera.width), height_(camera.height),
      perspective_(camera.projection == Projection::Perspective)
{
    const CameraBasis& b = rays_.basis();
    double hw, hh;
    if (perspective_) {
        hh = std::tan(glm::radians(camera.fovYDegrees) * 0.5);
        hw = hh * camera.aspect();
    } else {
        hw = camera.viewWidth * 0.5;
        hh = hw / camera.aspect();
    }
    // Pixel centre (x + 0.5, y + 0.5): u = (2x + 1)/W − 1, v = 1 − (2y + 1)/H,
    // offset = u hw right + v hh up = o0 + x ox + y oy.
    const double W = camera.width, H = camera.height;
    const glm::dvec3 o0 = ((1.0 / W - 1.0) * hw) * b.right + ((1.0 - 1.0 / H) * hh) * b.up;
    const glm::dvec3 ox = (2.0 * hw / W) * b.right;
    const glm::dvec3 oy = (-2.0 * hh / H) * b.up;
    const glm::dvec3 d0 = b.forward + o0;
    for (int c = 0; c < 3; ++c) {
        d0_[c] = float(d0[c]);
        dx_[c] = float(ox[c]);
        dy_[c] = float(oy[c]);
    }
    for (const CutPlane& p : cuts_.planes()) {
        const glm::dvec3& n = p.normal;
        Coefficients k;
        if (perspective_) {
            k = {float(glm::dot(p.point - camera.eye, n)),
                 0.0f,
                 0.0f,
                 float(glm::dot(d0, n)),
                 float(glm::dot(ox, n)),
                 float(glm::dot(oy, n))};
        } else {
            const glm::dvec3 e0 = camera.eye + o0;
            k = {float(glm::dot(p.point - e0, n)),
                 float(-glm::dot(ox, n)),
                 float(-glm::dot(oy, n)),
                 float(glm::dot(b.forward, n)),
                 0.0f,
                 0.0f};
        }
        coef_.push_back(k);
    }
}

float CutView::lengthAt(float fx, float fy) const
{
    if (!perspective_) return 1.0f;
    const float cx = (d0_[0] + dy_[0] * fy) + dx_[0] * fx;
    const float cy = (d0_[1] + dy_[1] * fy) + dx_[1] * fx;
    const float cz = (d0_[2] + dy_[2] * fy) + dx_[2] * fx;
    return std::sqrt(cx * cx + cy * cy + cz * cz);
}

CutView::Crossing CutView::crossing(int plane, int x, int y) const
{
    return crossing(plane, x, y, lengthAt(float(x), float(y)));
}

CutView::Crossing CutView::crossing(int plane, int x, int y, float len) const
{
    const Coefficients& k = coef_[std::size_t(plane)];
    const float fx = float(x), fy = float(y);
    const float num = (k.an + k.cn * fy) + k.bn * fx;
    const float den = (k.ad + k.cd * fy) + k.bd * fx;
    const bool par = isParallel(den, len);
    return {planeDepth(num, den, len, par), par, !par && den > 0.0f};
}

float CutView::rayLength(int x, int y) const
{
    return cuts_.empty() ? 1.0f : lengthAt(float(x), float(y));
}

Ray CutView::pixelRay(int x, int y, float length) const
{
    if (!perspective_) return rays_.pixelRay(x, y);  // no normalisation to save
    const float fx = float(x), fy = float(y);
    const glm::dvec3 d((d0_[0] + dy_[0] * fy) + dx_[0] * fx, (d0_[1] + dy_[1] * fy) + dx_[1] * fx,
                       (d0_[2] + dy_[2] * fy) + dx_[2] * fx);
    return Ray{rays_.camera().eye, d * (1.0 / double(length))};
}

RayCut CutView::ray(int x, int y) const
{
    RayCut r;
    r.groupOf_ = cuts_.groupTable().data();
    r.groupCount_ = cuts_.groupCount();
    const float fx = float(x), fy = float(y);
    const float len = rayLength(x, y);  // 1, not computed, without planes (an uncut cast)
    r.length_ = len;
    auto numDen = [&](int plane, float& num, float& den) {
        const Coefficients& k = coef_[std::size_t(plane)];
        num = (k.an + k.cn * fy) + k.bn * fx;
        den = (k.ad + k.cd * fy) + k.bd * fx;
    };
    r.end_ = -kInf;
    for (int g = 0; g < r.groupCount_; ++g) {
        float nearT = 0.0f, farT = kInf;
        for (int k : cuts_.keepPlanes(g)) {
            float num, den;
            numDen(k, num, den);
            const Bounds b = keepBounds(num, den, len);
            nearT = maxf(nearT, b.lower);
            farT = minf(farT, b.upper);
        }
        r.near_[std::size_t(g)] = nearT;
        r.far_[std::size_t(g)] = farT;
        r.end_ = std::max(r.end_, farT);
    }
    const auto& intervals = cuts_.intervals();
    r.removedCount_ = int(intervals.size());
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        float t0 = -kInf, t1 = kInf;
        for (int k : intervals[i].planes) {
            float num, den;
            numDen(k, num, den);
            const Bounds b = carveBounds(num, den, len);
            t0 = maxf(t0, b.lower);
            t1 = minf(t1, b.upper);
        }
        r.removed_[i] = {t0, t1, intervals[i].groups};
    }
    return r;
}

void CutView::evaluateRow(int y, Row& row) const
{
    const int G = cuts_.groupCount(), I = int(cuts_.intervals().size());
    const std::size_t W = std::size_t(width_);
    row.width_ = W;
    row.groups_ = G;
    row.intervals_ = I;
    row.view_ = this;
    row.data_.resize(W * std::size_t(1 + 2 * G + 2 * I));
    const float fy = float(y);

    float* len = row.slot(0);
    if (cuts_.empty()) {
        std::fill_n(len, W, 1.0f);  // as ray() reports it; no plane needs it
        for (int g = 0; g < G; ++g) {
            std::fill_n(row.slot(1 + g), W, 0.0f);
            std::fill_n(row.slot(1 + G + g), W, kInf);
        }
        return;
    }
    if (perspective_)
        rowLength(len, W, d0_[0] + dy_[0] * fy, d0_[1] + dy_[1] * fy, d0_[2] + dy_[2] * fy, dx_[0], dx_[1],
                  dx_[2]);
    else
        std::fill_n(len, W, 1.0f);

    // Planes folded together, their coefficients at this row first (at most
    // kMaxPlanes of them).
    std::array<PlaneRow, CutSet::kMaxPlanes> planes;
    const auto rowOf = [&](int k) {
        const Coefficients& c = coef_[std::size_t(k)];
        return PlaneRow{c.an + c.cn * fy, c.ad + c.cd * fy, c.bn, c.bd};
    };
    for (int g = 0; g < G; ++g) {
        int n = 0;
        for (int k : cuts_.keepPlanes(g)) planes[std::size_t(n++)] = rowOf(k);
        foldPlanes<true>(row.slot(1 + g), row.slot(1 + G + g), len, W, planes.data(), n, 0.0f, kInf);
    }
    const auto& intervals = cuts_.intervals();
    for (int i = 0; i < I; ++i) {
        int n = 0;
        for (int k : intervals[std::size_t(i)].planes) planes[std::size_t(n++)] = rowOf(k);
        foldPlanes<false>(row.slot(1 + 2 * G + i), row.slot(1 + 2 * G + I + i), len, W, planes.data(), n,
                          -kInf, kInf);
    }
}

}  // namespace isocut
