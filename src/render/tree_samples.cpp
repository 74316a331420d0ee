#include "render/tree_samples.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace isocut {

namespace {

std::uint64_t nextId()
{
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
}

}  // namespace

TreeSamples::TreeSamples(openvdb::FloatGrid::ConstPtr grid) : grid_(std::move(grid)), id_(nextId())
{
    if (!grid_) grid_ = openvdb::FloatGrid::create();
    const openvdb::CoordBBox box = grid_->evalActiveVoxelBoundingBox();
    if (box.empty()) return;
    origin_ = {box.min().x(), box.min().y(), box.min().z()};
    dims_ = {box.dim().x(), box.dim().y(), box.dim().z()};
}

SampleReader& TreeSamples::threadReader() const
{
    // A few slots per thread, keyed by instance id (never by address: a new
    // volume may reuse a freed one's). A stale slot is only ever replaced.
    struct Slot {
        std::uint64_t id = 0;
        std::unique_ptr<SampleReader> reader;
    };
    thread_local std::array<Slot, 4> slots;
    thread_local unsigned next = 0;
    for (Slot& s : slots)
        if (s.id == id_) return *s.reader;
    Slot& s = slots[next++ % slots.size()];
    s.reader = std::make_unique<SampleReader>(*this);
    s.id = id_;
    return *s.reader;
}

float TreeSamples::trilinear(double x, double y, double z) const
{
    return threadReader().trilinear(x, y, z);
}

SampleReader::SampleReader(const TreeSamples& samples)
    : samples_(&samples), acc_(samples.grid().tree()),
      entries_(std::make_unique<std::array<Entry, kEntries>>()), cache_(*entries_), last_(&cache_[0])
{
}

void SampleReader::fill(Entry& e, int ox, int oy, int oz)
{
    const openvdb::Coord ijk(ox, oy, oz);
    e.x = ox;
    e.y = oy;
    e.z = oz;
    if (const auto* leaf = acc_.probeConstLeaf(ijk)) {
        e.view = LeafView{leaf->buffer().data(), 511u};
    } else {
        // No leaf: the whole 8^3 block is one tile of a higher level, or the
        // background where the tree has nothing.
        e.tile = acc_.getValue(ijk);
        e.view = LeafView{&e.tile, 0u};
    }
}

void SampleReader::fetch(Block& b, int i)
{
    const LeafView& v = leaf(b.x + 8 * (i & 1), b.y + 8 * ((i >> 1) & 1), b.z + 8 * ((i >> 2) & 1));
    if (v.mask) {
        b.v[i] = v;
    } else {
        b.tile[i] = *v.p;
        b.v[i] = LeafView{&b.tile[i], 0u};
    }
    b.have |= 1u << i;
}

CubeNeighbourhood SampleReader::neighbourhood(const std::array<int, 3>& c)
{
    const TreeSamples& s = *samples_;
    CubeNeighbourhood n;
    const auto& o = s.origin();
    const auto& d = s.dims();
    if (c[0] - 1 < o[0]) n.border |= BorderLowX;
    if (c[0] + 2 > o[0] + d[0] - 1) n.border |= BorderHighX;
    if (c[1] - 1 < o[1]) n.border |= BorderLowY;
    if (c[1] + 2 > o[1] + d[1] - 1) n.border |= BorderHighY;
    if (c[2] - 1 < o[2]) n.border |= BorderLowZ;
    if (c[2] + 2 > o[2] + d[2] - 1) n.border |= BorderHighZ;
    if (n.border != 0) {
        for (int k = -1; k <= 2; ++k)
            for (int j = -1; j <= 2; ++j)
                for (int i = -1; i <= 2; ++i) {
                    const int x = c[0] + i, y = c[1] + j, z = c[2] + k;
                    n.at(i, j, k) = s.contains(x, y, z) ? value(x, y, z) : 0.f;
                }
        return n;
    }
    // Per axis, the four voxels c-1 .. c+2 lie in one leaf or in two (the
    // leaf of c-1 and the next): which one, and the offset part within it.
    const int base[3] = {(c[0] - 1) & ~7, (c[1] - 1) & ~7, (c[2] - 1) & ~7};
    std::uint32_t part[3][4];
    int side[3][4];
    bool oneLeaf = true;
    for (int a = 0; a < 3; ++a) {
        const int shift = a == 0 ? 6 : a == 1 ? 3 : 0;
        for (int i = 0; i < 4; ++i) {
            const int v = c[a] - 1 + i;
            side[a][i] = (v - base[a]) >> 3;
            part[a][i] = std::uint32_t(v & 7) << shift;
            oneLeaf &= side[a][i] == 0;
        }
    }
    Block& blk = block(neighbourhood_, base[0], base[1], base[2]);
    if (oneLeaf) {  // 125 of 512 cubes: sixteen runs of four along z in one buffer
        const LeafView& v = view(blk, 0);
        if (!v.mask) {
            std::fill_n(&n.v[0][0][0], 64, *v.p);
            return n;
        }
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const float* q = v.p + (part[0][i] | part[1][j] | part[2][0]);
                for (int k = 0; k < 4; ++k) n.v[k][j][i] = q[k];
            }
        return n;
    }
    // The leaves the 4x4x4 voxels reach (two to eight), then plain reads.
    for (int b = 0; b < 8; ++b)
        if ((b & 1) <= side[0][3] && ((b >> 1) & 1) <= side[1][3] && ((b >> 2) & 1) <= side[2][3])
            view(blk, b);
    const LeafView* views = blk.v;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int xy = side[0][i] | (side[1][j] << 1);
            const std::uint32_t o = part[0][i] | part[1][j];
            for (int k = 0; k < 4; ++k) {
                const LeafView& v = views[xy | (side[2][k] << 2)];
                n.v[k][j][i] = v.p[(o | part[2][k]) & v.mask];
            }
        }
    return n;
}

float SampleReader::trilinear(double x, double y, double z)
{
    const TreeSamples& s = *samples_;
    if (s.empty()) return 0.f;
    const auto& origin = s.origin();
    const auto& dims = s.dims();
    const double p[3] = {x, y, z};
    int i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        const double lo = origin[a], hi = origin[a] + dims[a] - 1;
        const double q = std::isfinite(p[a]) ? std::clamp(p[a], lo, hi) : lo;
        int i = int(std::floor(q));
        if (i >= origin[a] + dims[a] - 1) i = std::max(origin[a], origin[a] + dims[a] - 2);
        i0[a] = i;
        f[a] = dims[a] > 1 ? q - i : 0.0;
    }
    auto v = [&](int dx, int dy, int dz) {
        return double(value(std::min(i0[0] + dx, origin[0] + dims[0] - 1),
                            std::min(i0[1] + dy, origin[1] + dims[1] - 1),
                            std::min(i0[2] + dz, origin[2] + dims[2] - 1)));
    };
    const double c00 = v(0, 0, 0) * (1 - f[0]) + v(1, 0, 0) * f[0];
    const double c10 = v(0, 1, 0) * (1 - f[0]) + v(1, 1, 0) * f[0];
    const double c01 = v(0, 0, 1) * (1 - f[0]) + v(1, 0, 1) * f[0];
    const double c11 = v(0, 1, 1) * (1 - f[0]) + v(1, 1, 1) * f[0];
    const double c0 = c00 * (1 - f[1]) + c10 * f[1];
    const double c1 = c01 * (1 - f[1]) + c11 * f[1];
    return float(c0 * (1 - f[2]) + c1 * f[2]);
}

}  // namespace isocut
