// The paper's "volume of binary data": one bit per cube, set when the cube is
// transverse. The flat Amanatides–Woo traversal reads it with one bit test per
// cube it steps through. Free of OpenVDB: built from a transverse MaskGrid by
// transverse/classify.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace isocut {

class CubeBits {
  public:
    CubeBits() = default;
    // Cubes origin .. origin + dims - 1 (index-space cube coordinates), all clear.
    CubeBits(std::array<int, 3> origin, std::array<int, 3> dims);

    std::array<int, 3> origin() const { return origin_; }
    std::array<int, 3> dims() const { return dims_; }
    bool empty() const { return words_.empty(); }

    bool contains(int x, int y, int z) const
    {
        return unsigned(x - origin_[0]) < unsigned(dims_[0]) &&
               unsigned(y - origin_[1]) < unsigned(dims_[1]) && unsigned(z - origin_[2]) < unsigned(dims_[2]);
    }
    // Precondition: contains(x, y, z).
    bool test(int x, int y, int z) const
    {
        const std::uint64_t n = bitIndex(x, y, z);
        return (words_[n >> 6] >> (n & 63)) & 1u;
    }
    void set(int x, int y, int z)
    {
        const std::uint64_t n = bitIndex(x, y, z);
        words_[n >> 6] |= std::uint64_t(1) << (n & 63);
    }
    std::uint64_t count() const;
    std::size_t bytes() const { return words_.size() * sizeof(std::uint64_t); }

    // Raw words, x fastest then y then z (for bulk fills).
    std::vector<std::uint64_t>& words() { return words_; }
    const std::vector<std::uint64_t>& words() const { return words_; }
    std::uint64_t bitIndex(int x, int y, int z) const
    {
        return (std::uint64_t(z - origin_[2]) * std::uint64_t(dims_[1]) + std::uint64_t(y - origin_[1])) *
                   std::uint64_t(dims_[0]) +
               std::uint64_t(x - origin_[0]);
    }

  private:
    std::array<int, 3> origin_{0, 0, 0};
    std::array<int, 3> dims_{0, 0, 0};
    std::vector<std::uint64_t> words_;
};

}  // namespace isocut
