#include "bench/table1_buffer.h"

#include "bench/datasets.h"

namespace isocut {

// PENDING: the intersection buffer (render/cast_buffer.h) and extraction
// have not landed; the columns say so instead of showing numbers.
BufferColumns bufferColumns(const BenchDataset&, const Camera&, int)
{
    BufferColumns b;
    for (int i = 0; i < 7; ++i) b.cells.push_back(Cell::missing("pending"));
    return b;
}

std::vector<std::string> bufferNotes()
{
    return {"cast buffer / extract / buffer size: PENDING — the intersection buffer (castBuffer) had not "
            "landed when these figures were taken."};
}

}  // namespace isocut
