// Differences between two images for golden-image tests: how far apart they
// are per channel, on average, and how many pixels are off by more than a
// tolerance, plus an image of the difference to look at when a test fails.
// Images of different sizes (or channel counts) cannot be compared: that is an
// isocut::Error naming both sizes.
//
// Float images treat equal infinities (depth of a miss) as equal and two NaNs
// as equal; an infinity or NaN against anything else is an infinite difference.
#pragma once

#include "image/float_image.h"
#include "image/rgb8_image.h"

#include <cstddef>
#include <filesystem>
#include <vector>

namespace isocut {

struct ImageDifference {
    std::vector<double> maxAbs;           // per channel, in the images' units (0..255 for Rgb8Image)
    std::vector<double> meanAbs;          // per channel, over all pixels
    double meanAbsAll = 0.0;              // over all pixels and channels
    std::size_t pixelsOverTolerance = 0;  // pixels with any channel differing by more than the tolerance
    std::size_t pixels = 0;

    double maxAbsAll() const;
    bool identical() const { return maxAbsAll() == 0.0; }
};

ImageDifference compareImages(const Rgb8Image& a, const Rgb8Image& b, int tolerance = 0);
ImageDifference compareImages(const FloatImage& a, const FloatImage& b, double tolerance = 0.0);

// |a − b| per channel times gain, clamped to 255: black where the images agree.
Rgb8Image differenceImage(const Rgb8Image& a, const Rgb8Image& b, int gain = 1);

// writePng of differenceImage (atomically, as every output).
void writeDifferencePng(const std::filesystem::path& path, const Rgb8Image& a, const Rgb8Image& b,
                        int gain = 1);

}  // namespace isocut
