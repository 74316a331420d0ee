#include "bench/extract_floor.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isocut {

namespace {

template <bool kDepths> void floorRows(const HitBuffer& buffer, const ShadeTable& shade, Rgb8Image& out)
{
    const int w = buffer.width(), h = buffer.height();
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y < rows.end(); ++y) {
            if constexpr (kDepths) {
                const auto* p =
                    reinterpret_cast<const unsigned char*>(buffer.depth().data() + buffer.rowStart(y));
                const std::size_t bytes = (buffer.rowStart(y + 1) - buffer.rowStart(y)) * sizeof(float);
                unsigned sink = 0;
                for (std::size_t i = 0; i < bytes; i += 64) sink += p[i];
                asm volatile("" ::"r"(sink));
            }
            std::uint8_t* rgb = out.pixel(0, y);
            const std::uint32_t* off = buffer.offsets().data() + std::size_t(y) * std::size_t(w);
            const std::uint32_t o0 = off[0];
            const std::uint8_t* intensity = buffer.intensity().data() + buffer.rowStart(y);
            for (int x = 0; x < w; ++x) {
                const Rgb8 c = off[x + 1] != off[x] ? shade(0, intensity[off[x] - o0]) : Rgb8{0, 0, 0};
                rgb[3 * x] = c.r;
                rgb[3 * x + 1] = c.g;
                rgb[3 * x + 2] = c.b;
            }
        }
    });
}

}  // namespace

void extractFloorFirstHit(const HitBuffer& buffer, const ShadeTable& shade, Rgb8Image& out)
{
    floorRows<false>(buffer, shade, out);
}

void extractFloorWithDepths(const HitBuffer& buffer, const ShadeTable& shade, Rgb8Image& out)
{
    floorRows<true>(buffer, shade, out);
}

}  // namespace isocut
