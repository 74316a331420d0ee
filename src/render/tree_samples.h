// The density as the renderer reads it: straight from the grid's sparse tree,
// with no dense copy, so memory follows the data and not its bounding box.
//
// Values are the tree's: getValue() of each voxel (leaf buffers, active or
// not; tiles; the background outside the tree), over the domain of the
// active voxels' bounding box, exactly the floats a dense copy of that box
// (tools::copyToDense) holds. Every image, probe and buffer is therefore the
// same, bit for bit, as from such a copy.
//
// TreeSamples is the shared, read-only part (the grid and its domain);
// SampleReader the per-thread part. A reader keeps a small direct-mapped cache
// of leaf views (a leaf's dense 8^3 buffer, or the one value of a tile),
// filled through a ValueAccessor on a miss, so the hot path — a cube's eight
// corners, the 4x4x4 neighbourhood of the paper's normals — is a few plain
// loads from the leaf buffer (z fastest, OpenVDB's leaf layout). Image tiles
// are coherent: rays of a tile meet the same few leaves, which stay cached.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/normals.h"

#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>

#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <memory>
#include <vector>

namespace isocut {

class SampleReader;

// Where readers take the floats from (the same floats either way).
enum class SampleStorage {
    Tree,       // the grid's leaf buffers and tiles: the renderer's
    DenseCopy,  // a dense copy of the domain, x fastest: the yardstick
};

class TreeSamples {
  public:
    // The grid must not change while any reader reads it (it is held); none
    // is an empty grid (an empty domain).
    explicit TreeSamples(openvdb::FloatGrid::ConstPtr grid = nullptr,
                         SampleStorage storage = SampleStorage::Tree);
    // The same with the domain given: a brick of a larger volume (distrib/)
    // holds only part of it, yet its normals must close the faces where the
    // whole volume ends, not where the brick does.
    TreeSamples(openvdb::FloatGrid::ConstPtr grid, const openvdb::CoordBBox& domain,
                SampleStorage storage = SampleStorage::Tree);

    SampleStorage storage() const { return dense_.empty() ? SampleStorage::Tree : SampleStorage::DenseCopy; }
    // Bytes of the dense copy (0 for the tree).
    std::size_t denseBytes() const { return dense_.size() * sizeof(float); }

    // The domain: the active voxels' bounding box (empty: dims 0).
    const std::array<int, 3>& origin() const { return origin_; }
    const std::array<int, 3>& dims() const { return dims_; }
    bool empty() const { return dims_[0] <= 0 || dims_[1] <= 0 || dims_[2] <= 0; }
    bool contains(int x, int y, int z) const
    {
        return unsigned(x - origin_[0]) < unsigned(dims_[0]) &&
               unsigned(y - origin_[1]) < unsigned(dims_[1]) && unsigned(z - origin_[2]) < unsigned(dims_[2]);
    }
    const openvdb::FloatGrid& grid() const { return *grid_; }

    // Trilinear value at an index-space point, clamped to the domain, through
    // this thread's reader (for callbacks such as a cap colour that run on any
    // thread without a reader of their own).
    float trilinear(double x, double y, double z) const;
    // The cube whose eight corners trilinear(x, y, z) reads: the point
    // clamped to the domain, its floor, the last layer's points given to the
    // cube below. Under mpirun the brick that owns that cube holds all eight
    // (its ghost layer), so it can answer the lookup for any rank
    // (mpi/density_caps.h). {origin} for a domain with no cubes.
    std::array<int, 3> trilinearCell(double x, double y, double z) const;

  private:
    friend class SampleReader;
    SampleReader& threadReader() const;
    void copyDense();

    openvdb::FloatGrid::ConstPtr grid_;
    std::array<int, 3> origin_{0, 0, 0}, dims_{0, 0, 0};
    std::uint64_t id_ = 0;      // unique per instance: keys the thread-local readers
    std::vector<float> dense_;  // SampleStorage::DenseCopy: the domain, x fastest
};

class SampleReader {
  public:
    explicit SampleReader(const TreeSamples& samples);
    // A copy is a fresh reader of the same samples (the caches are per object).
    SampleReader(const SampleReader& other) : SampleReader(*other.samples_) {}
    SampleReader& operator=(const SampleReader&) = delete;

