// Image files through the format libraries themselves: PNG through libpng for
// colour images, OpenEXR (float32 channels, names kept) through OpenEXR for
// depth and hit counts, and both read back for golden-image tests. Every write
// goes through writeAtomically, so a failed write leaves no partial file and
// never clobbers an existing one; every failure (missing directory, a file
// that is neither format, a library error) is an isocut::Error naming the file.
//
// Not OpenImageIO: Debian's libOpenImageIO pulls in 261 shared libraries, and
// their relocation cost every isocut process (and every test case) 0.4-0.5 s
// at start-up before it read a byte; libpng and OpenEXR add a dozen.
#pragma once

#include "image/float_image.h"
#include "image/rgb8_image.h"

#include <filesystem>

namespace isocut {

// PNG whatever the extension says (the caller chose the format by calling this).
void writePng(const std::filesystem::path& path, const Rgb8Image& image);

// OpenEXR, float32, zip-compressed, channels named by image.channelNames.
void writeExr(const std::filesystem::path& path, const FloatImage& image);

// A PNG (8-bit) or OpenEXR file, as float with the file's channel names (PNG:
// Y, Y A, R G B or R G B A). PNG bytes come back normalized (byte / 255);
// OpenEXR keeps channels sorted by name: look channels up with channelIndex.
FloatImage readImage(const std::filesystem::path& path);

// A PNG, or an OpenEXR file (its R, G, B or its one channel in [0, 1] rounded
// to bytes), as RGB: grey is replicated to three channels, alpha dropped.
Rgb8Image readRgb8(const std::filesystem::path& path);

}  // namespace isocut
