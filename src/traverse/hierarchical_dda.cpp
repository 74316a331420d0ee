#include "traverse/hierarchical_dda.h"

#include <algorithm>

namespace isocut {

HierarchicalDda::HierarchicalDda(const openvdb::MaskGrid& mask, const CubeBox& domain)
    : tree_(&mask.tree()), acc_(mask.tree()), domain_(domain)
{
    openvdb::CoordBBox bbox;
    if (tree_->evalActiveVoxelBoundingBox(bbox)) {
        for (int a = 0; a < 3; ++a) {
            box_.lo[std::size_t(a)] = std::max(bbox.min()[a], domain.lo[std::size_t(a)]);
            box_.hi[std::size_t(a)] = std::min(bbox.max()[a], domain.hi[std::size_t(a)]);
        }
        if (box_.empty()) box_ = CubeBox{};
    }
}

}  // namespace isocut
