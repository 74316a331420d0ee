#include "mpi/gather_image.h"

#include "mpi/contiguous_type.h"

#include "mpi/distributed_cast.h"
#include "util/error.h"

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace isocut {

CutImage gatherImage(const MpiSession& session, const CutImage& band, int width, int height)
{
    const int me = session.rank(), n = session.size();
    const int rows = band.colour.height;
    std::vector<int> allRows(static_cast<std::size_t>(n), 0);
    MPI_Allgather(&rows, 1, MPI_INT, allRows.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::int64_t total = 0;
    for (int r : allRows) total += r;
    if (total != height)
        throw Error("gatherImage: the ranks' bands hold " + std::to_string(total) + " rows; the image is " +
                    std::to_string(width) + "x" + std::to_string(height));
    // Every rank extracts with the same style, so all have depth or none.
    const bool depth = band.depth.channels == 1;

    // Counts in rows (a datatype of one row each), so no count or
    // displacement passes MPI's int however large the image.
    std::vector<int> displs(static_cast<std::size_t>(n), 0);
    for (int r = 1; r < n; ++r)
        displs[std::size_t(r)] = displs[std::size_t(r - 1)] + allRows[std::size_t(r - 1)];
    const auto gatherRows = [&](const void* send, void* recv, MPI_Datatype item, int perPixel) {
        const ContiguousType row(width * perPixel, item);
        MPI_Gatherv(send, rows, row.get(), recv, allRows.data(), displs.data(), row.get(), 0, MPI_COMM_WORLD);
    };
    CutImage out;
    if (me == 0) out.colour = Rgb8Image(width, height);
    gatherRows(band.colour.rgb.data(), me == 0 ? out.colour.rgb.data() : nullptr, MPI_BYTE, 3);
    if (depth) {
        if (me == 0) out.depth = FloatImage::depth(width, height);
        gatherRows(rows ? band.depth.data.data() : nullptr, me == 0 ? out.depth.data.data() : nullptr,
                   MPI_FLOAT, 1);
    }
    return out;
}

}  // namespace isocut
