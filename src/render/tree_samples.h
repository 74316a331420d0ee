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
#include <cstdint>
#include <memory>

namespace isocut {

class SampleReader;

class TreeSamples {
  public:
    // The grid must not change while any reader reads it (it is held); none
    // is an empty grid (an empty domain).
    explicit TreeSamples(openvdb::FloatGrid::ConstPtr grid = nullptr);
    // The same with the domain given: a brick of a larger volume (distrib/)
    // holds only part of it, yet its normals must close the faces where the
    // whole volume ends, not where the brick does.
    TreeSamples(openvdb::FloatGrid::ConstPtr grid, const openvdb::CoordBBox& domain);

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

  private:
    friend class SampleReader;
    SampleReader& threadReader() const;

    openvdb::FloatGrid::ConstPtr grid_;
    std::array<int, 3> origin_{0, 0, 0}, dims_{0, 0, 0};
    std::uint64_t id_ = 0;  // unique per instance: keys the thread-local readers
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
        const LeafView& v = leaf(x & ~7, y & ~7, z & ~7);
        return v.p[offset(x, y, z) & v.mask];
    }

    // Corner b of cube c is voxel c + (b&1, (b>>1)&1, (b>>2)&1).
    CubeCorners corners(const std::array<int, 3>& c) { return cornersVia(near_, c); }

    // The cube's 4x4x4 neighbourhood, with the sides where the domain ends
    // marked (values there are left 0).
    CubeNeighbourhood neighbourhood(const std::array<int, 3>& c);

    // Trilinear value at an index-space point, clamped to the domain.
    float trilinear(double x, double y, double z);

    // The paper's corner gradients of cube c (intersect/normals.h), from its
    // neighbourhood. Kept for the last cubes asked about (a small
    // direct-mapped cache): at 1024² a cube holds the hits of a dozen
    // neighbouring pixels, which share them.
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
    // be refilled).
    struct Block {
        int x = 1, y = 0, z = 0;  // origin of the centre leaf; x = 1 marks it empty
        std::uint32_t have = 0;
        LeafView v[27];
        float tile[27] = {};
    };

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
        CubeCorners out;
        for (int b = 0; b < 8; ++b) {
            const int x = lx + (b & 1), y = ly + ((b >> 1) & 1), z = lz + ((b >> 2) & 1);
            const LeafView& v = view(k, 13 + (x >> 3) + 3 * (y >> 3) + 9 * (z >> 3));
            out.v[b] = v.p[offset(x, y, z) & v.mask];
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
    static constexpr int kGradientEntries = 64;

    const TreeSamples* samples_;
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
