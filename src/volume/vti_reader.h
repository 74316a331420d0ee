// VTK XML image data (.vti, what ParaView writes): an XML header describing
// the grid (WholeExtent, Origin, Spacing, Direction) and its point arrays,
// with the samples inline (format="ascii" or base64 "binary") or in the
// <AppendedData> section (raw or base64), whole or in zlib-compressed blocks
// (compressor="vtkZLibDataCompressor"), with UInt32 or UInt64 block headers,
// either byte order. Read here: one piece covering the whole extent, one
// scalar point array (the one PointData's Scalars names, else the first) of
// the types Int8 .. Float64. Everything else (several pieces, vectors, cell
// data only, 64-bit integers, LZ4/LZMA compression) is refused by name. Written
// here, not through VTK: see docs/ARCHITECTURE.md ("Readers of our own").
#pragma once

#include "volume/dense_volume.h"

#include <filesystem>
#include <optional>

namespace isocut {

// Reads the volume. Throws isocut::Error naming the file and the problem: not
// a VTKFile of type ImageData, a missing or unreadable attribute, an
// unsupported array, base64 or zlib data that does not decode, block sizes
// that disagree with the extent, data cut short, NaN/Inf samples unless
// replaceNonFinite is given.
DenseVolume readVti(const std::filesystem::path& path, std::optional<float> replaceNonFinite = std::nullopt);

}  // namespace isocut