    const TreeSamples& samples() const { return *samples_; }

    float value(int x, int y, int z)
    {
        if (dense_ && samples_->contains(x, y, z)) return dense_[denseOffset(x, y, z)];
        const LeafView& v = leaf(x & ~7, y & ~7, z & ~7);
        return v.p[offset(x, y, z) & v.mask];
    }

    // Corner b of cube c is voxel c + (b&1, (b>>1)&1, (b>>2)&1). With a dense
    // copy the cube must lie in the domain with its far corner (every cube a
    // traversal reports does).
    CubeCorners corners(const std::array<int, 3>& c)
    {
        if (dense_) return denseCorners(c);
        return cornersVia(near_, c);
    }

    // The cube's 4x4x4 neighbourhood, with the sides where the domain ends
    // marked (values there are left 0).
    CubeNeighbourhood neighbourhood(const std::array<int, 3>& c);

    // Trilinear value at an index-space point, clamped to the domain.
    float trilinear(double x, double y, double z);

    // The paper's corner gradients of cube c (intersect/normals.h), from its
    // neighbourhood. Kept for the cubes last asked about (a direct-mapped
    // cache of 1024, made on the first call): at 1024² a cube holds the hits
    // of a dozen neighbouring pixels, which share them.
    const CornerGradients& cornerGradients(const std::array<int, 3>& c);

  private:
    // A leaf's values: p[offset & mask], mask 511 for a leaf buffer, 0 for a
    // tile or the background (p then points at its one value).
    struct LeafView {
        const float* p = nullptr;
        std::uint32_t mask = 0;
    };
    struct Entry {
        int x = 1, y = 0, z = 0;  // leaf origin; x = 1 (not a multiple of 8) marks it empty
        LeafView view;
        float tile = 0;
    };
    // The 3x3x3 leaves around a leaf (view 13 is that leaf; view
    // 13 + dx + 3 dy + 9 dz its neighbour at (dx, dy, dz) in -1..1), fetched
    // as they are needed (have: one bit per view). A cube's corners and its
    // neighbourhood both read from the block of the cube's own leaf, so
    // consecutive cubes of a ray, and the normal at a hit just found, cost no
    // cache lookups. A tile's value is copied in (the entry it came from may
    // be refilled), four times over.
    struct Block {
        int x = 1, y = 0, z = 0;  // origin of the centre leaf; x = 1 marks it empty
        std::uint32_t have = 0;
        LeafView v[27];
        float tile[27][4] = {};  // four copies: a run of four along z reads a tile as it reads a leaf
    };

    std::size_t denseOffset(int x, int y, int z) const
    {
        const auto& o = samples_->origin();
        return (std::size_t(z - o[2]) * dimY_ + std::size_t(y - o[1])) * strideY_ + std::size_t(x - o[0]);
    }
    CubeCorners denseCorners(const std::array<int, 3>& c) const
    {
        assert(samples_->contains(c[0], c[1], c[2]) && samples_->contains(c[0] + 1, c[1] + 1, c[2] + 1));
        const float* p = dense_ + denseOffset(c[0], c[1], c[2]);
        const std::size_t sy = strideY_, sz = strideZ_;
        return CubeCorners{{p[0], p[1], p[sy], p[sy + 1], p[sz], p[sz + 1], p[sz + sy], p[sz + sy + 1]}};
    }
    CubeNeighbourhood denseNeighbourhood(const std::array<int, 3>& c, CubeNeighbourhood n) const;

