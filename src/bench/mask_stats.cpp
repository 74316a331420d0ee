#include "bench/mask_stats.h"

#include "render/render_volume.h"

namespace isocut {

MaskStats maskStats(const RenderVolume& volume)
{
    MaskStats m;
    const CubeBox& c = volume.cubeBox();
    const std::array<int, 3> d{c.hi[0] - c.lo[0] + 1, c.hi[1] - c.lo[1] + 1, c.hi[2] - c.lo[2] + 1};
    m.cubes = c.empty() ? 0 : std::uint64_t(d[0]) * std::uint64_t(d[1]) * std::uint64_t(d[2]);
    // The mask lies within the cube box (classification is done over it).
    m.transverse = volume.unionMask().activeVoxelCount();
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
