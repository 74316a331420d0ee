#include "cut/depth_buffers.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace isocut {

CutDepthBuffers::CutDepthBuffers(const CutView& view)
    : view_(&view), width_(view.width()), height_(view.height()), groups_(view.cuts().groupCount()),
      intervals_(int(view.cuts().intervals().size()))
{
    const std::size_t image = std::size_t(width_) * std::size_t(height_);
    near_.resize(image * std::size_t(groups_));
    far_.resize(image * std::size_t(groups_));
    t0_.resize(image * std::size_t(intervals_));
    t1_.resize(image * std::size_t(intervals_));
    tbb::parallel_for(tbb::blocked_range<int>(0, height_), [&](const tbb::blocked_range<int>& rows) {
        CutView::Row row;
        const std::size_t w = std::size_t(width_);
        for (int y = rows.begin(); y < rows.end(); ++y) {
            view.evaluateRow(y, row);
            for (int g = 0; g < groups_; ++g) {
                std::copy_n(row.near(g), w, &near_[plane(g, 0, y)]);
                std::copy_n(row.far(g), w, &far_[plane(g, 0, y)]);
            }
            for (int i = 0; i < intervals_; ++i) {
                std::copy_n(row.t0(i), w, &t0_[plane(i, 0, y)]);
                std::copy_n(row.t1(i), w, &t1_[plane(i, 0, y)]);
            }
        }
    });
}

RayCut CutDepthBuffers::at(int x, int y) const
{
    RayCut r;
    r.groupOf_ = view_->cuts().groupTable().data();
    r.groupCount_ = groups_;
    r.removedCount_ = intervals_;
    r.end_ = -std::numeric_limits<float>::infinity();
    r.length_ = view_->rayLength(x, y);
    for (int g = 0; g < groups_; ++g) {
        r.near_[std::size_t(g)] = near(g, x, y);
        r.far_[std::size_t(g)] = far(g, x, y);
        r.end_ = std::max(r.end_, r.far_[std::size_t(g)]);
    }
    const auto& intervals = view_->cuts().intervals();
    for (int i = 0; i < intervals_; ++i)
        r.removed_[std::size_t(i)] = {t0_[plane(i, x, y)], t1_[plane(i, x, y)],
                                      intervals[std::size_t(i)].groups};
    return r;
}

}  // namespace isocut
