#include "mpi/gather_image.h"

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

    CutImage out;
    std::vector<int> counts(static_cast<std::size_t>(n)), displs(static_cast<std::size_t>(n));
    const auto layout = [&](int perPixel) {
        int at = 0;
        for (int r = 0; r < n; ++r) {
            counts[std::size_t(r)] = allRows[std::size_t(r)] * width * perPixel;
            displs[std::size_t(r)] = at;
            at += counts[std::size_t(r)];
        }
    };
    if (me == 0) out.colour = Rgb8Image(width, height);
    layout(3);
    MPI_Gatherv(band.colour.rgb.data(), rows * width * 3, MPI_BYTE, me == 0 ? out.colour.rgb.data() : nullptr,
                counts.data(), displs.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    if (depth) {
        if (me == 0) out.depth = FloatImage::depth(width, height);
        layout(1);
        MPI_Gatherv(rows ? band.depth.data.data() : nullptr, rows * width, MPI_FLOAT,
                    me == 0 ? out.depth.data.data() : nullptr, counts.data(), displs.data(), MPI_FLOAT, 0,
                    MPI_COMM_WORLD);
    }
    return out;
}

}  // namespace isocut
