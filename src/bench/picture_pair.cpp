#include "bench/picture_pair.h"

#include <algorithm>
#include <cstring>

namespace isocut {

Rgb8Image sideBySide(const Rgb8Image& left, const Rgb8Image& right)
{
    constexpr int kSeam = 2;
    Rgb8Image out(left.width + kSeam + right.width, std::max(left.height, right.height));
    for (int y = 0; y < out.height; ++y) {
        if (y < left.height) std::memcpy(out.pixel(0, y), left.pixel(0, y), std::size_t(3 * left.width));
        std::memset(out.pixel(left.width, y), 128, std::size_t(3 * kSeam));
        if (y < right.height)
            std::memcpy(out.pixel(left.width + kSeam, y), right.pixel(0, y), std::size_t(3 * right.width));
    }
    return out;
}

}  // namespace isocut
