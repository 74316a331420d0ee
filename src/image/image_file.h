// Image files through OpenImageIO: PNG for colour images, OpenEXR (float32
// channels, names kept) for depth and hit counts, and reading any format back
// for golden-image tests. Every write goes through writeAtomically, so a failed
// write leaves no partial file and never clobbers an existing one; every
// failure (missing directory, unknown format, OIIO error) is an isocut::Error
// naming the file. OIIO stays inside image_file.cpp.
#pragma once

#include "image/float_image.h"
#include "image/rgb8_image.h"

#include <filesystem>

namespace isocut {

// PNG whatever the extension says (the caller chose the format by calling this).
void writePng(const std::filesystem::path& path, const Rgb8Image& image);

// OpenEXR, float32, zip-compressed, channels named by image.channelNames.
void writeExr(const std::filesystem::path& path, const FloatImage& image);

// Any format OIIO reads, as float with the file's channel names. 8-bit files
// come back normalized (byte / 255). Channel order is OIIO's for the file
// (OpenEXR keeps channels sorted by name): look channels up with channelIndex.
FloatImage readImage(const std::filesystem::path& path);

// An 8-bit file (PNG) as RGB: grey is replicated to three channels, alpha dropped.
Rgb8Image readRgb8(const std::filesystem::path& path);

}  // namespace isocut
