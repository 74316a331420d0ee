#include "volume/geometry_check.h"

#include "util/error.h"

#include <cmath>
#include <sstream>

namespace isocut {

void checkGeometry(const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                   const std::string& what)
{
    for (int a = 0; a < 3; ++a) {
        if (!(std::isfinite(spacing[a]) && spacing[a] > 0)) {
            std::ostringstream os;
            os << what << ": spacing "
               << "xyz"[a] << " is " << spacing[a] << "; it must be finite and > 0";
            throw Error(os.str());
        }
        if (!std::isfinite(origin[a])) {
            std::ostringstream os;
            os << what << ": origin "
               << "xyz"[a] << " is " << origin[a] << "; it must be finite";
            throw Error(os.str());
        }
    }
}

void checkAxes(const std::array<std::array<double, 3>, 3>& axes, const std::string& what)
{
    for (int a = 0; a < 3; ++a) {
        const auto& v = axes[a];
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(std::isfinite(len) && std::abs(len - 1.0) < 1e-3)) {
            std::ostringstream os;
            os << what << ": direction of axis "
               << "xyz"[a] << " (" << v[0] << ", " << v[1] << ", " << v[2] << ") is not a finite unit vector";
            throw Error(os.str());
        }
    }
    const auto& x = axes[0];
    const auto& y = axes[1];
    const auto& z = axes[2];
    const double det = x[0] * (y[1] * z[2] - y[2] * z[1]) - x[1] * (y[0] * z[2] - y[2] * z[0]) +
                       x[2] * (y[0] * z[1] - y[1] * z[0]);
    if (!(std::abs(det) >= 1e-3)) {
        std::ostringstream os;
        os << what << ": the axis directions are coplanar (determinant " << det
           << "): the volume has no 3-D geometry";
        throw Error(os.str());
    }
}

std::array<double, 3> splitSpacing(std::array<std::array<double, 3>, 3>& axes, const std::string& what)
{
    std::array<double, 3> spacing{};
    for (int a = 0; a < 3; ++a) {
        auto& v = axes[a];
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(std::isfinite(len) && len > 0)) {
            std::ostringstream os;
            os << what << ": axis "
               << "xyz"[a] << " has " << (std::isfinite(len) ? "zero" : "non-finite")
               << " length in the transform";
            throw Error(os.str());
        }
        for (double& c : v) c /= len;
        spacing[a] = len;
    }
    return spacing;
}

}  // namespace isocut
