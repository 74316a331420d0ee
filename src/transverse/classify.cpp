#include "transverse/classify.h"

#include "util/limits.h"

#include "volume/density_grid.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <bit>
#include <cstdint>

namespace isocut {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using MaskLeaf = openvdb::MaskTree::LeafNodeType;

constexpr int kLeafDim = 8;
// Cube block [o, o+8)^3 reads voxels [o, o+8]^3: 9 per axis.
constexpr int kN = kLeafDim + 1;

int floorToLeaf(int v)
{
    return v & ~(kLeafDim - 1);
}

// The 9^3 voxel values a block of 8^3 cubes reads, gathered from the (up to)
// eight density leaves it overlaps, or from the tiles/background where a leaf
// is absent.
struct BlockValues {
    float v[kN][kN][kN];  // [z][y][x]

    // Returns false when the block is certainly uniform for every threshold
    // (all eight regions are constant tiles on the same side of each T).
    bool gather(const openvdb::FloatGrid::ConstAccessor& acc, const Coord& o, std::span<const float> Ts)
    {
        const FloatLeaf* leaf[8];
        float tile[8];
        bool anyLeaf = false;
        for (int d = 0; d < 8; ++d) {
            const Coord c =
                o + Coord((d & 1) * kLeafDim, ((d >> 1) & 1) * kLeafDim, ((d >> 2) & 1) * kLeafDim);
            leaf[d] = acc.probeConstLeaf(c);
            tile[d] = leaf[d] ? 0.f : acc.getValue(c);
            anyLeaf |= leaf[d] != nullptr;
        }
        if (!anyLeaf) {
            bool uniform = true;
            for (float T : Ts) {
                const bool in0 = tile[0] > T;
                for (int d = 1; d < 8; ++d) uniform &= (tile[d] > T) == in0;
            }
            if (uniform) return false;
        }
        for (int d = 0; d < 8; ++d) {
            const int dx = d & 1, dy = (d >> 1) & 1, dz = (d >> 2) & 1;
            const int x0 = dx ? kLeafDim : 0, x1 = dx ? kN : kLeafDim;
            const int y0 = dy ? kLeafDim : 0, y1 = dy ? kN : kLeafDim;
            const int z0 = dz ? kLeafDim : 0, z1 = dz ? kN : kLeafDim;
            for (int z = z0; z < z1; ++z)
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x)
                        v[z][y][x] = leaf[d] ? leaf[d]->getValue(FloatLeaf::coordToOffset(o + Coord(x, y, z)))
                                             : tile[d];
        }
        return true;
    }
};

// Marks the transverse cubes of one block for threshold T inside [lo, hi)
// (block-local cube ranges). Works a row of 9 corners at a time: a cube is
// transverse when some but not all of its corners are inside.
MaskLeaf* classifyBlock(const BlockValues& b, const Coord& o, float T, const int lo[3], const int hi[3])
{
    std::uint16_t row[kN][kN];  // inside bits of the 9 voxels along x, per [z][y]
    for (int z = 0; z < kN; ++z)
        for (int y = 0; y < kN; ++y) {
            std::uint16_t r = 0;
            for (int x = 0; x < kN; ++x) r |= std::uint16_t(b.v[z][y][x] > T) << x;
            row[z][y] = r;
        }
    const std::uint16_t xRange = std::uint16_t(((1u << hi[0]) - 1u) & ~((1u << lo[0]) - 1u));
    MaskLeaf* leaf = nullptr;
    for (int z = lo[2]; z < hi[2]; ++z)
        for (int y = lo[1]; y < hi[1]; ++y) {
            const std::uint16_t all = row[z][y] & row[z][y + 1] & row[z + 1][y] & row[z + 1][y + 1];
            const std::uint16_t any = row[z][y] | row[z][y + 1] | row[z + 1][y] | row[z + 1][y + 1];
            // Cube x spans corners x and x+1.
            const std::uint16_t allIn = all & (all >> 1);
            const std::uint16_t anyIn = any | (any >> 1);
            std::uint16_t t = std::uint16_t(anyIn & ~allIn & xRange);
            if (!t) continue;
            if (!leaf) leaf = new MaskLeaf(o, false);
            for (; t; t &= std::uint16_t(t - 1)) {
                const int x = std::countr_zero(t);
                leaf->setValueOn(MaskLeaf::coordToOffset(o + Coord(x, y, z)));
            }
        }
    return leaf;
}

}  // namespace

