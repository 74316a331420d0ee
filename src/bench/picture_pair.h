// Two frames of the same view side by side in one picture (left, a two-pixel
// grey seam, right), so a person can compare what two renderers drew.
#pragma once

#include "image/rgb8_image.h"

namespace isocut {

// The taller image's height; the shorter one is padded with black.
Rgb8Image sideBySide(const Rgb8Image& left, const Rgb8Image& right);

}  // namespace isocut
