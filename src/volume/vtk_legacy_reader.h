// Legacy VTK files (.vtk) holding STRUCTURED_POINTS: a text header
// ("# vtk DataFile Version x.y", a title, ASCII or BINARY, DATASET
// STRUCTURED_POINTS, DIMENSIONS, SPACING or ASPECT_RATIO, ORIGIN), then
// POINT_DATA n and one SCALARS array (one component; LOOKUP_TABLE optional),
// big-endian when BINARY, as the format defines. Other datasets, FIELD data,
// vectors and cell data only are refused by name. Written here, not through
// VTK: see docs/ARCHITECTURE.md ("Readers of our own").
#pragma once

#include "volume/dense_volume.h"

#include <filesystem>
#include <optional>

namespace isocut {

// Reads the volume. Throws isocut::Error naming the file, the line and the
// problem: no vtk magic, another dataset type, a missing or broken DIMENSIONS
// / SPACING / ORIGIN / POINT_DATA / SCALARS line, a point count that disagrees
// with the dims, data cut short, NaN/Inf samples unless replaceNonFinite.
DenseVolume readVtkLegacy(const std::filesystem::path& path,
                          std::optional<float> replaceNonFinite = std::nullopt);

}  // namespace isocut
