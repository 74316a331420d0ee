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

// The extent of a lower internal node (128^3): the unit regions are skipped in.
constexpr int kNodeDim = int(openvdb::FloatTree::RootNodeType::ChildNodeType::ChildNodeType::DIM);

int floorToNode(int v)
{
    return v & ~(kNodeDim - 1);
}

// Whether every block of the 128^3 region at s is certainly uniform: the
// blocks read s and the first voxels of its seven upper neighbours, so when
// each of those eight regions is one value (a tile above the 128^3 node
// level, or the background: no node of that level or below) on the same side
// of each threshold, no cube there is transverse.
bool uniformRegion(const openvdb::FloatGrid::ConstAccessor& acc, const Coord& s, std::span<const float> Ts)
{
    float value[8];
    for (int d = 0; d < 8; ++d) {
        const Coord c = s + Coord((d & 1) * kNodeDim, ((d >> 1) & 1) * kNodeDim, ((d >> 2) & 1) * kNodeDim);
        // Depth -1 (background) or 0..1: a value for the whole 128^3 region
        // or more; 2 and 3 mean a lower node holds tiles or leaves there.
        if (acc.getValueDepth(c) > 1) return false;
        value[d] = acc.getValue(c);
    }
    for (float T : Ts) {
        const bool in0 = value[0] > T;
        for (int d = 1; d < 8; ++d)
            if ((value[d] > T) != in0) return false;
    }
    return true;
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
            if (!leaf[d]) {
                for (int z = z0; z < z1; ++z)
                    for (int y = y0; y < y1; ++y)
                        for (int x = x0; x < x1; ++x) v[z][y][x] = tile[d];
                continue;
            }
            // The leaf buffer directly (z fastest: offset x*64 + y*8 + z), not
            // a getValue per voxel: most of a sparse open is this gather.
            const float* p = leaf[d]->buffer().data();
            for (int z = z0; z < z1; ++z)
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x)
                        v[z][y][x] = p[((x & (kLeafDim - 1)) << 6) | ((y & (kLeafDim - 1)) << 3) |
                                       (z & (kLeafDim - 1))];
        }
        return true;
    }
};

// Marks the cubes of one block inside [lo, hi) (block-local cube ranges)
// that are transverse for any of the thresholds Ts (one threshold: its own
// mask; several: their union). Works a row of 9 corners at a time: a cube is
// transverse when some but not all of its corners are inside.
MaskLeaf* classifyBlock(const BlockValues& b, const Coord& o, std::span<const float> Ts, const int lo[3],
                        const int hi[3])
{
    std::uint16_t cubes[kLeafDim][kLeafDim] = {};  // transverse bits along x, per [z][y]
    const std::uint16_t xRange = std::uint16_t(((1u << hi[0]) - 1u) & ~((1u << lo[0]) - 1u));
    bool some = false;
    for (float T : Ts) {
        std::uint16_t row[kN][kN];  // inside bits of the 9 voxels along x, per [z][y]
        for (int z = 0; z < kN; ++z)
            for (int y = 0; y < kN; ++y) {
                std::uint16_t r = 0;
                for (int x = 0; x < kN; ++x) r |= std::uint16_t(b.v[z][y][x] > T) << x;
                row[z][y] = r;
            }
        for (int z = lo[2]; z < hi[2]; ++z)
            for (int y = lo[1]; y < hi[1]; ++y) {
                const std::uint16_t all = row[z][y] & row[z][y + 1] & row[z + 1][y] & row[z + 1][y + 1];
                const std::uint16_t any = row[z][y] | row[z][y + 1] | row[z + 1][y] | row[z + 1][y + 1];
                // Cube x spans corners x and x+1.
                const std::uint16_t allIn = all & (all >> 1);
                const std::uint16_t anyIn = any | (any >> 1);
                const std::uint16_t t = std::uint16_t(anyIn & ~allIn & xRange);
                cubes[z][y] |= t;
                some |= t != 0;
            }
    }
    if (!some) return nullptr;
    MaskLeaf* leaf = new MaskLeaf(o, false);
    for (int z = lo[2]; z < hi[2]; ++z)
        for (int y = lo[1]; y < hi[1]; ++y)
            for (std::uint16_t t = cubes[z][y]; t; t &= std::uint16_t(t - 1)) {
                const int x = std::countr_zero(t);
                leaf->setValueOn(MaskLeaf::coordToOffset(o + Coord(x, y, z)));
            }
    return leaf;
}

}  // namespace

std::vector<openvdb::MaskGrid::Ptr> classifyTransverse(const openvdb::FloatGrid& density,
                                                       std::span<const float> thresholds, Progress* progress)
{
    return classifyTransverse(density, thresholds, cubeDomain(density), progress);
}

