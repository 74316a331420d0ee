#include "render/render_volume.h"

#include "util/limits.h"

#include "camera/framing.h"
#include "render/auto_traversal.h"
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "traverse/hierarchical_dda.h"
#include "util/error.h"
#include "volume/density_grid.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <openvdb/tools/Dense.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace isocut {

namespace {

// Dense copies above this many voxels would rather use a tree sampler, which
// isocut does not have yet: say so instead of exhausting memory.
constexpr std::uint64_t kMaxDenseVoxels = std::uint64_t(1) << 31;

}  // namespace

DenseSamples denseSamples(const openvdb::FloatGrid& grid)
{
    DenseSamples s;
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    if (box.empty()) return s;
    if (box.volume() > kMaxDenseVoxels)
        throw Error("volume domain of " + std::to_string(box.volume()) +
                    " voxels is too large for the renderer's dense samples (limit 2^31)");
    s.origin = {box.min().x(), box.min().y(), box.min().z()};
    s.dims = {box.dim().x(), box.dim().y(), box.dim().z()};
    s.values.resize(std::size_t(box.volume()));
    // OpenVDB's LayoutXYZ keeps strides for y and z: x varies fastest, as in
    // isocut. (Its default, LayoutZYX, is z fastest like its leaf nodes.)
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, s.values.data());
    openvdb::tools::copyToDense(grid, dense);
    return s;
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
    const auto masks = classifyTransverse(*density_, thresholds);
    for (std::size_t s = 0; s < thresholds.size(); ++s) surfaces_.push_back({thresholds[s], masks[s], {}});
    finish();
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
    const auto computed =
        missing.empty() ? std::vector<openvdb::MaskGrid::Ptr>{} : classifyTransverse(*density_, missing);
    for (float T : want) {
        openvdb::MaskGrid::Ptr mask;
        if (auto it = std::find(have.begin(), have.end(), T); it != have.end())
            mask = converted.masks[std::size_t(it - have.begin())];
        else
            mask = computed[std::size_t(std::find(missing.begin(), missing.end(), T) - missing.begin())];
        surfaces_.push_back({T, mask, {}});
    }
    finish();
}

void RenderVolume::finish()
{
    initOpenVDB();
    samples_ = denseSamples(*density_);
    const openvdb::CoordBBox cubes = cubeDomain(*density_);
    unionMask_ = openvdb::MaskGrid::create();
    unionMask_->setTransform(density_->transform().copy());
    for (auto& s : surfaces_) {
        s.bits = toCubeBits(*s.mask, cubes);
        unionMask_->tree().topologyUnion(s.mask->tree());
    }
    unionBits_ = surfaces_.size() == 1 ? surfaces_[0].bits : toCubeBits(*unionMask_, cubes);
    // The same domain as the CubeBits, so both traversals close the same faces.
    CubeBox domain;
    if (!cubes.empty())
        domain = CubeBox{{cubes.min().x(), cubes.min().y(), cubes.min().z()},
                         {cubes.max().x(), cubes.max().y(), cubes.max().z()}};
    hierarchical_ = std::make_shared<const HierarchicalDda>(*unionMask_, domain);

    indexToWorld_ = indexToWorldMatrix(*density_);
    worldToIndex_ = glm::inverse(indexToWorld_);
    gradientToWorld_ = glm::transpose(glm::dmat3(worldToIndex_));
    autoTraversal_ = chooseTraversal(*this);
}

WorldBox RenderVolume::worldBox() const
{
    WorldBox b;
    if (samples_.values.empty()) return b;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int c = 0; c < 8; ++c) {
        glm::dvec3 p;
        for (int a = 0; a < 3; ++a) p[a] = samples_.origin[a] + ((c >> a) & 1 ? samples_.dims[a] - 1 : 0);
        const glm::dvec3 w(indexToWorld_ * glm::dvec4(p, 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    b.lo = lo;
    b.hi = hi;
    return b;
}

ValueRange RenderVolume::densityCapRange() const
{
    std::call_once(capRange_->once, [&] {
        const float lo = surfaces_.front().threshold;
        std::vector<float> above;
        const std::size_t stride = std::max<std::size_t>(1, samples_.values.size() / 1000000);
        for (std::size_t i = 0; i < samples_.values.size(); i += stride)
            if (samples_.values[i] > lo) above.push_back(samples_.values[i]);
        float hi = lo + 1;
        if (!above.empty()) {
            auto nth = above.begin() + std::ptrdiff_t(above.size() * 99 / 100);
            std::nth_element(above.begin(), nth, above.end());
            hi = std::max(hi, *nth);
        }
        capRange_->range = ValueRange{lo, hi};
    });
    return capRange_->range;
}

RenderMemory RenderVolume::memory() const
{
    RenderMemory m;
    m.samples = samples_.values.size() * sizeof(float);
    // With one surface the union is a copy of its bits, held beside them.
    m.bits = unionBits_.bytes();
    m.masks = std::size_t(unionMask_->memUsage());
    for (const auto& s : surfaces_) {
        m.bits += s.bits.bytes();
        m.masks += std::size_t(s.mask->memUsage());
    }
    m.grid = std::size_t(density_->memUsage());
    return m;
}

}  // namespace isocut
