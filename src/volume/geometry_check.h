// Spacing and origin as readers take them from files and flags: a zero,
// negative or NaN spacing would give a singular or mirrored transform much later
// and far from the cause, so every reader checks them where they enter.
#pragma once

#include <array>
#include <string>

namespace isocut {

// Throws isocut::Error (naming `what`) unless every spacing is finite and > 0
// and every origin component finite.
void checkGeometry(const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                   const std::string& what);

// Throws isocut::Error (naming `what`) unless every axis direction is finite and
// of unit length (within 1e-3, as headers round them), and the three are not
// (nearly) coplanar: |det| of the unit axes ≥ 1e-3. Oblique and non-orthogonal
// (sheared) axes pass; a flipped (left-handed) set passes.
void checkAxes(const std::array<std::array<double, 3>, 3>& axes, const std::string& what);

// Normalises three axis vectors in place, returning their lengths (the
// spacing), for formats that give one matrix of spacing × direction (NIfTI's
// sform, VTK's Direction is already unit). Throws isocut::Error (naming `what`)
// for a zero or non-finite vector.
std::array<double, 3> splitSpacing(std::array<std::array<double, 3>, 3>& axes, const std::string& what);
}  // namespace isocut
