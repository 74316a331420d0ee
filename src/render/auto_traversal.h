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

// Flat or Hierarchical (never Auto). View-independent; ~0.1-0.3 ms.
TraversalKind chooseTraversal(const RenderVolume& volume);

}  // namespace isocut
