#include "render/tree_samples.h"

#include "util/error.h"

#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>

namespace isocut {

namespace {

// Along one axis, the four voxels c-1 .. c+2 of a neighbourhood, for the
// cube's local coordinate l = c & 7: voxel i lies in the leaf at offset
// leaf[i] (-1, 0, 1) from the cube's, at local coordinate local[i] there;
// the first `lower` of them in the leaf of voxel 0; span says which leaves
// they reach (0: the cube's own, 1: the one below too, 2: the one above too).
struct NearVoxels {
    std::int8_t leaf[4], local[4];
    int lower, span;
};
constexpr NearVoxels nearVoxels(int l)
{
    NearVoxels n{};
    for (int i = 0; i < 4; ++i) {
        const int v = l - 1 + i;
        n.leaf[i] = std::int8_t(v < 0 ? -1 : v > 7 ? 1 : 0);
        n.local[i] = std::int8_t(v & 7);
        n.lower += n.leaf[i] == n.leaf[0];
    }
    n.span = n.leaf[0] < 0 ? 1 : n.leaf[3] > 0 ? 2 : 0;
    return n;
}
constexpr NearVoxels kNear[8] = {nearVoxels(0), nearVoxels(1), nearVoxels(2), nearVoxels(3),
                                 nearVoxels(4), nearVoxels(5), nearVoxels(6), nearVoxels(7)};

// The block's views (bit 13 + x + 3y + 9z) a neighbourhood reads, by the
// three axes' spans (index sx + 3 sy + 9 sz).
constexpr std::array<std::uint32_t, 27> needViews()
{
    std::array<std::uint32_t, 27> m{};
    for (int s = 0; s < 27; ++s) {
        const int span[3] = {s % 3, (s / 3) % 3, s / 9};
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = span[a] == 1 ? -1 : 0;
            hi[a] = span[a] == 2 ? 1 : 0;
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) m[std::size_t(s)] |= 1u << (13 + x + 3 * y + 9 * z);
    }
    return m;
}
constexpr std::array<std::uint32_t, 27> kNeedViews = needViews();

// View i of a block: the leaf at (dx, dy, dz) * 8 from its centre, i = 13 + dx + 3 dy + 9 dz.
constexpr std::array<std::array<std::int8_t, 3>, 27> viewOffsets()
{
    std::array<std::array<std::int8_t, 3>, 27> o{};
    for (int i = 0; i < 27; ++i)
        o[std::size_t(i)] = {std::int8_t(8 * (i % 3 - 1)), std::int8_t(8 * ((i / 3) % 3 - 1)),
                             std::int8_t(8 * (i / 9 - 1))};
    return o;
}
constexpr std::array<std::array<std::int8_t, 3>, 27> kViewOffset = viewOffsets();

std::uint64_t nextId()
{
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
}

}  // namespace

TreeSamples::TreeSamples(openvdb::FloatGrid::ConstPtr grid, SampleStorage storage)
    : grid_(std::move(grid)), id_(nextId())
{
    if (!grid_) grid_ = openvdb::FloatGrid::create();
    const openvdb::CoordBBox box = grid_->evalActiveVoxelBoundingBox();
    if (box.empty()) return;
    origin_ = {box.min().x(), box.min().y(), box.min().z()};
    dims_ = {box.dim().x(), box.dim().y(), box.dim().z()};
    if (storage == SampleStorage::DenseCopy) copyDense();
}

TreeSamples::TreeSamples(openvdb::FloatGrid::ConstPtr grid, const openvdb::CoordBBox& box,
                         SampleStorage storage)
    : grid_(std::move(grid)), id_(nextId())
{
    if (!grid_) grid_ = openvdb::FloatGrid::create();
    if (box.empty()) return;
    origin_ = {box.min().x(), box.min().y(), box.min().z()};
    dims_ = {box.dim().x(), box.dim().y(), box.dim().z()};
    if (storage == SampleStorage::DenseCopy) copyDense();
}

void TreeSamples::copyDense()
{
    const openvdb::CoordBBox box(
        openvdb::Coord(origin_[0], origin_[1], origin_[2]),
        openvdb::Coord(origin_[0] + dims_[0] - 1, origin_[1] + dims_[1] - 1, origin_[2] + dims_[2] - 1));
    // The yardstick is for volumes whose box fits in memory; past 2^31 voxels
    // (8 GiB of floats) only the tree path renders.
    constexpr std::uint64_t kLimit = std::uint64_t(1) << 31;
    if (box.volume() > kLimit)
        throw Error("a dense copy of the samples needs " + std::to_string(box.volume()) +
                    " voxels, more than 2^31: only the tree path reads a volume this large");
    dense_.resize(std::size_t(box.volume()));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, dense_.data());
    openvdb::tools::copyToDense(*grid_, dense);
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

