#include "volume/density_grid.h"

#include <tbb/blocked_range3d.h>
#include <tbb/parallel_for.h>

#include <mutex>

namespace isocut {

void initOpenVDB()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr makeDensityGrid(const DenseVolume& v)
{
    initOpenVDB();
    using LeafT = openvdb::FloatTree::LeafNodeType;
    const auto range = valueRange(v);
    auto grid = openvdb::FloatGrid::create(range.min);
    grid->setName("density");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    auto xform = openvdb::math::Transform::createLinearTransform(
        openvdb::math::scale<openvdb::Mat4d>(openvdb::Vec3d(v.spacing[0], v.spacing[1], v.spacing[2])));
    xform->postTranslate(openvdb::Vec3d(v.origin[0], v.origin[1], v.origin[2]));
    grid->setTransform(xform);
    if (v.voxelCount() == 0) return grid;

    // Build leaves in parallel straight from the dense array, then hand them to
    // the tree serially (addLeaf is not thread-safe).
    const int n[3] = {(v.dims[0] + 7) / 8, (v.dims[1] + 7) / 8, (v.dims[2] + 7) / 8};
    std::vector<LeafT*> leaves(std::size_t(n[0]) * n[1] * n[2], nullptr);
    tbb::parallel_for(tbb::blocked_range3d<int>(0, n[2], 0, n[1], 0, n[0]), [&](const auto& r) {
        for (int bz = r.pages().begin(); bz != r.pages().end(); ++bz)
            for (int by = r.rows().begin(); by != r.rows().end(); ++by)
                for (int bx = r.cols().begin(); bx != r.cols().end(); ++bx) {
                    const openvdb::Coord o(bx * 8, by * 8, bz * 8);
                    auto* leaf = new LeafT(o, range.min, false);
                    for (int z = o.z(); z < std::min(o.z() + 8, v.dims[2]); ++z)
                        for (int y = o.y(); y < std::min(o.y() + 8, v.dims[1]); ++y)
                            for (int x = o.x(); x < std::min(o.x() + 8, v.dims[0]); ++x)
                                leaf->setValueOn(openvdb::Coord(x, y, z), v.at(x, y, z));
                    leaves[(std::size_t(bz) * n[1] + by) * n[0] + bx] = leaf;
                }
    });
    for (LeafT* leaf : leaves) grid->tree().addLeaf(leaf);
    return grid;
}

openvdb::CoordBBox cubeDomain(const openvdb::FloatGrid& density)
{
    const openvdb::CoordBBox box = density.evalActiveVoxelBoundingBox();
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

}  // namespace isocut
