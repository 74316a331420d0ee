// shadePixel (pixel.h) for a fixed set of surface colours, by lookup: one
// 256-entry table per colour, so an extraction's inner loop pays one load per
// pixel instead of three multiply-and-divide-by-255s. The entries are
// shadePixel's own results, so a table and the function agree exactly.
#pragma once

#include "shade/pixel.h"

#include <cstddef>
#include <span>
#include <vector>

namespace isocut {

class ShadeTable {
  public:
    // colours[s] for s < colours.size(); ids beyond read `other`.
    ShadeTable(std::span<const Rgb8> colours, Rgb8 other)
        : last_(int(colours.size())), table_(std::size_t(last_ + 1) * 256)
    {
        for (int s = 0; s <= last_; ++s) {
            const Rgb8 c = s < last_ ? colours[std::size_t(s)] : other;
            for (int q = 0; q < 256; ++q)
                table_[std::size_t(s) * 256 + std::size_t(q)] = shadePixel(c, std::uint8_t(q));
        }
    }

    Rgb8 operator()(int surface, std::uint8_t q) const
    {
        const int s = surface < last_ ? surface : last_;
        return table_[std::size_t(s) * 256 + q];
    }

  private:
    int last_;
    std::vector<Rgb8> table_;
};

}  // namespace isocut