namespace {

// The cell a trilinear lookup at p reads, and the fractions within it, per
// axis: p clamped to the domain (a non-finite coordinate to its low end),
// floored, and the domain's last layer given to the cell below it. The one
// rule for trilinear() and trilinearCell().
struct TrilinearCell {
    std::array<int, 3> i;
    std::array<double, 3> f;
};

TrilinearCell trilinearCellOf(const TreeSamples& s, double x, double y, double z)
{
    const auto& origin = s.origin();
    const auto& dims = s.dims();
    const double p[3] = {x, y, z};
    TrilinearCell c;
    for (int a = 0; a < 3; ++a) {
        const double lo = origin[a], hi = origin[a] + dims[a] - 1;
        const double q = std::isfinite(p[a]) ? std::clamp(p[a], lo, hi) : lo;
        int i = int(std::floor(q));
        if (i >= origin[a] + dims[a] - 1) i = std::max(origin[a], origin[a] + dims[a] - 2);
        c.i[std::size_t(a)] = i;
        c.f[std::size_t(a)] = dims[a] > 1 ? q - i : 0.0;
    }
    return c;
}

}  // namespace

std::array<int, 3> TreeSamples::trilinearCell(double x, double y, double z) const
{
    if (empty()) return origin_;
    return trilinearCellOf(*this, x, y, z).i;
}

SampleReader::SampleReader(const TreeSamples& samples)
    : samples_(&samples), acc_(samples.grid().tree()),
      entries_(std::make_unique<std::array<Entry, kEntries>>()), cache_(*entries_), last_(&cache_[0])
{
    if (!samples.dense_.empty()) {
        dense_ = samples.dense_.data();
        dimY_ = std::size_t(samples.dims()[1]);
        strideY_ = std::size_t(samples.dims()[0]);
        strideZ_ = strideY_ * dimY_;
    }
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
    const std::array<std::int8_t, 3>& d = kViewOffset[i];
    const LeafView& v = leaf(b.x + d[0], b.y + d[1], b.z + d[2]);
    if (v.mask) {
        b.v[i] = v;
    } else {
        std::fill_n(b.tile[i], 4, *v.p);
        b.v[i] = LeafView{b.tile[i], 0u};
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
    if (dense_ && n.border == 0) return denseNeighbourhood(c, n);
    if (n.border != 0) {
        for (int k = -1; k <= 2; ++k)
            for (int j = -1; j <= 2; ++j)
                for (int i = -1; i <= 2; ++i) {
                    const int x = c[0] + i, y = c[1] + j, z = c[2] + k;
                    n.at(i, j, k) = s.contains(x, y, z) ? value(x, y, z) : 0.f;
                }
        return n;
    }
    // Per axis the four voxels c-1 .. c+2 lie in the cube's leaf or reach
    // into the one below or above it (kNear: which, -1..1, and where there).
    const int lx = c[0] & 7, ly = c[1] & 7, lz = c[2] & 7;
    const NearVoxels& nx = kNear[lx];
    const NearVoxels& ny = kNear[ly];
    const NearVoxels& nz = kNear[lz];
    Block& blk = block(near_, c[0] - lx, c[1] - ly, c[2] - lz);
    // The two to eight leaves reached, fetched where the block lacks them.
    const std::uint32_t need = kNeedViews[std::size_t(nx.span + 3 * ny.span + 9 * nz.span)];
    for (std::uint32_t missing = need & ~blk.have; missing; missing &= missing - 1)
        fetch(blk, std::countr_zero(missing));
    const LeafView* views = blk.v + 13;
    // Column (i, j) runs along z: in one leaf (lz = 1..5), or split where the
    // next leaf begins, the first nz.lower voxels below it. A tile's view has
    // mask 0 and four copies of its value, so a run reads it as it reads a leaf.
    const auto columns = [&]<int lower>() {
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const int xy = nx.leaf[i] + 3 * ny.leaf[j];
                const std::uint32_t o = std::uint32_t(nx.local[i]) << 6 | std::uint32_t(ny.local[j]) << 3;
                const LeafView& a = views[xy + 9 * nz.leaf[0]];
                const float* p = a.p + ((o | std::uint32_t(nz.local[0])) & a.mask);
                for (int k = 0; k < lower; ++k) n.v[k][j][i] = p[k];
                if constexpr (lower < 4) {
                    const LeafView& b = views[xy + 9 * nz.leaf[3]];
                    const float* q = b.p + (o & b.mask);
                    for (int k = lower; k < 4; ++k) n.v[k][j][i] = q[k - lower];
                }
            }
    };
    switch (nz.lower) {
    case 1:
        columns.template operator()<1>();
        break;
    case 2:
        columns.template operator()<2>();
        break;
    case 3:
        columns.template operator()<3>();
        break;
    default:
        columns.template operator()<4>();
        break;
    }
    return n;
}

CubeNeighbourhood SampleReader::denseNeighbourhood(const std::array<int, 3>& c, CubeNeighbourhood n) const
{
    // Inside the domain: sixteen rows of four, no bounds tests.
    const float* p = dense_ + denseOffset(c[0] - 1, c[1] - 1, c[2] - 1);
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
            std::copy_n(p + std::size_t(k) * strideZ_ + std::size_t(j) * strideY_, 4, n.v[k][j]);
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
    const TrilinearCell cell = trilinearCellOf(s, x, y, z);
    const std::array<int, 3>& i0 = cell.i;
    const std::array<double, 3>& f = cell.f;
    // Corner b of the cell at i0, clamped to the domain. With every axis
    // longer than one voxel i0 + 1 lies in the domain: the corners of cube
    // i0, read through a block of leaf views.
    CubeCorners k;
    if (dims[0] > 1 && dims[1] > 1 && dims[2] > 1) {
        k = dense_ ? denseCorners({i0[0], i0[1], i0[2]}) : cornersVia(trilinear_, {i0[0], i0[1], i0[2]});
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
