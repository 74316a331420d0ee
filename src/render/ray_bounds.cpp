#include "render/ray_bounds.h"

#include "render/render_volume.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace isocut {

namespace {

// A leaf whose footprint's first and last cells lie this many cells apart,
// or more, across or down, is splatted as its occupied octants. A split costs
// about eight splats and saves steps only on the rays the leaf covers, so it
// pays only where a leaf covers many pixels. Measured by instructions on
// CThead (castImage, one core): splitting every leaf whose cells lie two
// apart cost 6% at 300² (a leaf there is about 11 pixels across) and broke
// even at 512²; from five on, 300² is as fast as never splitting, and 512²
// and 1024² as fast as splitting from two.
constexpr int kSplitCells = 5;
// ... cells of this many pixels (the cell size it was measured with; cells
// are finer at small sizes now, but a split pays by the pixels a leaf covers).
constexpr int kSplitPixels = 4;

}  // namespace

RayBounds::RayBounds(const RenderVolume& volume, const Camera& camera, int cell)
{
    const RayGenerator gen(camera);
    const int W = camera.width, H = camera.height;
    shift_ = std::bit_width(unsigned(std::max(1, cell))) - 1;
    const int shift = shift_, cellPx = 1 << shift;
    cellsX_ = (W + cellPx - 1) >> shift;
    cellsY_ = (H + cellPx - 1) >> shift;
    constexpr double inf = std::numeric_limits<double>::infinity();
    cells_.assign(std::size_t(cellsX_) * std::size_t(cellsY_), DepthRange{inf, -inf});
    const glm::dvec3 eye = camera.eye, forward = gen.basis().forward;
    const bool perspective = camera.projection == Projection::Perspective;
    const glm::dmat4& toWorld = volume.indexToWorld();

    // Boxes go to camera space (right, up, forward about the eye) through one
    // affine map, so a box's eight corners are its low corner plus sums of
    // its three edges, and each corner's pixel is two divisions away (about
    // half the instructions of a matrix product and a projection per
    // corner, which the octants made worth saving). The pixel scale is read
    // off the generator's own projection (where the unit right and up vectors
    // one unit ahead land), so the two agree to rounding, far inside the
    // pixel the footprint is grown by.
    const CameraBasis& basis = gen.basis();
    const glm::dmat3 linear(toWorld);
    const glm::dmat3 toCamera = glm::transpose(glm::dmat3(basis.right, basis.up, basis.forward));
    const glm::dmat3 A = toCamera * linear;
    const glm::dvec3 q0 = toCamera * (glm::dvec3(toWorld[3]) - eye);
    const glm::dvec2 centre = *gen.project(eye + forward);
    const double sx = gen.project(eye + forward + basis.right)->x - centre.x;
    const double sy = centre.y - gen.project(eye + forward + basis.up)->y;

    // The depths a box's points lie at along the rays. A ray's t is the
    // distance from the eye (perspective: unit directions from it) or along
    // the view axis (orthographic: origins on the image plane). Orthographic
    // depth is linear, so a box's extremes lie at its corners. Perspective
    // distance is convex: its greatest is at a corner too, its least is the
    // distance to the box, exact when the index axes map onto world axes
    // (the nearest point is then the eye clamped to the box per axis, in
    // index space) and otherwise that of the box's bounding sphere. Exact,
    // not the sphere, wherever it can be: a ray that starts at its leaf's
    // face rather than at the sphere around it steps through fewer empty
    // cubes.
    const bool axisAligned = linear[0][1] == 0 && linear[0][2] == 0 && linear[1][0] == 0 &&
                             linear[1][2] == 0 && linear[2][0] == 0 && linear[2][1] == 0;
    const glm::dvec3 scale(linear[0][0], linear[1][1], linear[2][2]);
    const glm::dvec3 eyeIndex = axisAligned ? (eye - glm::dvec3(toWorld[3])) / scale : glm::dvec3(0.0);

    // One box onto a grid of cells (cells_ or a thread's copy of it); a
    // leaf's box, when it covers more than a few cells, as its octants' boxes.
    const auto splat = [&](const auto& self, const CubeBox& b, const LeafOctants* octants,
                           DepthRange* cells) -> void {
        // Cube c spans [c, c + 1] in index space.
        const glm::dvec3 lo(b.lo[0], b.lo[1], b.lo[2]);
        const glm::dvec3 hi(b.hi[0] + 1.0, b.hi[1] + 1.0, b.hi[2] + 1.0);
        const glm::dvec3 base = A * lo + q0;
        const glm::dvec3 edge[3] = {A[0] * (hi.x - lo.x), A[1] * (hi.y - lo.y), A[2] * (hi.z - lo.z)};
        std::array<glm::dvec3, 8> corners;
        for (int k = 0; k < 8; ++k) {
            glm::dvec3 q = base;
            if (k & 1) q += edge[0];
            if (k & 2) q += edge[1];
            if (k & 4) q += edge[2];
            corners[std::size_t(k)] = q;
        }
        double dNear = std::numeric_limits<double>::infinity(), dFar = -dNear;
        if (perspective) {
            double far2 = 0.0;
            for (const glm::dvec3& q : corners) far2 = std::max(far2, glm::dot(q, q));
            dFar = std::sqrt(far2);
            if (axisAligned) {
                const glm::dvec3 d = (glm::clamp(eyeIndex, lo, hi) - eyeIndex) * scale;
                dNear = std::sqrt(glm::dot(d, d));
            } else {
                const glm::dvec3 mid = base + 0.5 * (edge[0] + edge[1] + edge[2]);
                double radius2 = 0.0;
                for (const glm::dvec3& q : corners) radius2 = std::max(radius2, glm::dot(q - mid, q - mid));
                dNear = std::sqrt(glm::dot(mid, mid)) - std::sqrt(radius2);
            }
        } else {
            for (const glm::dvec3& q : corners) {
                dNear = std::min(dNear, q.z);
                dFar = std::max(dFar, q.z);
            }
        }
        // Rounding in the traversal's plane times is ~1e-16 relative; the
        // margin is far above it and far below a cube.
        const double margin = 1e-9 * (std::fabs(dNear) + std::fabs(dFar)) + 1e-12;
        const double near = std::max(0.0, dNear - margin);
        const double far = dFar + margin;
        if (!(far >= 0.0)) return;  // wholly behind the eye

        int x0 = 0, x1 = W - 1, y0 = 0, y1 = H - 1;
        bool inFront = true;
        double pxLo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        double pxHi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
        for (const glm::dvec3& q : corners) {
            // As RayGenerator::project: perspective needs the corner ahead of
            // the eye, orthographic not behind the image plane.
            if (perspective ? !(q.z > 0.0) : q.z < 0.0) {
                inFront = false;  // the box reaches behind the eye: it may cover any pixel
                break;
            }
            const double w = perspective ? 1.0 / q.z : 1.0;
            const double px = centre.x + sx * (q.x * w), py = centre.y - sy * (q.y * w);
            pxLo[0] = std::min(pxLo[0], px);
            pxLo[1] = std::min(pxLo[1], py);
            pxHi[0] = std::max(pxHi[0], px);
            pxHi[1] = std::max(pxHi[1], py);
        }
        if (inFront) {
            // Pixel centres x + 0.5 inside the rectangle grown by a pixel.
            const auto first = [](double v) { return std::ceil(v - 1.5); };
            const auto last = [](double v) { return std::floor(v + 0.5); };
            if (!(last(pxHi[0]) >= 0 && first(pxLo[0]) <= W - 1 && last(pxHi[1]) >= 0 &&
                  first(pxLo[1]) <= H - 1))
                return;
            x0 = int(std::max(0.0, first(pxLo[0])));
            x1 = int(std::min(double(W - 1), last(pxHi[0])));
            y0 = int(std::max(0.0, first(pxLo[1])));
            y1 = int(std::min(double(H - 1), last(pxHi[1])));
        }
        if (octants && (x1 / kSplitPixels - x0 / kSplitPixels >= kSplitCells ||
                        y1 / kSplitPixels - y0 / kSplitPixels >= kSplitCells)) {
            const std::array<int, 3> origin{b.lo[0] & ~7, b.lo[1] & ~7, b.lo[2] & ~7};
            for (int o = 0; o < LeafOctants::kCount; ++o)
                if (!octants->empty(o)) self(self, octants->box(o, origin), nullptr, cells);
            return;
        }
        for (int cy = y0 >> shift; cy <= y1 >> shift; ++cy) {
            DepthRange* row = cells + std::size_t(cy) * std::size_t(cellsX_);
            for (int cx = x0 >> shift; cx <= x1 >> shift; ++cx) {
                row[cx].near = std::min(row[cx].near, near);
                row[cx].far = std::max(row[cx].far, far);
            }
        }
    };
    const std::vector<CubeBox>& boxes = volume.occupiedBoxes();
    const std::vector<LeafOctants>& octants = volume.occupiedOctants();
    const auto splatEntry = [&](std::size_t i, DepthRange* cells) {
        splat(splat, boxes[i], i < octants.size() ? &octants[i] : nullptr, cells);
    };
    if (boxes.size() < kParallelBoxes) {
        for (std::size_t i = 0; i < boxes.size(); ++i) splatEntry(i, cells_.data());
        return;
    }
    // Per-thread grids, merged by min / max.
    tbb::combinable<std::vector<DepthRange>> local([&] { return cells_; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, boxes.size(), 512), [&](const auto& r) {
        DepthRange* cells = local.local().data();
        for (std::size_t i = r.begin(); i != r.end(); ++i) splatEntry(i, cells);
    });
    local.combine_each([&](const std::vector<DepthRange>& part) {
        for (std::size_t i = 0; i < cells_.size(); ++i) {
            cells_[i].near = std::min(cells_[i].near, part[i].near);
            cells_[i].far = std::max(cells_[i].far, part[i].far);
        }
    });
}

std::uint64_t RayBounds::emptyCells() const
{
    return std::uint64_t(
        std::count_if(cells_.begin(), cells_.end(), [](const DepthRange& r) { return r.empty(); }));
}

}  // namespace isocut
