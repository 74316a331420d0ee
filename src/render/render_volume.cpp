#include "render/render_volume.h"

#include "util/limits.h"

#include "camera/framing.h"
#include "render/auto_traversal.h"
#include "render/density_cap_range.h"
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "traverse/hierarchical_dda.h"
#include "util/error.h"
#include "volume/density_grid.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>

namespace isocut {

namespace {

std::atomic<std::size_t> flatBudget{kDefaultFlatBitsBudget};

}  // namespace

void setFlatBitsBudget(std::size_t bytes)
{
    flatBudget = bytes;
}

glm::dmat4 indexToWorldMatrix(const openvdb::GridBase& grid)
{
    if (!grid.transform().isLinear())
        throw Error("grid '" + grid.getName() +
                    "' has a non-linear (frustum) transform, which isocut does not render");
    const openvdb::Mat4d m = grid.transform().baseMap()->getAffineMap()->getMat4();
    // OpenVDB multiplies row vectors (v * M, translation in the last row); GLM
    // column vectors (G * v) stored column-major: G[c][r] = M[c][r].
    glm::dmat4 g;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) g[c][r] = m(c, r);
    return g;
}

RenderVolume::RenderVolume(openvdb::FloatGrid::Ptr density, const std::vector<float>& thresholds)
    : density_(std::move(density))
{
    if (thresholds.empty()) throw Error("no surface to render: give at least one threshold");
    checkSurfaceCount(thresholds.size(), "render");
    classify(thresholds, cubeDomain(*density_));
    finish(density_->evalActiveVoxelBoundingBox());
}

RenderVolume::RenderVolume(const ConvertedVolume& converted, const std::vector<float>& thresholds)
    : density_(converted.density)
{
    const std::vector<float> have = converted.thresholds();
    const std::vector<float> want = thresholds.empty() ? have : thresholds;
    if (want.empty())
        throw Error("no surface to render: the file has no transverse masks and no threshold was given");
    checkSurfaceCount(want.size(), "render");
    std::vector<float> missing;
    for (float T : want)
        if (std::find(have.begin(), have.end(), T) == have.end()) missing.push_back(T);
    if (missing.size() == want.size()) {  // none from the file: they follow the corners
        classify(want, cubeDomain(*density_));
        finish(density_->evalActiveVoxelBoundingBox());
        return;
    }
    const auto computed =
        missing.empty() ? std::vector<openvdb::MaskGrid::Ptr>{} : classifyTransverse(*density_, missing);
    for (float T : want) {
        openvdb::MaskGrid::Ptr mask;
        if (auto it = std::find(have.begin(), have.end(), T); it != have.end())
            mask = converted.masks[std::size_t(it - have.begin())];
        else
            mask = computed[std::size_t(std::find(missing.begin(), missing.end(), T) - missing.begin())];
        surfaces_.push_back({T, mask});
    }
    masksFollowCorners_ = false;
    finish(density_->evalActiveVoxelBoundingBox());
}

RenderVolume::RenderVolume(openvdb::FloatGrid::Ptr density, const std::vector<float>& thresholds,
                           const BrickRegion& region)
    : density_(std::move(density)), brick_(true)
{
    if (thresholds.empty()) throw Error("no surface to render: give at least one threshold");
    checkSurfaceCount(thresholds.size(), "render");
    openvdb::CoordBBox classified(openvdb::Coord(region.owned.lo.data()) - openvdb::Coord(1),
                                  openvdb::Coord(region.owned.hi.data()) + openvdb::Coord(1));
    classified.intersect(cubesOf(region.domain));
    if (region.owned.empty()) classified = openvdb::CoordBBox();  // no ghosts for no cubes
    classify(thresholds, classified);
    owned_ = region.owned;
    finish(region.domain);
}

void RenderVolume::classify(const std::vector<float>& thresholds, const openvdb::CoordBBox& cubes)
{
    if (thresholds.size() == 1) {
        surfaces_.push_back({thresholds[0], classifyTransverse(*density_, thresholds, cubes).front()});
        return;  // the union of one is that mask (finish)
    }
    unionMask_ = classifyTransverseUnion(*density_, thresholds, cubes);
    for (float T : thresholds) surfaces_.push_back({T, nullptr});
}

