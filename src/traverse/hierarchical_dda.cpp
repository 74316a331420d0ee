#include "traverse/hierarchical_dda.h"

namespace isocut {

HierarchicalDda::HierarchicalDda(const openvdb::MaskGrid& mask, const CubeBox& domain)
    : tree_(&mask.tree()), acc_(mask.tree()), domain_(domain)
{
    openvdb::CoordBBox bbox;
    if (tree_->evalActiveVoxelBoundingBox(bbox)) {
        box_ = CubeBox{{bbox.min().x(), bbox.min().y(), bbox.min().z()},
                       {bbox.max().x(), bbox.max().y(), bbox.max().z()}};
    }
}

}  // namespace isocut
