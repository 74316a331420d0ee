#include "transverse/cube_bits.h"

#include <bit>

namespace isocut {

CubeBits::CubeBits(std::array<int, 3> origin, std::array<int, 3> dims) : origin_(origin), dims_(dims)
{
    const std::uint64_t n = std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * std::uint64_t(dims[2]);
    words_.assign((n + 63) / 64, 0);
}

std::uint64_t CubeBits::count() const
{
    std::uint64_t c = 0;
    for (std::uint64_t w : words_) c += std::popcount(w);
    return c;
}

}  // namespace isocut