std::vector<openvdb::MaskGrid::Ptr> classifyTransverse(const openvdb::FloatGrid& density,
                                                       std::span<const float> thresholds, Progress* progress)
{
    initOpenVDB();
    checkSurfaceCount(thresholds.size(), "classify");
    const std::size_t nT = thresholds.size();
    std::vector<openvdb::MaskGrid::Ptr> masks(nT);
    for (std::size_t s = 0; s < nT; ++s) {
        masks[s] = openvdb::MaskGrid::create();
        masks[s]->setName("transverse");
        masks[s]->setTransform(density.transform().copy());
        masks[s]->insertMeta("threshold", openvdb::FloatMetadata(thresholds[s]));
    }
    const CoordBBox domain = cubeDomain(density);
    if (domain.empty() || nT == 0) return masks;

    const Coord b0(floorToLeaf(domain.min().x()), floorToLeaf(domain.min().y()),
                   floorToLeaf(domain.min().z()));
    const int nb[3] = {(domain.max().x() - b0.x()) / kLeafDim + 1, (domain.max().y() - b0.y()) / kLeafDim + 1,
                       (domain.max().z() - b0.z()) / kLeafDim + 1};
    const std::size_t blocks = std::size_t(nb[0]) * nb[1] * nb[2];

    using LeafLists = std::vector<std::vector<MaskLeaf*>>;
    tbb::enumerable_thread_specific<LeafLists> found([nT] { return LeafLists(nT); });
    tbb::enumerable_thread_specific<openvdb::FloatGrid::ConstAccessor> accessors(
        [&density] { return density.getConstAccessor(); });

    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          auto& acc = accessors.local();
                          auto& out = found.local();
                          BlockValues values;
                          for (std::size_t n = r.begin(); n != r.end(); ++n) {
                              const int bx = int(n % nb[0]), by = int((n / nb[0]) % nb[1]),
                                        bz = int(n / (std::size_t(nb[0]) * nb[1]));
                              const Coord o = b0 + Coord(bx * kLeafDim, by * kLeafDim, bz * kLeafDim);
                              int lo[3], hi[3];
                              for (int a = 0; a < 3; ++a) {
                                  lo[a] = std::max(0, domain.min()[a] - o[a]);
                                  hi[a] = std::min(kLeafDim, domain.max()[a] - o[a] + 1);
                              }
                              if (!values.gather(acc, o, thresholds)) continue;
                              for (std::size_t s = 0; s < nT; ++s)
                                  if (MaskLeaf* leaf = classifyBlock(values, o, thresholds[s], lo, hi))
                                      out[s].push_back(leaf);
                          }
                          if (progress) progress->advance(r.size());
                      });

    for (auto& lists : found)
        for (std::size_t s = 0; s < nT; ++s)
            for (MaskLeaf* leaf : lists[s]) masks[s]->tree().addLeaf(leaf);
    return masks;
}

openvdb::MaskGrid::Ptr classifyTransverse(const openvdb::FloatGrid& density, float threshold)
{
    const float Ts[1] = {threshold};
    return classifyTransverse(density, Ts).front();
}

CubeBits toCubeBits(const openvdb::MaskGrid& mask, const CoordBBox& cubes)
{
    if (cubes.empty()) return CubeBits();
    const Coord d = cubes.dim();
    CubeBits bits({cubes.min().x(), cubes.min().y(), cubes.min().z()}, {d.x(), d.y(), d.z()});
    for (auto it = mask.tree().cbeginValueOn(); it; ++it) {
        CoordBBox box;
        it.getBoundingBox(box);  // a tile covers a box of cubes
        box.intersect(cubes);
        for (auto c = box.begin(); c; ++c) bits.set((*c).x(), (*c).y(), (*c).z());
    }
    return bits;
}

}  // namespace isocut