    CubeCorners cornersVia(Block& blk, const std::array<int, 3>& c)
    {
        const int lx = c[0] & 7, ly = c[1] & 7, lz = c[2] & 7;
        Block& k = block(blk, c[0] - lx, c[1] - ly, c[2] - lz);
        if (lx != 7 && ly != 7 && lz != 7) {  // all eight in one leaf (343 of 512 cubes)
            const LeafView& v = view(k, 13);
            if (!v.mask) {
                const float t = *v.p;
                return CubeCorners{{t, t, t, t, t, t, t, t}};
            }
            const float* q = v.p + ((lx << 6) | (ly << 3) | lz);
            return CubeCorners{{q[0], q[64], q[8], q[72], q[1], q[65], q[9], q[73]}};
        }
        // Where a local coordinate is 7 the corners reach into the next leaf
        // along that axis: two, four or eight leaves.
        const int sx = lx == 7, sy = ly == 7, sz = lz == 7;
        std::uint32_t need = 1u << 13;  // the views read: bit 13 + x + 3y + 9z
        if (sx) need |= need << 1;
        if (sy) need |= need << 3;
        if (sz) need |= need << 9;
        for (std::uint32_t missing = need & ~k.have; missing; missing &= missing - 1)
            fetch(k, std::countr_zero(missing));
        CubeCorners out;
        for (int b = 0; b < 8; ++b) {
            const int bx = b & 1, by = (b >> 1) & 1, bz = (b >> 2) & 1;
            const LeafView& v = k.v[13 + (bx & sx) + 3 * (by & sy) + 9 * (bz & sz)];
            out.v[b] = v.p[offset(lx + bx, ly + by, lz + bz) & v.mask];
        }
        return out;
    }

    static constexpr int kEntries = 256;

    static std::uint32_t offset(int x, int y, int z)
    {
        return std::uint32_t(((x & 7) << 6) | ((y & 7) << 3) | (z & 7));
    }
    const LeafView& leaf(int ox, int oy, int oz)
    {
        if (last_->x == ox && last_->y == oy && last_->z == oz) return last_->view;
        const unsigned h =
            (unsigned(ox >> 3) * 73856093u ^ unsigned(oy >> 3) * 19349663u ^ unsigned(oz >> 3) * 83492791u) &
            unsigned(kEntries - 1);
        Entry& e = cache_[h];
        if (e.x != ox || e.y != oy || e.z != oz) fill(e, ox, oy, oz);
        last_ = &e;
        return e.view;
    }
    static Block& block(Block& b, int ox, int oy, int oz)
    {
        if (b.x != ox || b.y != oy || b.z != oz) {
            b.x = ox;
            b.y = oy;
            b.z = oz;
            b.have = 0;
        }
        return b;
    }
    const LeafView& view(Block& b, int i)
    {
        if (!((b.have >> i) & 1u)) fetch(b, i);
        return b.v[i];
    }
    void fetch(Block& b, int i);
    void fill(Entry& e, int ox, int oy, int oz);

    struct GradientEntry {
        std::array<int, 3> cube{};
        bool valid = false;  // false: empty
        CornerGradients g;
    };
    // 1024 entries (208 KiB a reader): a tile's rows revisit the cubes of the
    // rows above, and at 64 entries most misses were conflicts (CThead 1024²:
    // 113 K misses at 64, 71 K at 256, 54 K at 1024; castImage 5% fewer
    // instructions at 1024, 1% at 300²).
    static constexpr int kGradientEntries = 1024;

    const TreeSamples* samples_;
    const float* dense_ = nullptr;  // the dense copy, if the samples hold one
    std::size_t dimY_ = 0, strideY_ = 0, strideZ_ = 0;
    std::unique_ptr<std::array<GradientEntry, kGradientEntries>> gradients_;  // made on first use
    // Not registered with the tree (IsSafe = false): readers live in threads
    // and caches the tree does not know of; the tree is const while read.
    openvdb::tree::ValueAccessor<const openvdb::FloatTree, false> acc_;
    std::unique_ptr<std::array<Entry, kEntries>> entries_;
    std::array<Entry, kEntries>& cache_;
    Entry* last_;
    Block near_, trilinear_;
};

}  // namespace isocut
