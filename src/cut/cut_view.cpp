#include "cut/cut_view.h"

#include "cut/row_kernels.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace isocut {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The second operand on ties (and NaN), as the row kernels' selects and SSE's
// maxps/minps have it, so a row and a single pixel agree even on the sign of a
// zero (cut/row_kernels.h).
inline float maxf(float a, float b)
{
    return a > b ? a : b;
}
inline float minf(float a, float b)
{
    return a < b ? a : b;
}

// The bounds one plane puts on a ray, with num, den, L as in cut_view.h (the
// row kernels, cut/row_kernels.cpp, evaluate the same selects lane by lane). The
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
        cutrow::rowLength(len, W, d0_[0] + dy_[0] * fy, d0_[1] + dy_[1] * fy, d0_[2] + dy_[2] * fy, dx_[0],
                          dx_[1], dx_[2]);
    else
        std::fill_n(len, W, 1.0f);

    // Planes folded together, their coefficients at this row first (at most
    // kMaxPlanes of them).
    std::array<cutrow::PlaneRow, CutSet::kMaxPlanes> planes;
    const auto rowOf = [&](int k) {
        const Coefficients& c = coef_[std::size_t(k)];
        return cutrow::PlaneRow{c.an + c.cn * fy, c.ad + c.cd * fy, c.bn, c.bd};
    };
    for (int g = 0; g < G; ++g) {
        int n = 0;
        for (int k : cuts_.keepPlanes(g)) planes[std::size_t(n++)] = rowOf(k);
        cutrow::foldPlanes(true, row.slot(1 + g), row.slot(1 + G + g), len, W, planes.data(), n, 0.0f, kInf);
    }
    const auto& intervals = cuts_.intervals();
    for (int i = 0; i < I; ++i) {
        int n = 0;
        for (int k : intervals[std::size_t(i)].planes) planes[std::size_t(n++)] = rowOf(k);
        cutrow::foldPlanes(false, row.slot(1 + 2 * G + i), row.slot(1 + 2 * G + I + i), len, W, planes.data(),
                           n, -kInf, kInf);
    }
}

}  // namespace isocut
