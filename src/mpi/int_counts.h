// MPI's counts and displacements are ints. These check what would not fit
// (throwing isocut::Error, which together() makes every rank's) instead of
// letting it wrap. Internal to mpi/.
#pragma once

#include "util/error.h"

#include <cstddef>
#include <limits>
#include <span>
#include <string>

namespace isocut {

inline int checkedCount(std::size_t n, const char* what)
{
    if (n > std::size_t(std::numeric_limits<int>::max()))
        throw Error(std::string(what) + ": " + std::to_string(n) + " items pass MPI's int counts");
    return int(n);
}

// displs[r] = the sum of counts[0..r), each checked; returns the total,
// checked too.
inline std::size_t displacementsOf(std::span<const int> counts, std::span<int> displs, const char* what)
{
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
        displs[r] = checkedCount(total, what);
        total += std::size_t(counts[r]);
    }
    checkedCount(total, what);
    return total;
}

}  // namespace isocut
