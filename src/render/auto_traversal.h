// The `auto` traversal: flat or hierarchical DDA, whichever the volume's
// transverse mask makes cheaper. Decided once per volume (RenderVolume keeps
// the answer) from about a hundred probe rays through the union mask, with the
// cost rule that isocut-bench's traversal suite measured (BENCHMARKS.md).
// Never flat when its dense bits would exceed half the grid's memory or their
// budget: memory follows the data, not the box.
#pragma once

#include "render/render_settings.h"

namespace isocut {

class RenderVolume;

// Flat or Hierarchical (never Auto), for images and for every-hit casts.
struct TraversalChoice {
    TraversalKind firstHits = TraversalKind::Flat, allHits = TraversalKind::Flat;
    // Whether the flat traversal's bits fit (its memory rule below): packets
    // need them.
    bool flatFits = true;
    TraversalKind operator()(RayHits w) const
    {
        if (w == RayHits::InPackets) return flatFits ? TraversalKind::Flat : TraversalKind::Hierarchical;
        return w == RayHits::First ? firstHits : allHits;
    }
};

// View-independent; ~0.1-0.3 ms.
TraversalChoice chooseTraversal(const RenderVolume& volume);

}  // namespace isocut
