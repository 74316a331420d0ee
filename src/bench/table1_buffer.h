// Table 1's intersection-buffer columns: cast the buffer once, then extract
// the uncut view and three cuts from it (the paper's four panels per figure:
// the near half cut away, a corner carved out towards the eye, a band kept
// between two planes). Internal to src/bench.
#pragma once

#include "bench/table.h"

#include <optional>
#include <string>
#include <vector>

namespace isocut {

struct BenchDataset;
struct Camera;

struct BufferColumns {
    // cast buffer, extract uncut, cut 1..3, buffer MB, hits/pixel, cold extract
    std::vector<Cell> cells;
    std::optional<double> castBufferMs, bufferMB;
    std::optional<double> castOverExtract;  // smallest cast-the-cut / extract-the-cut ratio
    int bytesPerHit = 0;
    std::string extractText;  // "a / b / c / d" ms
};

BufferColumns bufferColumns(const BenchDataset& dataset, const Camera& camera, int repeats);
std::vector<std::string> bufferNotes();

}  // namespace isocut
