// Per-ray work counters of a traversal, summable over rays, tiles and threads
// (the benchmark compares the flat and hierarchical traversals with them).
#pragma once

#include <cstdint>

namespace isocut {

struct TraversalCounters {
    // Cells the voxel-level DDA stepped through (flat: every cell of the
    // clipped ray, one bit test each; hierarchical: only cells inside leaves
    // or active tiles; a packet's sweep: each cell once for the packet,
    // packet_sweep.h).
    std::uint64_t cubesStepped = 0;
    // Transverse cubes handed to the visitor.
    std::uint64_t cubesVisited = 0;
    // Empty tree nodes (leaf-sized or larger) skipped whole (hierarchical).
    std::uint64_t nodesSkipped = 0;
    // Rays stopped by the step bound. Always 0 unless there is a bug: the
    // bound is proven (see ray_cells.h), the tests assert it stays 0.
    std::uint64_t overruns = 0;
    // Rays swept in packets (packet_sweep.h) rather than traced alone.
    std::uint64_t packetRays = 0;

    TraversalCounters& operator+=(const TraversalCounters& o)
    {
        cubesStepped += o.cubesStepped;
        cubesVisited += o.cubesVisited;
        nodesSkipped += o.nodesSkipped;
        overruns += o.overruns;
        packetRays += o.packetRays;
        return *this;
    }
    friend TraversalCounters operator+(TraversalCounters a, const TraversalCounters& b) { return a += b; }
};

}  // namespace isocut
