// The effects rows that need the intersection buffer: casting it, storing
// normals, translucency, caps. Internal to src/bench.
#pragma once

#include "bench/table.h"

#include <string>
#include <vector>

namespace isocut {

struct BenchDataset;
struct Camera;

std::vector<std::vector<Cell>> bufferEffectRows(const BenchDataset& dataset, const Camera& camera,
                                                int repeats);
std::vector<std::string> bufferEffectNotes();

}  // namespace isocut
