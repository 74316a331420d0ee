// DICOM series (a directory of slice files, or any one file of the series),
// through GDCM (Debian libgdcm-dev), not a parser of our own. Files are grouped
// by SeriesInstanceUID; the series read is the one asked for (its UID, or its
// index in listDicomSeries' order), else the given file's, else the largest.
// Slices are sorted by ImagePositionPatient projected on the slice normal
// (never by file name or InstanceNumber); the spacing between slices comes
// from those positions (not SliceThickness or SpacingBetweenSlices, which can
// disagree with them). Refused, with the reason: unequal gaps beyond a
// tolerance, a missing slice (a gap a whole multiple of the others), gantry
// tilt (positions that move within the slice plane: a sheared volume) unless
// keepTilt, two slices at one position, mixed sizes or orientations,
// multi-frame or colour images.
//
// keepTilt: a tilted series is kept as it was scanned, without resampling:
// axis k becomes the direction from one slice's position to the next (no
// longer the normal), so the voxel grid is sheared and every voxel sits at
// its scanner position. The renderer takes any affine transform. The tilt
// must be the same between every two slices (one gantry angle), else the
// series is refused. RescaleSlope / RescaleIntercept apply per file (HU for CT), stored
// bits are masked and sign-extended as BitsStored / PixelRepresentation say;
// compressed transfer syntaxes as far as GDCM decodes them.
//
// Geometry: voxel (i, j, k) is column i, row j of slice k. The world is the
// patient coordinate system of the scanner, LPS (x to the patient's left, y
// to posterior, z to head), in millimetres: axis i is ImageOrientationPatient's
// row direction, axis j its column direction, axis k the normal (row × column,
// the slices ordered along it; with keepTilt the slice step's direction), the
// origin the first slice's position.
#pragma once

#include "volume/dense_volume.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

struct DicomSeriesInfo {
    std::string uid;
    std::string description;  // SeriesDescription, may be empty
    std::string modality;     // CT, MR, ...
    std::size_t files = 0;
};

// The series in path (a directory, or the directory of a file), ordered by
// file count (largest first), then UID. Files that are not DICOM are skipped.
// Throws isocut::Error when path does not exist or holds no DICOM image file.
std::vector<DicomSeriesInfo> listDicomSeries(const std::filesystem::path& path);

// Reads one series as a volume. series: "" (the given file's series, or the
// largest), a SeriesInstanceUID, or an index into listDicomSeries. Throws
// isocut::Error naming the series and the problem (see above); an unknown
// series lists those there are.
DenseVolume readDicom(const std::filesystem::path& path, const std::string& series = "",
                      std::optional<float> replaceNonFinite = std::nullopt, bool keepTilt = false);

}  // namespace isocut
