// An 8-bit RGB image as the renderer produces it and PNG stores it: rows top
// first (y = 0 is the top row, as camera/ pixel coordinates), three bytes per
// pixel, no padding. Values are written to files as they are (no gamma).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace isocut {

struct Rgb8Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3

    Rgb8Image() = default;
    Rgb8Image(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0) {}

    std::size_t index(int x, int y) const
    {
        return (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
    }
    std::uint8_t* pixel(int x, int y) { return rgb.data() + index(x, y); }
    const std::uint8_t* pixel(int x, int y) const { return rgb.data() + index(x, y); }

    bool operator==(const Rgb8Image&) const = default;
};

}  // namespace isocut
