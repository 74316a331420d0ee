// Builds a HitBuffer from many threads without a lock per hit. Each task (a
// tile, a row) takes a Chunk, appends its pixels' hits to it locally, and
// submits it once (one mutex lock per chunk); assemble() then counts hits per
// pixel, turns the counts into offsets and copies every chunk into place in
// parallel.
//
//   HitBufferBuilder builder(w, h, layout, maxHitsPerRay);
//   tbb::parallel_for(tiles, [&](Tile t) {
//       HitBufferBuilder::Chunk chunk = builder.chunk();
//       for (pixel in t) { chunk.beginPixel(x, y); for (hit) chunk.add(sample); }
//       builder.submit(std::move(chunk));
//   });
//   HitBuffer buffer = builder.assemble();
//
// A ray's hits arrive in depth order from the traversal; the chunk keeps the
// first maxHitsPerRay of them (0 = no cap) and counts the rest as dropped, so a
// noisy volume cannot exhaust memory. Hits added out of order are sorted
// (stably) when the pixel closes. Pixels never begun have no hits.
#pragma once

#include "hitbuffer/hit_buffer.h"

#include <cstdint>
#include <mutex>
#include <vector>

namespace isocut {

class HitBufferBuilder {
  public:
    class Chunk {
      public:
        // Starts pixel (x, y); the previous pixel of this chunk is closed.
        void beginPixel(int x, int y);
        // Appends a hit to the current pixel. Throws std::logic_error without
        // a current pixel or for a NaN depth.
        void add(const HitSample& hit);

        std::size_t hitCount() const { return c_.depth.size(); }

      private:
        friend class HitBufferBuilder;
        Chunk(int width, int height, HitLayout layout, int cap);
        void closePixel();

        int width_, height_;
        HitLayout layout_;
        std::uint32_t cap_;
        std::vector<std::uint32_t> pixels_;  // pixel index of each run
        std::vector<std::uint32_t> starts_;  // first hit of each run in this chunk; one extra at the end
        HitChannels c_;
        std::uint64_t dropped_ = 0;
        bool open_ = false;
    };

    // maxHitsPerRay: 0 = unlimited. Throws isocut::Error for a bad size.
    HitBufferBuilder(int width, int height, HitLayout layout, int maxHitsPerRay = 0);

    Chunk chunk() const { return Chunk(width_, height_, layout_, maxHitsPerRay_); }
    void submit(Chunk&& chunk);  // thread-safe

    // Consumes the submitted chunks. Throws std::logic_error when a pixel was
    // submitted twice.
    HitBuffer assemble();

  private:
    int width_, height_;
    HitLayout layout_;
    int maxHitsPerRay_;
    std::mutex mutex_;
    std::vector<Chunk> chunks_;
};

}  // namespace isocut
