#include "bench/effects_buffer.h"

#include "bench/datasets.h"

namespace isocut {

// PENDING: the intersection buffer (render/cast_buffer.h) has not landed.
std::vector<std::vector<Cell>> bufferEffectRows(const BenchDataset&, const Camera&, int)
{
    std::vector<std::vector<Cell>> rows;
    for (const char* e :
         {"cast buffer (every hit stored)", "+ stored normals", "extract + translucency", "extract + caps"})
        rows.push_back({e, Cell::missing("pending"), Cell::missing("pending"), Cell::missing("pending"),
                        Cell::missing("pending")});
    return rows;
}

std::vector<std::string> bufferEffectNotes()
{
    return {"buffer rows: PENDING — the intersection buffer (castBuffer) had not landed when these figures "
            "were taken."};
}

}  // namespace isocut
