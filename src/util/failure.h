// The message for an exception caught where an app or a background task stops:
// its own message, except for running out of memory, whose what()
// ("std::bad_alloc") says nothing a user can act on.
#pragma once

#include <exception>
#include <new>
#include <string>

namespace isocut {

inline std::string failureMessage(const std::exception& e)
{
    if (dynamic_cast<const std::bad_alloc*>(&e))
        return "out of memory (std::bad_alloc): the volume, its masks, the flat traversal's bits or the "
               "image's buffers need more than this process may use (RAM, ulimit -v, a cgroup). A converted "
               ".vdb (constant regions as tiles), --traversal hdda (no dense bits), a smaller image or "
               "mpirun -np N (each rank holds one brick) need less";
    return e.what();
}

}  // namespace isocut
