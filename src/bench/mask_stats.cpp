#include "bench/mask_stats.h"

#include "render/render_volume.h"

namespace isocut {

MaskStats maskStats(const RenderVolume& volume)
{
    MaskStats m;
    const auto d = volume.unionBits().dims();
    m.cubes = std::uint64_t(d[0]) * std::uint64_t(d[1]) * std::uint64_t(d[2]);
    m.transverse = volume.unionBits().count();
    m.leaves = volume.unionMask().tree().leafCount();
    auto blocks = [](int n) { return std::uint64_t((n + 7) / 8); };
    m.blocks = blocks(d[0]) * blocks(d[1]) * blocks(d[2]);
    const openvdb::CoordBBox box = volume.unionMask().evalActiveVoxelBoundingBox();
    if (!box.empty()) {
        m.boxCubes = std::uint64_t(box.volume());
        m.boxBlocks = blocks(box.dim().x()) * blocks(box.dim().y()) * blocks(box.dim().z());
    }
    return m;
}

}  // namespace isocut
