// clipKeepingTiles against its definition, on a level-set sphere with tiles
// at every level: inside the box every voxel reads as before, outside it
// nothing but the background is left, no tile became a node, and a leaf
// the box cuts is OpenVDB's LeafNode::clip of it.
#include "volume/density_grid.h"
#include "volume/tile_keeping_clip.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <vector>

namespace isocut {
namespace {

using openvdb::Coord;
using openvdb::CoordBBox;

openvdb::FloatGrid::Ptr testGrid()
{
    initOpenVDB();
    // R = 240: its interior holds 128^3 tiles (those about the origin; R = 150's holds none).
    auto g = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(240.0f, openvdb::Vec3f(0), 1.0f, 3.0f);
    g->tree().addTile(3, Coord(8192, 0, 0), 2.5f, true);  // a root tile
    g->tree().addTile(2, Coord(512, 0, 0), 7.0f, true);   // a 128^3 tile
    g->tree().addTile(1, Coord(400, 8, 16), 4.0f, true);  // an 8^3 tile
    return g;
}

// The internal nodes at each level (1: 128^3, 2: 4096^3).
std::vector<std::size_t> nodesByLevel(const openvdb::FloatTree& t)
{
    std::vector<std::size_t> n(4, 0);
    for (auto it = t.cbeginNode(); it; ++it) ++n[std::size_t(it.getLevel())];
    return n;
}

TEST(TileKeepingClip, KeepsEveryValueInsideAndNothingOutside)
{
    const openvdb::FloatGrid::Ptr whole = testGrid();
    const float bg = whole->background();
    // Leaf-aligned slabs through the interior's 128^3 tiles and across z = 0,
    // a box cutting leaves, one holding only the root tile, and one beyond all.
    const std::vector<CoordBBox> boxes = {
        CoordBBox(Coord(-248, -248, -56), Coord(247, 247, 7)),
        CoordBBox(Coord(-248, -248, 40), Coord(247, 247, 95)),
        CoordBBox(Coord(-13, -77, 5), Coord(141, 9, 30)),
        CoordBBox(Coord(8200, 10, 10), Coord(8300, 20, 4000)),
        CoordBBox(Coord(20000, 20000, 20000), Coord(20100, 20100, 20100)),
    };
    for (const CoordBBox& box : boxes) {
        SCOPED_TRACE(::testing::Message() << "box " << box);
        const openvdb::FloatGrid::Ptr mine = whole->deepCopy();
        clipKeepingTiles(*mine, box);
        openvdb::FloatGrid::Ptr theirs = whole->deepCopy();
        theirs->clip(box);

        // Inside: every voxel of the whole grid's leaves in the box, and the
        // corners and centre of each tile's part of it, read as in the whole
        // grid, value and state.
        auto ma = mine->getConstAccessor();
        std::size_t checked = 0;
        const auto same = [&](const Coord& c, float value, bool on) {
            ASSERT_EQ(ma.getValue(c), value) << c;
            ASSERT_EQ(ma.isValueOn(c), on) << c;
            ++checked;
        };
        for (auto it = whole->cbeginValueAll(); it; ++it) {
            CoordBBox b;
            it.getBoundingBox(b);
            b.intersect(box);
            if (b.empty()) continue;
            if (it.isVoxelValue()) {
                same(it.getCoord(), *it, it.isValueOn());
                continue;
            }
            for (int k = 0; k < 8; ++k)
                same(Coord(k & 1 ? b.max().x() : b.min().x(), k & 2 ? b.max().y() : b.min().y(),
                           k & 4 ? b.max().z() : b.min().z()),
                     *it, it.isValueOn());
            same(Coord((b.min().x() + b.max().x()) / 2, (b.min().y() + b.max().y()) / 2,
                       (b.min().z() + b.max().z()) / 2),
                 *it, it.isValueOn());
        }
        if (box.isInside(Coord(8200, 10, 10))) EXPECT_EQ(ma.getValue(Coord(8200, 10, 10)), 2.5f);
        // Outside: every value left that is not the inactive background
        // belongs to a leaf, tile or node meeting the box.
        for (auto it = mine->cbeginValueAll(); it; ++it) {
            if (!it.isValueOn() && *it == bg) continue;
            CoordBBox b;
            it.getBoundingBox(b);
            ASSERT_TRUE(box.hasOverlap(b)) << "a value at " << b << " outside the box";
        }
        // No tile became a node: at most the nodes OpenVDB's clip keeps,
        // fewer where it filled a tile; the leaves are the same.
        const std::vector<std::size_t> m = nodesByLevel(mine->tree()), o = nodesByLevel(theirs->tree());
        for (int level : {0, 1, 2})
            EXPECT_LE(m[std::size_t(level)], o[std::size_t(level)]) << "level " << level;
        EXPECT_LE(mine->memUsage(), theirs->memUsage());
        if (&box - boxes.data() < 3) EXPECT_GT(checked, 0u);
    }
    // The leaf-aligned slab across z = 0 cuts the interior's 128^3 tiles on
    // both sides, which OpenVDB's clip fills into nodes and this clip keeps;
    // their leaves are the same. A box holding only part of the root tile
    // keeps it whole, where OpenVDB's clip fills it with 13,000 leaves.
    const openvdb::FloatGrid::Ptr mine = whole->deepCopy(), theirs = whole->deepCopy();
    clipKeepingTiles(*mine, boxes[0]);
    theirs->clip(boxes[0]);
    EXPECT_EQ(nodesByLevel(mine->tree())[0], nodesByLevel(theirs->tree())[0]);
    EXPECT_LT(nodesByLevel(mine->tree())[1], nodesByLevel(theirs->tree())[1]);
    const openvdb::FloatGrid::Ptr root = whole->deepCopy();
    clipKeepingTiles(*root, boxes[3]);
    EXPECT_EQ(root->tree().leafCount(), 0u);
    EXPECT_EQ(root->tree().getValue(Coord(8200, 10, 10)), 2.5f);

    openvdb::Int32Grid ints;
    EXPECT_THROW(clipKeepingTiles(ints, boxes[0]), std::exception);
}

}  // namespace
}  // namespace isocut