namespace {

// The leaves' active boxes with their octants, then the active tiles' boxes.
std::vector<CubeBox> occupiedBoxesOf(const openvdb::MaskGrid& mask, std::vector<LeafOctants>& octants)
{
    const auto box = [](const openvdb::CoordBBox& b) {
        return CubeBox{{b.min().x(), b.min().y(), b.min().z()}, {b.max().x(), b.max().y(), b.max().z()}};
    };
    // Leaves in parallel (a level set has millions), kept in the tree's order.
    const openvdb::tree::LeafManager<const openvdb::MaskTree> leaves(mask.tree());
    const std::size_t count = leaves.leafCount();
    std::vector<CubeBox> out(count);
    octants.assign(count, LeafOctants{});
    std::vector<char> occupied(count, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const auto& leaf = leaves.leaf(i);
            openvdb::CoordBBox b;
            leaf.evalActiveBoundingBox(b, true);
            if (b.empty()) continue;
            out[i] = box(b);
            octants[i] = LeafOctants::fromLeaf(leaf);
            occupied[i] = 1;
        }
    });
    std::size_t n = 0;
    for (std::size_t i = 0; i < count; ++i)
        if (occupied[i]) {
            out[n] = out[i];
            octants[n++] = octants[i];
        }
    out.resize(n);
    octants.resize(n);
    // Active tiles: every cube of their region is transverse.
    auto tile = mask.tree().cbeginValueOn();
    tile.setMaxDepth(openvdb::MaskTree::ValueOnCIter::LEAF_DEPTH - 1);
    for (; tile; ++tile) {
        openvdb::CoordBBox b;
        tile.getBoundingBox(b);
        out.push_back(box(b));
    }
    return out;
}

}  // namespace

RenderVolume RenderVolume::withSampleStorage(SampleStorage storage) const
{
    RenderVolume v(*this);
    const auto& o = samples_->origin();
    const auto& d = samples_->dims();
    const openvdb::CoordBBox domain =
        samples_->empty()
            ? openvdb::CoordBBox()
            : openvdb::CoordBBox(openvdb::Coord(o[0], o[1], o[2]),
                                 openvdb::Coord(o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1));
    v.samples_ = std::make_shared<const TreeSamples>(density_, domain, storage);
    return v;
}

void RenderVolume::finish(const openvdb::CoordBBox& domain)
{
    initOpenVDB();
    flat_->budget = flatBudget;
    samples_ = std::make_shared<const TreeSamples>(density_, domain);
    const openvdb::CoordBBox cubes = cubesOf(domain);
    if (surfaces_.size() == 1) {
        unionMask_ = surfaces_[0].mask;  // the union of one: shared, not copied
    } else if (!unionMask_) {            // masks from a file: their union
        unionMask_ = openvdb::MaskGrid::create();
        unionMask_->setTransform(density_->transform().copy());
        for (auto& s : surfaces_) unionMask_->tree().topologyUnion(s.mask->tree());
    }
    // The same domain for both traversals, so both close the same faces.
    if (!cubes.empty())
        cubeBox_ = CubeBox{{cubes.min().x(), cubes.min().y(), cubes.min().z()},
                           {cubes.max().x(), cubes.max().y(), cubes.max().z()}};
    if (!brick_) owned_ = cubeBox_;
    hierarchical_ = std::make_shared<const HierarchicalDda>(*unionMask_, cubeBox_);
    occupied_ = occupiedBoxesOf(*unionMask_, octants_);

    indexToWorld_ = indexToWorldMatrix(*density_);
    worldToIndex_ = glm::inverse(indexToWorld_);
    gradientToWorld_ = glm::transpose(glm::dmat3(worldToIndex_));
}

TraversalKind RenderVolume::autoTraversal(RayHits w) const
{
    std::call_once(autoTraversal_->once, [&] { autoTraversal_->choice = chooseTraversal(*this); });
    return autoTraversal_->choice(w);
}

CubeBox RenderVolume::flatBox() const
{
    // The mask's active box lies in the domain (it was classified there).
    return hierarchical_->box();
}

std::size_t RenderVolume::flatBitsBytes() const
{
    const CubeBox box = flatBox();
    if (box.empty()) return 0;
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a) n *= std::uint64_t(box.hi[a] - box.lo[a] + 1);
    return std::size_t((n + 63) / 64 * sizeof(std::uint64_t));
}

