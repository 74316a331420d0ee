// An axis-aligned box of cubes in index space: cubes lo..hi inclusive on each
// axis, i.e. the region [lo, hi + 1] (cube (i,j,k) is [i,i+1]x[j,j+1]x[k,k+1]).
#pragma once

#include <array>

namespace isocut {

struct CubeBox {
    std::array<int, 3> lo{0, 0, 0};
    std::array<int, 3> hi{-1, -1, -1};  // default: empty

    bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
    bool contains(std::array<int, 3> c) const
    {
        return lo[0] <= c[0] && c[0] <= hi[0] && lo[1] <= c[1] && c[1] <= hi[1] && lo[2] <= c[2] &&
               c[2] <= hi[2];
    }
};

}  // namespace isocut