namespace {

// Into masks[0] the union of the thresholds' transverse cubes (unite), or
// into masks[s] threshold s's.
void classifyInto(const openvdb::FloatGrid& density, std::span<const float> thresholds,
                  const CoordBBox& domain, bool unite, std::vector<openvdb::MaskGrid::Ptr>& masks,
                  Progress* progress)
{
    const std::size_t nT = thresholds.size();
    const std::size_t nMasks = masks.size();

    // Blocks are visited by 128^3 region (a lower internal node's extent): a
    // region whose blocks read only constant regions of 128^3 or more (tiles
    // of the upper levels, the background) on one side of every threshold is
    // skipped whole, so a sparse volume costs its nodes, not its bounding box.
    const Coord s0(floorToNode(domain.min().x()), floorToNode(domain.min().y()),
                   floorToNode(domain.min().z()));
    const int ns[3] = {(domain.max().x() - s0.x()) / kNodeDim + 1, (domain.max().y() - s0.y()) / kNodeDim + 1,
                       (domain.max().z() - s0.z()) / kNodeDim + 1};
    const std::size_t regions = std::size_t(ns[0]) * ns[1] * ns[2];

    using LeafLists = std::vector<std::vector<MaskLeaf*>>;
    tbb::enumerable_thread_specific<LeafLists> found([nMasks] { return LeafLists(nMasks); });
    tbb::enumerable_thread_specific<openvdb::FloatGrid::ConstAccessor> accessors(
        [&density] { return density.getConstAccessor(); });

    // A region's blocks are classified a layer of blocks (8 slices) per task:
    // a volume of one or a few regions (hydrogen's 128^3 is one) would
    // otherwise run on one thread.
    // (The accessor and the lists are the running thread's; a thread that
    // waits in a nested loop runs other tasks, one at a time.)
    const auto classifyLayer = [&](int z, const int(&first)[3], const int(&last)[3]) {
        auto& acc = accessors.local();
        auto& out = found.local();
        BlockValues values;
        for (int y = first[1]; y <= last[1]; y += kLeafDim)
            for (int x = first[0]; x <= last[0]; x += kLeafDim) {
                const Coord o(x, y, z);
                int lo[3], hi[3];
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::max(0, domain.min()[a] - o[a]);
                    hi[a] = std::min(kLeafDim, domain.max()[a] - o[a] + 1);
                }
                if (!values.gather(acc, o, thresholds)) continue;
                if (unite) {
                    if (MaskLeaf* leaf = classifyBlock(values, o, thresholds, lo, hi)) out[0].push_back(leaf);
                    continue;
                }
                for (std::size_t t = 0; t < nT; ++t)
                    if (MaskLeaf* leaf = classifyBlock(values, o, thresholds.subspan(t, 1), lo, hi))
                        out[t].push_back(leaf);
            }
    };
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, regions, 1), [&](const tbb::blocked_range<std::size_t>& r) {
            std::size_t visited = 0;
            for (std::size_t n = r.begin(); n != r.end(); ++n) {
                const Coord s = s0 + Coord(int(n % ns[0]) * kNodeDim, int((n / ns[0]) % ns[1]) * kNodeDim,
                                           int(n / (std::size_t(ns[0]) * ns[1])) * kNodeDim);
                // Blocks of s and their range of block origins within the domain.
                int first[3], last[3];
                for (int a = 0; a < 3; ++a) {
                    first[a] = std::max(s[a], floorToLeaf(domain.min()[a]));
                    last[a] = std::min(s[a] + kNodeDim - kLeafDim, floorToLeaf(domain.max()[a]));
                }
                const int layers = (last[2] - first[2]) / kLeafDim + 1;
                const std::size_t count = std::size_t((last[0] - first[0]) / kLeafDim + 1) *
                                          std::size_t((last[1] - first[1]) / kLeafDim + 1) *
                                          std::size_t(layers);
                visited += count;
                if (uniformRegion(accessors.local(), s, thresholds)) continue;
                tbb::parallel_for(tbb::blocked_range<int>(0, layers, 1),
                                  [&](const tbb::blocked_range<int>& l) {
                                      for (int i = l.begin(); i != l.end(); ++i)
                                          classifyLayer(first[2] + i * kLeafDim, first, last);
                                  });
            }
            if (progress) progress->advance(visited);
        });

    for (auto& lists : found)
        for (std::size_t s = 0; s < nMasks; ++s)
            for (MaskLeaf* leaf : lists[s]) masks[s]->tree().addLeaf(leaf);
}

openvdb::MaskGrid::Ptr newMask(const openvdb::FloatGrid& density)
{
    openvdb::MaskGrid::Ptr mask = openvdb::MaskGrid::create();
    mask->setName("transverse");
    mask->setTransform(density.transform().copy());
    return mask;
}

}  // namespace

std::vector<openvdb::MaskGrid::Ptr> classifyTransverse(const openvdb::FloatGrid& density,
                                                       std::span<const float> thresholds,
                                                       const CoordBBox& domain, Progress* progress)
{
    initOpenVDB();
    checkSurfaceCount(thresholds.size(), "classify");
    std::vector<openvdb::MaskGrid::Ptr> masks(thresholds.size());
    for (std::size_t s = 0; s < masks.size(); ++s) {
        masks[s] = newMask(density);
        masks[s]->insertMeta("threshold", openvdb::FloatMetadata(thresholds[s]));
    }
    if (!domain.empty() && !thresholds.empty())
        classifyInto(density, thresholds, domain, false, masks, progress);
    return masks;
}

openvdb::MaskGrid::Ptr classifyTransverseUnion(const openvdb::FloatGrid& density,
                                               std::span<const float> thresholds, const CoordBBox& domain,
                                               Progress* progress)
{
    initOpenVDB();
    checkSurfaceCount(thresholds.size(), "classify");
    std::vector<openvdb::MaskGrid::Ptr> masks{newMask(density)};
    if (!domain.empty() && !thresholds.empty())
        classifyInto(density, thresholds, domain, true, masks, progress);
    return masks.front();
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
