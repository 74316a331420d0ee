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

TreeSamples::TreeSamples(openvdb::FloatGrid::ConstPtr grid, const openvdb::CoordBBox& box)
    : grid_(std::move(grid)), id_(nextId())
{
    if (!grid_) grid_ = openvdb::FloatGrid::create();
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
    const int dx = i % 3 - 1, dy = (i / 3) % 3 - 1, dz = i / 9 - 1;
    const LeafView& v = leaf(b.x + 8 * dx, b.y + 8 * dy, b.z + 8 * dz);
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
    // Per axis, the four voxels c-1 .. c+2 lie in the cube's leaf or reach
    // into the one below or above it: which (-1..1), and the offset part.
    const int centre[3] = {c[0] & ~7, c[1] & ~7, c[2] & ~7};
    std::uint32_t part[3][4];
    int rel[3][4];
    for (int a = 0; a < 3; ++a) {
        const int shift = a == 0 ? 6 : a == 1 ? 3 : 0;
        for (int i = 0; i < 4; ++i) {
            const int v = c[a] - 1 + i;
            rel[a][i] = (v - centre[a]) >> 3;  // arithmetic: -1, 0 or 1
            part[a][i] = std::uint32_t(v & 7) << shift;
        }
    }
    Block& blk = block(near_, centre[0], centre[1], centre[2]);
    if (rel[0][0] == 0 && rel[0][3] == 0 && rel[1][0] == 0 && rel[1][3] == 0 && rel[2][0] == 0 &&
        rel[2][3] == 0) {
        // 125 of 512 cubes: sixteen runs of four along z in the cube's own leaf
        const LeafView& v = view(blk, 13);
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
    for (int z = rel[2][0]; z <= rel[2][3]; ++z)
        for (int y = rel[1][0]; y <= rel[1][3]; ++y)
            for (int x = rel[0][0]; x <= rel[0][3]; ++x) view(blk, 13 + x + 3 * y + 9 * z);
    const LeafView* views = blk.v;
    const bool zInOne = rel[2][0] == rel[2][3];  // the common case: runs of four along z in one leaf
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int xy = 13 + rel[0][i] + 3 * rel[1][j];
            const std::uint32_t o = part[0][i] | part[1][j];
            if (zInOne && views[xy + 9 * rel[2][0]].mask) {
                const float* q = views[xy + 9 * rel[2][0]].p + (o | part[2][0]);
                for (int k = 0; k < 4; ++k) n.v[k][j][i] = q[k];
                continue;
            }
            for (int k = 0; k < 4; ++k) {
                const LeafView& v = views[xy + 9 * rel[2][k]];
                n.v[k][j][i] = v.p[(o | part[2][k]) & v.mask];
            }
        }
    return n;
}

const CornerGradients& SampleReader::cornerGradients(const std::array<int, 3>& c)
{
    if (!gradients_) gradients_ = std::make_unique<std::array<GradientEntry, kGradientEntries>>();
    const unsigned h =
        (unsigned(c[0]) * 73856093u ^ unsigned(c[1]) * 19349663u ^ unsigned(c[2]) * 83492791u) &
        unsigned(kGradientEntries - 1);
    GradientEntry& e = (*gradients_)[h];
    if (!e.valid || e.cube != c) {
        e.g = isocut::cornerGradients(neighbourhood(c));
        e.cube = c;
        e.valid = true;
    }
    return e.g;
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
    // Corner b of the cell at i0, clamped to the domain. With every axis
    // longer than one voxel i0 + 1 lies in the domain: the corners of cube
    // i0, read through a block of leaf views.
    CubeCorners k;
    if (dims[0] > 1 && dims[1] > 1 && dims[2] > 1) {
        k = cornersVia(trilinear_, {i0[0], i0[1], i0[2]});
    } else {
        for (int b = 0; b < 8; ++b)
            k.v[b] = value(std::min(i0[0] + (b & 1), origin[0] + dims[0] - 1),
                           std::min(i0[1] + ((b >> 1) & 1), origin[1] + dims[1] - 1),
                           std::min(i0[2] + ((b >> 2) & 1), origin[2] + dims[2] - 1));
    }
    const double c00 = double(k.v[0]) * (1 - f[0]) + double(k.v[1]) * f[0];
    const double c10 = double(k.v[2]) * (1 - f[0]) + double(k.v[3]) * f[0];
    const double c01 = double(k.v[4]) * (1 - f[0]) + double(k.v[5]) * f[0];
    const double c11 = double(k.v[6]) * (1 - f[0]) + double(k.v[7]) * f[0];
    const double c0 = c00 * (1 - f[1]) + c10 * f[1];
    const double c1 = c01 * (1 - f[1]) + c11 * f[1];
    return float(c0 * (1 - f[2]) + c1 * f[2]);
}

}  // namespace isocut
