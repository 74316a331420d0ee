#include "render/ray_bounds.h"

#include "render/render_volume.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace isocut {

RayBounds::RayBounds(const RenderVolume& volume, const Camera& camera)
{
    const RayGenerator gen(camera);
    const int W = camera.width, H = camera.height;
    cellsX_ = (W + kCell - 1) / kCell;
    cellsY_ = (H + kCell - 1) / kCell;
    constexpr double inf = std::numeric_limits<double>::infinity();
    cells_.assign(std::size_t(cellsX_) * std::size_t(cellsY_), DepthRange{inf, -inf});
    const glm::dvec3 eye = camera.eye, forward = gen.basis().forward;
    const bool perspective = camera.projection == Projection::Perspective;
    const glm::dmat4& toWorld = volume.indexToWorld();

    // The depths a box's points lie at along the rays, from its eight world
    // corners. A ray's t is the distance from the eye (perspective: unit
    // directions from it) or along the view axis (orthographic: origins on the
    // image plane). Orthographic depth is linear, so a box's extremes lie at
    // its corners. Perspective distance is convex: its greatest is at a
    // corner too, its least is the distance to the box, exact when the index
    // axes map onto world axes (the box stays axis-aligned) and otherwise that
    // of the box's bounding sphere. Exact, not the sphere, wherever it can be:
    // a ray that starts at its leaf's face rather than at the sphere around it
    // steps through fewer empty cubes.
    struct BoxDepths {
        double near, far;
    };
    const glm::dmat3 linear(toWorld);
    const bool axisAligned = linear[0][1] == 0 && linear[0][2] == 0 && linear[1][0] == 0 &&
                             linear[1][2] == 0 && linear[2][0] == 0 && linear[2][1] == 0;
    const auto depthsOf = [&](const std::array<glm::dvec3, 8>& corners) {
        BoxDepths d{inf, -inf};
        for (const glm::dvec3& c : corners) {
            const double t = perspective ? glm::length(c - eye) : glm::dot(c - eye, forward);
            d.near = std::min(d.near, t);
            d.far = std::max(d.far, t);
        }
        if (!perspective) return d;
        if (axisAligned) {
            const glm::dvec3 lo = glm::min(corners[0], corners[7]), hi = glm::max(corners[0], corners[7]);
            d.near = glm::length(glm::clamp(eye, lo, hi) - eye);
            return d;
        }
        const glm::dvec3 centre = 0.5 * (corners[0] + corners[7]);
        double radius = 0.0;
        for (const glm::dvec3& c : corners) radius = std::max(radius, glm::length(c - centre));
        d.near = glm::length(centre - eye) - radius;
        return d;
    };

    // One box onto a grid of cells (cells_ or a thread's copy of it); a
    // leaf's box, when it covers more than a few cells, as its octants' boxes.
    const auto splat = [&](const auto& self, const CubeBox& b, const LeafOctants* octants,
                           DepthRange* cells) -> void {
        // Cube c spans [c, c + 1] in index space.
        std::array<glm::dvec3, 8> corners;
        for (int k = 0; k < 8; ++k) {
            const glm::dvec4 p((k & 1) ? b.hi[0] + 1.0 : double(b.lo[0]),
                               (k & 2) ? b.hi[1] + 1.0 : double(b.lo[1]),
                               (k & 4) ? b.hi[2] + 1.0 : double(b.lo[2]), 1.0);
            corners[std::size_t(k)] = glm::dvec3(toWorld * p);
        }
        const BoxDepths d = depthsOf(corners);
        // Rounding in the traversal's plane times is ~1e-16 relative; the
        // margin is far above it and far below a cube.
        const double margin = 1e-9 * (std::fabs(d.near) + std::fabs(d.far)) + 1e-12;
        const double near = std::max(0.0, d.near - margin);
        const double far = d.far + margin;
        if (!(far >= 0.0)) return;  // wholly behind the eye

        int x0 = 0, x1 = W - 1, y0 = 0, y1 = H - 1;
        bool inFront = true;
        double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        double hi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
        for (const glm::dvec3& c : corners) {
            const std::optional<glm::dvec2> p = gen.project(c);
            if (!p) {
                inFront = false;  // the box reaches behind the eye: it may cover any pixel
                break;
            }
            lo[0] = std::min(lo[0], p->x);
            lo[1] = std::min(lo[1], p->y);
            hi[0] = std::max(hi[0], p->x);
            hi[1] = std::max(hi[1], p->y);
        }
        if (inFront) {
            // Pixel centres x + 0.5 inside the rectangle grown by a pixel.
            const auto first = [](double v) { return std::ceil(v - 1.5); };
            const auto last = [](double v) { return std::floor(v + 0.5); };
            if (!(last(hi[0]) >= 0 && first(lo[0]) <= W - 1 && last(hi[1]) >= 0 && first(lo[1]) <= H - 1))
                return;
            x0 = int(std::max(0.0, first(lo[0])));
            x1 = int(std::min(double(W - 1), last(hi[0])));
            y0 = int(std::max(0.0, first(lo[1])));
            y1 = int(std::min(double(H - 1), last(hi[1])));
        }
        if (octants && (x1 / kCell - x0 / kCell >= kSplitCells || y1 / kCell - y0 / kCell >= kSplitCells)) {
            const std::array<int, 3> origin{b.lo[0] & ~7, b.lo[1] & ~7, b.lo[2] & ~7};
            for (int o = 0; o < LeafOctants::kCount; ++o)
                if (!octants->empty(o)) self(self, octants->box(o, origin), nullptr, cells);
            return;
        }
        for (int cy = y0 / kCell; cy <= y1 / kCell; ++cy) {
            DepthRange* row = cells + std::size_t(cy) * std::size_t(cellsX_);
            for (int cx = x0 / kCell; cx <= x1 / kCell; ++cx) {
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
    // Many leaves (a large level set): per-thread grids, merged by min / max.
    tbb::combinable<std::vector<DepthRange>> local([&] { return cells_; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, boxes.size(), 2048), [&](const auto& r) {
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
