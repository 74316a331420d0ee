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

}  // namespace isocut
