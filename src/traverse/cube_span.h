// What a traversal hands its visitor: one transverse cube the ray passes
// through, and the part of the ray inside it, [tIn, tOut) in the ray's own
// (unnormalised) t. Cube (i,j,k) is [i,i+1]x[j,j+1]x[k,k+1] in index space.
//
// The visitor is a template parameter of both traversals (no std::function,
// no virtual call in the per-cube loop). It returns true to go on (collect
// every hit) or false to stop (first-hit rendering).
#pragma once

#include <array>
#include <concepts>

namespace isocut {

struct CubeSpan {
    std::array<int, 3> cube{0, 0, 0};
    double tIn = 0.0;
    double tOut = 0.0;
};

template <class V>
concept CubeVisitor = requires(V v, CubeSpan s)
{
    {
        v(s)
        } -> std::convertible_to<bool>;
};

}  // namespace isocut
