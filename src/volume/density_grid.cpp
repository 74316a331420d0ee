#include "volume/density_grid.h"

#include "util/error.h"

#include <tbb/blocked_range3d.h>
#include <tbb/parallel_for.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

namespace isocut {

void initOpenVDB()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

namespace {

bool sameBits(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

}  // namespace

// A level-1 internal node (16^3 tiles of 8^3) whose tiles are all active and
// bitwise one value becomes one 128^3 tile. openvdb::tools::prune would
// compare with a tolerance, under which +0 equals -0; a read must return the
// very bits of the file. Root-level (4096^3) merging is left out: no dense
// file is that large.
void mergeConstantNodes(openvdb::FloatTree& tree)
{
    using Node1 = openvdb::FloatTree::RootNodeType::ChildNodeType::ChildNodeType;
    std::vector<const Node1*> nodes;
    std::as_const(tree).getNodes(nodes);
    std::vector<std::pair<openvdb::Coord, float>> merged;
    for (const Node1* node : nodes) {
        if (!node->getChildMask().isOff() || !node->getValueMask().isOn()) continue;
        auto it = node->cbeginValueAll();
        const float first = *it;
        bool constant = true;
        for (; it && constant; ++it) constant = sameBits(*it, first);
        if (constant) merged.emplace_back(node->origin(), first);
    }
    // After the scan: addTile deletes the node it replaces.
    for (const auto& [origin, value] : merged) tree.addTile(2, origin, value, true);
}

openvdb::math::Transform::Ptr transformOf(const DenseVolume& v)
{
    const bool axisAligned = v.axes == DenseVolume{}.axes;
    if (axisAligned) {
        // The scale + translate map OpenVDB simplifies to (what it always was).
        auto xform = openvdb::math::Transform::createLinearTransform(
            openvdb::math::scale<openvdb::Mat4d>(openvdb::Vec3d(v.spacing[0], v.spacing[1], v.spacing[2])));
        xform->postTranslate(openvdb::Vec3d(v.origin[0], v.origin[1], v.origin[2]));
        return xform;
    }
    // OpenVDB multiplies row vectors (world = index * M): row a is index axis
    // a's world step, spacing[a] * axes[a]; the last row is the origin.
    openvdb::Mat4d m = openvdb::Mat4d::identity();
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) m(a, c) = v.spacing[a] * v.axes[a][c];
    for (int c = 0; c < 3; ++c) m(3, c) = v.origin[c];
    return openvdb::math::Transform::createLinearTransform(m);
}

openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v, ConstantBlocks constant)
{
    return makeDensityGrid(v, openvdb::Coord(0), constant);
}

openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v, const openvdb::Coord& offset,
                                        ConstantBlocks constant)
{
    initOpenVDB();
    if ((offset.x() & 7) || (offset.y() & 7) || (offset.z() & 7))
        throw Error("density grid: offset (" + std::to_string(offset.x()) + ", " +
                    std::to_string(offset.y()) + ", " + std::to_string(offset.z()) +
                    ") is not on leaf boundaries");
    using LeafT = openvdb::FloatTree::LeafNodeType;
    const auto range = valueRange(v);
    auto grid = openvdb::FloatGrid::create(range.min);
    grid->setName("density");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setTransform(transformOf(v));
    if (v.voxelCount() == 0) return grid;

    // Build leaves in parallel straight from the dense array, then hand them to
    // the tree serially (addLeaf is not thread-safe). A block becomes a tile
    // only when it lies wholly inside the volume: a partial block's outside
    // voxels are inactive, and the active voxels are the domain.
    const int n[3] = {(v.dims[0] + 7) / 8, (v.dims[1] + 7) / 8, (v.dims[2] + 7) / 8};
    const std::size_t blocks = std::size_t(n[0]) * n[1] * n[2];
    std::vector<LeafT*> leaves(blocks, nullptr);
    std::vector<float> tileValue(blocks, 0.f);
    tbb::parallel_for(tbb::blocked_range3d<int>(0, n[2], 0, n[1], 0, n[0]), [&](const auto& r) {
        for (int bz = r.pages().begin(); bz != r.pages().end(); ++bz)
            for (int by = r.rows().begin(); by != r.rows().end(); ++by)
                for (int bx = r.cols().begin(); bx != r.cols().end(); ++bx) {
                    const openvdb::Coord o(bx * 8, by * 8, bz * 8);
                    const openvdb::Coord e(std::min(o.x() + 8, v.dims[0]), std::min(o.y() + 8, v.dims[1]),
                                           std::min(o.z() + 8, v.dims[2]));
                    const std::size_t idx = (std::size_t(bz) * n[1] + by) * n[0] + bx;
                    if (constant == ConstantBlocks::Tiles && e == o + openvdb::Coord(8)) {
                        const float first = v.at(o.x(), o.y(), o.z());
                        bool uniform = true;
                        for (int z = o.z(); z < e.z() && uniform; ++z)
                            for (int y = o.y(); y < e.y() && uniform; ++y)
                                for (int x = o.x(); x < e.x() && uniform; ++x)
                                    uniform = sameBits(v.at(x, y, z), first);
                        if (uniform) {
                            tileValue[idx] = first;
                            continue;
                        }
                    }
                    auto* leaf = new LeafT(o + offset, range.min, false);
                    if (e == o + openvdb::Coord(8)) {
                        // A whole leaf: its buffer (z fastest) written straight
                        // from the volume's rows (x fastest), then every voxel on.
                        float* buf = leaf->buffer().data();
                        for (int z = 0; z < 8; ++z)
                            for (int y = 0; y < 8; ++y) {
                                const float* row = v.values.data() + v.index(o.x(), o.y() + y, o.z() + z);
                                for (int x = 0; x < 8; ++x) buf[(x << 6) | (y << 3) | z] = row[x];
                            }
                        leaf->setValuesOn();
                    } else {
                        for (int z = o.z(); z < e.z(); ++z)
                            for (int y = o.y(); y < e.y(); ++y)
                                for (int x = o.x(); x < e.x(); ++x)
                                    leaf->setValueOn(offset + openvdb::Coord(x, y, z), v.at(x, y, z));
                    }
                    leaves[idx] = leaf;
                }
    });
    for (std::size_t idx = 0; idx < blocks; ++idx) {
        if (leaves[idx]) {
            grid->tree().addLeaf(leaves[idx]);
        } else {
            const int bx = int(idx % std::size_t(n[0])),
                      by = int(idx / std::size_t(n[0]) % std::size_t(n[1])),
                      bz = int(idx / (std::size_t(n[0]) * std::size_t(n[1])));
            grid->tree().addTile(1, offset + openvdb::Coord(bx * 8, by * 8, bz * 8), tileValue[idx], true);
        }
    }
    if (constant == ConstantBlocks::Tiles) mergeConstantNodes(grid->tree());
    return grid;
}

openvdb::CoordBBox cubeDomain(const openvdb::FloatGrid& density)
{
    return cubesOf(density.evalActiveVoxelBoundingBox());
}

openvdb::CoordBBox cubesOf(const openvdb::CoordBBox& box)
{
    if (box.empty()) return openvdb::CoordBBox();
    const openvdb::Coord hi = box.max() - openvdb::Coord(1);
    if (hi.x() < box.min().x() || hi.y() < box.min().y() || hi.z() < box.min().z())
        return openvdb::CoordBBox();
    return openvdb::CoordBBox(box.min(), hi);
}

std::array<double, 3> spacingOf(const openvdb::GridBase& grid)
{
    const openvdb::Vec3d s = grid.voxelSize();
    return {s[0], s[1], s[2]};
}

std::string describeTransform(const openvdb::GridBase& grid)
{
    std::ostringstream os;
    if (!grid.transform().isLinear()) {
        os << "non-linear (" << grid.transform().mapType() << ")";
        return os.str();
    }
    const openvdb::Mat4d m = grid.transform().baseMap()->getAffineMap()->getMat4();
    char buf[160];
    std::snprintf(buf, sizeof buf, "origin (%g, %g, %g)", m(3, 0), m(3, 1), m(3, 2));
    os << buf;
    for (int a = 0; a < 3; ++a) {
        std::snprintf(buf, sizeof buf, "; %c step (%g, %g, %g)", "ijk"[a], m(a, 0), m(a, 1), m(a, 2));
        os << buf;
    }
    return os.str();
}

}  // namespace isocut
