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

}  // namespace isocut
