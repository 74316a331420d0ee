#include "volume/tile_keeping_clip.h"

#include "util/error.h"

#include <vector>

namespace isocut {

namespace {

template <class NodeT, class ValueT>
void clipNode(NodeT& node, const openvdb::CoordBBox& box, const ValueT& background)
{
    using ChildT = typename NodeT::ChildNodeType;
    const auto slotBox = [](const openvdb::Coord& origin) {
        return openvdb::CoordBBox(origin, origin.offsetBy(int(ChildT::DIM) - 1));
    };
    // Slots to empty, found first: the node changes only after its iteration.
    std::vector<openvdb::Index> outside;
    for (auto it = node.beginChildOn(); it; ++it) {
        const openvdb::CoordBBox b = slotBox(it.getCoord());
        if (!box.hasOverlap(b)) {
            outside.push_back(it.pos());
        } else if (!box.isInside(b)) {
            // A 128^3 node: OpenVDB's clip (its leaves clipped, its 8^3
            // tiles filled, as the box read's node reader does); above, this.
            if constexpr (ChildT::LEVEL == 1)
                it->clip(box, background);
            else
                clipNode(*it, box, background);
        }
    }
    for (auto it = node.cbeginValueAll(); it; ++it)
        if (!box.hasOverlap(slotBox(it.getCoord()))) outside.push_back(it.pos());
    for (const openvdb::Index n : outside) node.addTile(n, background, false);
}

template <class TreeT> void clipTree(TreeT& tree, const openvdb::CoordBBox& box)
{
    using RootT = typename TreeT::RootNodeType;
    using UpperT = typename RootT::ChildNodeType;
    RootT& root = tree.root();
    const auto background = root.background();
    const auto slotBox = [](const openvdb::Coord& origin) {
        return openvdb::CoordBBox(origin, origin.offsetBy(int(UpperT::DIM) - 1));
    };
    std::vector<openvdb::Coord> outside;
    for (auto it = root.beginChildOn(); it; ++it) {
        const openvdb::CoordBBox b = slotBox(it.getCoord());
        if (!box.hasOverlap(b))
            outside.push_back(it.getCoord());
        else if (!box.isInside(b))
            clipNode(*it, box, background);
    }
    for (auto it = root.cbeginValueAll(); it; ++it)
        if (!box.hasOverlap(slotBox(it.getCoord()))) outside.push_back(it.getCoord());
    for (const openvdb::Coord& c : outside) root.addTile(c, background, false);
    root.eraseBackgroundTiles();
    tree.clearAllAccessors();
}

}  // namespace

void clipKeepingTiles(openvdb::FloatTree& tree, const openvdb::CoordBBox& box)
{
    clipTree(tree, box);
}

void clipKeepingTiles(openvdb::DoubleTree& tree, const openvdb::CoordBBox& box)
{
    clipTree(tree, box);
}

void clipKeepingTiles(openvdb::GridBase& grid, const openvdb::CoordBBox& box)
{
    if (auto* f = dynamic_cast<openvdb::FloatGrid*>(&grid))
        clipTree(f->tree(), box);
    else if (auto* d = dynamic_cast<openvdb::DoubleGrid*>(&grid))
        clipTree(d->tree(), box);
    else
        throw Error("clipKeepingTiles: a " + grid.valueType() + " grid (float and double only)");
}

}  // namespace isocut
