// The renderer on a volume whose bounding box no dense copy could hold: two
// small level-set spheres (OpenVDB's own tools::createLevelSetSphere) 1400
// voxels apart (in one 4096^3 node, as most scenes' surfaces are), a box of more than 2^31 voxels around a
// few megabytes of tree. It opens with memory that follows the tree, and draws the near sphere exactly as a
// volume holding that sphere alone does.
#include "camera/camera.h"
#include "render/cast_image.h"
#include "render/render_volume.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cstring>

namespace isocut {
namespace {

openvdb::FloatGrid::Ptr sphere(openvdb::Vec3f centre)
{
    return openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(12.f, centre, 1.f, 3.f);
}

TEST(SparseVolume, ABoxOfMoreThan2To31VoxelsRendersWithTheTreesMemory)
{
    initOpenVDB();
    auto near = sphere({100, 100, 100});
    auto pair = sphere({100, 100, 100});
    openvdb::tools::csgUnion(*pair, *sphere({1500, 1500, 1500}));
    applyInside(*near, "");
    applyInside(*pair, "");

    const RenderVolume alone(near, {0.f});
    const RenderVolume both(pair, {0.f});
    const auto& d = both.samples().dims();
    const double boxVoxels = double(d[0]) * double(d[1]) * double(d[2]);
    ASSERT_GT(boxVoxels, double(std::uint64_t(1) << 31));

    // Memory by the grid's own memUsage: the grid, its masks, no flat bits
    // (auto does not build a 350 MB bit volume for a tree of a few MB).
    EXPECT_EQ(both.autoTraversal(), TraversalKind::Hierarchical);
    EXPECT_EQ(both.autoTraversal(RayHits::InPackets), TraversalKind::Hierarchical);
    const RenderMemory m = both.memory();
    EXPECT_EQ(m.grid, std::size_t(pair->memUsage()));
    EXPECT_EQ(m.flatBits, 0u);
    EXPECT_LE(m.total(), 2 * std::size_t(pair->memUsage()));
    EXPECT_LT(m.total(), std::size_t(16) << 20);
    // The dense yardstick of measurements is refused for such a box, by name.
    try {
        (void)both.withSampleStorage(SampleStorage::DenseCopy);
        ADD_FAILURE() << "a dense copy of more than 2^31 voxels was made";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("only the tree path"), std::string::npos) << e.what();
    }

    // The near sphere seen from the side away from the far one.
    Camera cam;
    cam.eye = {80, 70, 30};
    cam.target = {100, 100, 100};
    cam.width = cam.height = 64;
    CastOptions o;
    o.depth = true;
    const CastImage a = castImage(alone, cam, o);
    const CastImage b = castImage(both, cam, o);
    EXPECT_GT(a.stats.hits, 500u);
    EXPECT_EQ(a.colour, b.colour);
    ASSERT_EQ(a.depth.data.size(), b.depth.data.size());
    EXPECT_EQ(std::memcmp(a.depth.data.data(), b.depth.data.data(), a.depth.data.size() * sizeof(float)), 0);
    EXPECT_EQ(both.memory().flatBits, 0u);

    // The flat traversal would need the whole box densely: refused, not allocated.
    o.traversal = TraversalKind::Flat;
    setFlatBitsBudget(std::size_t(64) << 20);
    const RenderVolume capped(pair, {0.f});
    setFlatBitsBudget(kDefaultFlatBitsBudget);
    EXPECT_THROW(castImage(capped, cam, o), Error);
}

}  // namespace
}  // namespace isocut