const CubeBits& RenderVolume::flatBits() const
{
    // Refused before call_once, never from inside it: an exception leaving
    // std::call_once leaves libstdc++'s flag (pthread_once) stuck, and the
    // next call waits for ever (GCC PR 66146; it hung under ThreadSanitizer).
    const std::size_t need = flatBitsBytes();
    const CubeBox box = flatBox();
    if (need > flat_->budget) {
        const auto mb = [](std::size_t b) { return std::to_string((b + (1u << 20) - 1) >> 20) + " MB"; };
        std::string dims;
        for (int a = 0; a < 3; ++a) dims += (a ? "x" : "") + std::to_string(box.hi[a] - box.lo[a] + 1);
        throw Error("the flat traversal needs a dense bit volume of " + mb(need) + " (" + dims +
                    " cubes), over its budget of " + mb(flat_->budget) +
                    ": use the hierarchical traversal (hdda or auto), which reads the VDB tree, or raise "
                    "the budget (--flat-budget)");
    }
    std::call_once(flat_->once, [&] {
        if (!box.empty())
            flat_->bits = toCubeBits(*unionMask_, openvdb::CoordBBox(openvdb::Coord(box.lo.data()),
                                                                     openvdb::Coord(box.hi.data())));
        flat_->builtBytes = flat_->bits.bytes();
    });
    return flat_->bits;
}

WorldBox RenderVolume::worldBox() const
{
    WorldBox b;
    if (samples_->empty()) return b;
    const auto& o = samples_->origin();
    const auto& d = samples_->dims();
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int c = 0; c < 8; ++c) {
        glm::dvec3 p;
        for (int a = 0; a < 3; ++a) p[a] = o[a] + ((c >> a) & 1 ? d[a] - 1 : 0);
        const glm::dvec3 w(indexToWorld_ * glm::dvec4(p, 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    b.lo = lo;
    b.hi = hi;
    return b;
}

ValueRange RenderVolume::valueBounds() const
{
    std::call_once(valueBounds_->once, [&] {
        using Bounds = ValueRange;
        const auto join = [](Bounds a, Bounds b) {
            return Bounds{std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
        };
        const openvdb::FloatTree& tree = density_->tree();
        const float bg = tree.background();
        const openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(tree);
        // Isolated: the first caller may be a tracer built inside a parallel
        // cast, and a thread waiting in this loop must not pick up another
        // tile, whose tracer would ask again inside this call_once.
        Bounds b = tbb::this_task_arena::isolate([&] {
            return tbb::parallel_reduce(
                tbb::blocked_range<std::size_t>(0, leaves.leafCount(), 64), Bounds{bg, bg},
                [&](const tbb::blocked_range<std::size_t>& r, Bounds acc) {
                    for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const float* v = leaves.leaf(i).buffer().data();
                        const auto [lo, hi] =
                            std::minmax_element(v, v + openvdb::FloatTree::LeafNodeType::SIZE);
                        acc = join(acc, Bounds{*lo, *hi});
                    }
                    return acc;
                },
                join);
        });
        // The tiles (active or not): the iterator stops above the leaf level.
        auto it = tree.cbeginValueAll();
        it.setMaxDepth(openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH - 1);
        for (; it; ++it) b = join(b, Bounds{*it, *it});
        valueBounds_->range = b;
    });
    return valueBounds_->range;
}

ValueRange RenderVolume::densityCapRange() const
{
    // Refused before call_once, never from inside it (flatBits says why).
    if (brick_)
        throw Error("a brick cannot find the density caps' range alone: it is the whole volume's, gathered "
                    "from every brick (mpi/density_caps.h)");
    std::call_once(capRange_->once, [&] {
        const auto& o = samples_->origin();
        const auto& d = samples_->dims();
        const VoxelBounds domain{{o[0], o[1], o[2]}, {o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1}};
        capRange_->range = densityCapRangeOf(densityCapValues(*this, domain), surfaces_.front().threshold);
    });
    return capRange_->range;
}

float RenderVolume::densityAt(const glm::dvec3& p) const
{
    const glm::dvec3 q(worldToIndex_ * glm::dvec4(p, 1.0));
    return samples_->trilinear(q.x, q.y, q.z);
}

std::array<int, 3> RenderVolume::densityCellAt(const glm::dvec3& p) const
{
    const glm::dvec3 q(worldToIndex_ * glm::dvec4(p, 1.0));
    return samples_->trilinearCell(q.x, q.y, q.z);
}

RenderMemory RenderVolume::memory() const
{
    RenderMemory m;
    m.grid = std::size_t(density_->memUsage());
    for (const auto& s : surfaces_)
        if (s.mask) m.masks += std::size_t(s.mask->memUsage());
    if (unionMask_ != surfaces_.front().mask) m.masks += std::size_t(unionMask_->memUsage());
    m.masks += occupied_.capacity() * sizeof(CubeBox) + octants_.capacity() * sizeof(LeafOctants);
    m.flatBits = flat_->builtBytes;
    m.denseSamples = samples_->denseBytes();
    return m;
}

}  // namespace isocut
