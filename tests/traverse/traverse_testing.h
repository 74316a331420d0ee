// Shared by the traverse tests: random cube sets (the same set goes into a
// CubeBits for the flat traversal and a MaskGrid for the hierarchical one),
// random and structured rays, a recording visitor, and a ray printed in
// hexfloat so a failure can be replayed exactly. Light: no OpenVDB grids here.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "transverse/cube_bits.h"
#include "traverse/cube_box.h"
#include "traverse/cube_span.h"
#include "traverse/ray.h"
#include "traverse/traversal_counters.h"

namespace isocut::traverse_testing {

using Cube = std::array<int, 3>;

struct CubeSet {
    std::string name;
    CubeBox box;                  // the CubeBits box; every cube lies in it
    std::vector<Cube> cubes;      // distinct
    std::vector<CubeBox> solids;  // regions that are entirely in the set (also listed in cubes)
};

// Each cube of box independently with probability density.
CubeSet bernoulliSet(std::mt19937_64& rng, const std::string& name, CubeBox box, double density);
// count random cubes (duplicates dropped).
CubeSet sparseSet(std::mt19937_64& rng, const std::string& name, CubeBox box, int count);
// Each 8^3 block (aligned like OpenVDB leaves) gets a density drawn from
// {0, 0, 0, 0.01, 0.2, 0.9, 1}: empty leaves next to partial and full ones.
CubeSet blockDensitySet(std::mt19937_64& rng, const std::string& name, CubeBox box);
// Adds every cube of solid (inside set.box) to set.
void addSolid(CubeSet& set, CubeBox solid);

CubeBits toCubeBits(const CubeSet& set);

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct RayCase {
    IndexRay ray;
    double tMin = 0.0;
    double tMax = kInf;
};

// Random rays through and around box: origins outside and inside, targets in
// the box, power-of-two and arbitrary direction scales, and with some
// probability components snapped to lattice values (origins on planes, rays
// through edges and corners) and directions with ±0, 1e-30, 1e-12 and
// denormal components.
RayCase randomRay(std::mt19937_64& rng, const CubeBox& box);
// Rays built from special values: axis-parallel, along faces and edges,
// through corners, grazing corners, starting on faces or inside, tiny and
// denormal components. Deterministic for a given box.
std::vector<RayCase> structuredRays(const CubeBox& box);

// "origin (hexfloat) dir (hexfloat) tMin tMax" for replaying a failure.
std::string describe(const RayCase& rc);
std::string describe(const CubeSpan& s);

struct Recorder {
    std::vector<CubeSpan>* out;
    bool operator()(CubeSpan s)
    {
        out->push_back(s);
        return true;
    }
};

// Problems with a recorded sequence on its own: non-finite times, tIn >= tOut,
// spans out of [tMin, tMax], not sorted / overlapping, an overrun. Empty when
// none.
std::string sequenceProblems(const RayCase& rc, const std::vector<CubeSpan>& spans,
                             const TraversalCounters& n);

}  // namespace isocut::traverse_testing
