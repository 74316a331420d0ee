// How a render is done, independent of what is in the volume: traversal, hit
// finder, normals. The effects (shading, texture, cuts, ...) live with the
// renderers that use them.
#pragma once

#include "intersect/hit_finder.h"

#include <string>
#include <string_view>

namespace isocut {

enum class TraversalKind { Flat, Hierarchical, Auto };
enum class NormalMethod { Paper, Analytic };
// What a cast asks of each ray: its first hits (an image: the walk ends at
// the first visible one) or all of them (the intersection buffer, probes).
// `auto` may choose differently for the two: a walk to the end of the ray
// crosses the empty space between surfaces that a first hit never reaches.
// InPackets: first or all hits with the rays swept in packets (cast images
// and buffers, render/cast_image.h),
// which need the flat traversal's bits and are faster over them than either
// traversal one ray at a time wherever the bits fit.
enum class RayHits { First, All, InPackets };

// "flat" | "hdda" | "auto"; throws isocut::Error listing them otherwise.
TraversalKind parseTraversal(std::string_view s);
std::string traversalName(TraversalKind k);
// "paper" | "analytic".
NormalMethod parseNormalMethod(std::string_view s);
std::string normalMethodName(NormalMethod m);

}  // namespace isocut
