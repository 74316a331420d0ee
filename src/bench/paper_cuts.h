// The three cuts of each Table 1 row, in the spirit of the paper's figure
// panels, placed relative to the volume's world box and the view so that they
// mean the same on every dataset and stand-in: the near half removed (one keep
// plane through the centre), the corner towards the eye carved out (three
// carve planes), and a band kept between two planes across the up axis.
#pragma once

#include "cut/cut_set.h"

#include <string>
#include <vector>

namespace isocut {

struct BenchDataset;

struct NamedCut {
    std::string name;
    CutSet cuts;
};

std::vector<NamedCut> paperCuts(const BenchDataset& dataset);

}  // namespace isocut
