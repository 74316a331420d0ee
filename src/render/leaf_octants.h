// The active boxes of one mask leaf's eight 4x4x4 octants: where in an 8^3
// leaf its transverse cubes lie, finer than the leaf's own active box. The
// ray bounds (ray_bounds.h) splat these instead of the leaf's box when the
// leaf covers more than a few cells of the image: a surface sheet running
// diagonally through a leaf fills its box but only some octants, and a ray
// that starts at an octant's face steps through fewer empty cubes.
//
// Two bytes an octant (the lo and hi corner, two bits per axis, within the
// octant): 16 bytes a leaf, built once with the volume from the leaf's mask
// words (render_volume.cpp).
#pragma once

#include "traverse/cube_box.h"

#include <algorithm>
#include <array>
#include <cstdint>

namespace isocut {

class LeafOctants {
  public:
    static constexpr int kCount = 8;  // octant o = (x >> 2) | (y >> 2) << 1 | (z >> 2) << 2, local x, y, z

    // From an 8^3 OpenVDB leaf's value mask (a template, so that this header
    // needs no OpenVDB).
    template <class Leaf> static LeafOctants fromLeaf(const Leaf& leaf)
    {
        std::uint64_t words[8];
        for (int w = 0; w < 8; ++w) words[w] = leaf.getValueMask().template getWord<std::uint64_t>(w);
        return fromMask(words);
    }

    // From the leaf's 512-bit value mask, as OpenVDB lays it out: word x
    // holds the cubes (x, y, z) at bit y * 8 + z.
    static LeafOctants fromMask(const std::uint64_t (&words)[8])
    {
        LeafOctants out;
        for (int o = 0; o < kCount; ++o) {
            const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
            const std::uint64_t yz = (oy ? 0xFFFFFFFF00000000ull : 0x00000000FFFFFFFFull) &
                                     (oz ? 0xF0F0F0F0F0F0F0F0ull : 0x0F0F0F0F0F0F0F0Full);
            std::uint64_t any = 0;
            int x0 = 4, x1 = -1;
            for (int x = 4 * ox; x < 4 * ox + 4; ++x) {
                const std::uint64_t w = words[x] & yz;
                if (w == 0) continue;
                any |= w;
                x0 = std::min(x0, x - 4 * ox);
                x1 = x - 4 * ox;
            }
            if (any == 0) continue;
            const int y0 = __builtin_ctzll(any) / 8 - 4 * oy, y1 = (63 - __builtin_clzll(any)) / 8 - 4 * oy;
            std::uint64_t z = any | (any >> 32);
            z |= z >> 16;
            z |= z >> 8;
            const unsigned zs = unsigned(z & 0xFFu);
            const int z0 = __builtin_ctz(zs) - 4 * oz, z1 = 31 - __builtin_clz(zs) - 4 * oz;
            out.packed_[std::size_t(o)] =
                std::uint16_t(x0 | x1 << 2 | y0 << 4 | y1 << 6 | z0 << 8 | z1 << 10);
        }
        return out;
    }

    bool empty(int o) const { return packed_[std::size_t(o)] == kEmpty; }

    // Octant o's active box, for the leaf whose origin (its lowest cube, a
    // multiple of 8 on each axis) is origin. Precondition: !empty(o).
    CubeBox box(int o, std::array<int, 3> origin) const
    {
        const unsigned p = packed_[std::size_t(o)];
        CubeBox b;
        for (int a = 0; a < 3; ++a) {
            const int base = origin[std::size_t(a)] + 4 * ((o >> a) & 1);
            b.lo[std::size_t(a)] = base + int((p >> (4 * a)) & 3u);
            b.hi[std::size_t(a)] = base + int((p >> (4 * a + 2)) & 3u);
        }
        return b;
    }

  private:
    static constexpr std::uint16_t kEmpty = 0xFFFF;
    std::array<std::uint16_t, kCount> packed_{kEmpty, kEmpty, kEmpty, kEmpty, kEmpty, kEmpty, kEmpty, kEmpty};
};

}  // namespace isocut
