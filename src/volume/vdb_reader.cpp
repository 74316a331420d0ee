#include "volume/vdb_reader.h"

#include "util/error.h"
#include "util/memory_reserve.h"
#include "volume/density_grid.h"
#include "volume/tile_keeping_clip.h"
#include "volume/vdb_box_read.h"

#include <openvdb/io/GridDescriptor.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

namespace isocut {

namespace fs = std::filesystem;

namespace {

bool isScalarFloating(const std::string& type)
{
    return type == openvdb::FloatGrid::gridType() || type == openvdb::DoubleGrid::gridType();
}

std::string describe(const std::vector<VdbGridInfo>& grids)
{
    if (grids.empty()) return "the file holds no grids";
    std::string s = "the file holds: ";
    for (std::size_t n = 0; n < grids.size(); ++n) {
        if (n) s += ", ";
        s += "'" + grids[n].name + "' (" + grids[n].type + ")";
    }
    return s;
}

void requireFile(const fs::path& path)
{
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path.string() + ": no such file");
    if (!fs::is_regular_file(path, ec)) throw Error(path.string() + ": not a regular file");
}

// Every OpenVDB call on a file goes through here, so that its exceptions reach
// the user as isocut::Error naming the file.
template <typename F> auto guarded(const fs::path& path, F&& f)
{
    try {
        return f();
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;  // the file may be fine: the process is out of memory (util/failure.h says so)
    } catch (const openvdb::Exception& e) {
        throw Error(path.string() + ": not a readable VDB file: " + e.what());
    } catch (const std::exception& e) {
        throw Error(path.string() + ": not a readable VDB file: " + e.what());
    }
}

std::vector<VdbGridInfo> gridsOf(openvdb::io::File& file)
{
    std::vector<VdbGridInfo> out;
    const openvdb::GridPtrVecPtr metas = file.readAllGridMetadata();
    for (const openvdb::GridBase::Ptr& g : *metas) {
        const auto bytes = g->getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_MEM_BYTES);
        out.push_back({g->getName(), g->type(), bytes ? bytes->value() : -1});
    }
    return out;
}

// A truncated file makes OpenVDB read garbage block sizes and try to allocate
// them (bad_alloc at best). The grid table at the front says where each grid
// ends, so check that against the file size before reading any grid.
void checkGridExtents(const fs::path& path)
{
    std::ifstream is(path, std::ios::binary);
    std::int64_t magic = 0;
    std::uint32_t fileVersion = 0, major = 0, minor = 0;
    char hasOffsets = 0;
    is.read(reinterpret_cast<char*>(&magic), sizeof magic);
    is.read(reinterpret_cast<char*>(&fileVersion), sizeof fileVersion);
    is.read(reinterpret_cast<char*>(&major), sizeof major);
    is.read(reinterpret_cast<char*>(&minor), sizeof minor);
    is.read(&hasOffsets, 1);
    // Older layouts (compression flag, binary UUID) are left to OpenVDB itself.
    if (!is || fileVersion < 222 || !hasOffsets) return;
    char uuid[36];
    is.read(uuid, sizeof uuid);
    openvdb::io::setVersion(is, openvdb::VersionId(major, minor), fileVersion);
    openvdb::MetaMap fileMeta;
    fileMeta.readMeta(is);
    std::int32_t count = 0;
    is.read(reinterpret_cast<char*>(&count), sizeof count);
    if (!is) throw Error(path.string() + ": truncated VDB header");
    const std::uint64_t size = fs::file_size(path);
    for (std::int32_t n = 0; n < count; ++n) {
        openvdb::io::GridDescriptor gd;
        gd.read(is);
        if (!is) throw Error(path.string() + ": truncated VDB grid table");
        if (gd.getEndPos() < 0 || std::uint64_t(gd.getEndPos()) > size)
            throw Error(path.string() + ": truncated: grid '" + gd.gridName() + "' ends at byte " +
                        std::to_string(gd.getEndPos()) + " but the file holds " + std::to_string(size) +
                        " bytes");
        gd.seekToEnd(is);
    }
}

}  // namespace

std::vector<VdbGridInfo> listVdbGrids(const fs::path& path)
{
    requireFile(path);
    initOpenVDB();
    return guarded(path, [&] {
        openvdb::io::File file(path.string());
        file.open(false);
        std::vector<VdbGridInfo> grids = gridsOf(file);
        file.close();
        return grids;
    });
}

namespace {

// The grid readVdb reads: gridName, or "density", or the first float or double grid.
const VdbGridInfo& pickGrid(const fs::path& path, const std::vector<VdbGridInfo>& grids,
                            const std::string& gridName)
{
    const VdbGridInfo* pick = nullptr;
    if (!gridName.empty()) {
        for (const VdbGridInfo& g : grids)
            if (g.name == gridName) pick = &g;
        if (!pick) throw Error(path.string() + ": no grid named '" + gridName + "'; " + describe(grids));
    } else {
        for (const VdbGridInfo& g : grids)
            if (g.name == "density" && isScalarFloating(g.type)) pick = &g;
        for (const VdbGridInfo& g : grids)
            if (!pick && isScalarFloating(g.type)) pick = &g;
        if (!pick) throw Error(path.string() + ": no float or double grid; " + describe(grids));
    }
    if (!isScalarFloating(pick->type))
        throw Error(path.string() + ": grid '" + pick->name + "' is a " + pick->type +
                    " grid; only float and double grids are volumes");
    return *pick;
}

}  // namespace

std::optional<openvdb::CoordBBox> vdbActiveBox(const fs::path& path, const std::string& gridName)
{
    requireFile(path);
    initOpenVDB();
    return guarded(path, [&]() -> std::optional<openvdb::CoordBBox> {
        openvdb::io::File file(path.string());
        file.open(false);
        const std::vector<VdbGridInfo> grids = gridsOf(file);
        const openvdb::GridBase::Ptr meta = file.readGridMetadata(pickGrid(path, grids, gridName).name);
        file.close();
        const auto lo = meta->getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MIN);
        const auto hi = meta->getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MAX);
        if (!lo || !hi) return std::nullopt;
        const openvdb::CoordBBox box(openvdb::Coord(lo->value()), openvdb::Coord(hi->value()));
        if (box.empty()) return openvdb::CoordBBox();
        return box;
    });
}

openvdb::FloatGrid::Ptr readVdb(const fs::path& path, const std::string& gridName,
                                std::optional<float> replaceNonFinite, const openvdb::CoordBBox* clip)
{
    requireFile(path);
    initOpenVDB();
    openvdb::GridBase::Ptr base = guarded(path, [&] {
        // With a clip only the nodes of the box are built (volume/
        // vdb_box_read.h), so a brick costs its own part of the tree, not the
        // grid's topology. Layouts that reader leaves to OpenVDB are opened
        // for delayed loading and clipped before any leaf's values are read.
        openvdb::io::File file(path.string());
        file.open(false);
        const std::vector<VdbGridInfo> grids = gridsOf(file);
        const VdbGridInfo* pick = &pickGrid(path, grids, gridName);
        checkGridExtents(path);
        openvdb::GridBase::Ptr g;
        // Leaf buffers are decompressed by c-blosc, which crashes where an
        // allocation fails (util/memory_reserve.h): refuse first when they
        // cannot fit.
        const std::size_t valueBytes = pick->type == openvdb::DoubleGrid::gridType() ? 8 : 4;
        const auto requireLeaves = [&](std::size_t leaves) {
            requireAddressSpace(leaves * (512 * valueBytes + 128),
                                path.string() + " (its leaves in this brick)");
        };
        if (clip) {
            file.close();
            // ISOCUT_VDB_CLIP=openvdb: OpenVDB's own clip on read, for
            // isocut-bench rank-memory to measure beside the box read.
            const char* how = std::getenv("ISOCUT_VDB_CLIP");
            const bool openvdbClip = how && std::string_view(how) == "openvdb";
            if (!openvdbClip) g = readVdbBox(path, pick->name, *clip, requireLeaves);
            if (!g) {
                openvdb::io::File delayed(path.string());
                delayed.open(true);
                g = delayed.readGrid(pick->name);
                // The box read's clip, but where measured against OpenVDB's own.
                if (openvdbClip)
                    g->clip(*clip);
                else
                    clipKeepingTiles(*g, *clip);
                requireLeaves(g->baseTree().leafCount());
                g->readNonresidentBuffers();  // the kept leaves, now, while the file is open
            }
            return g;
        }
        if (pick->memBytes >= 0)
            requireAddressSpace(std::size_t(pick->memBytes), path.string() + " (grid '" + pick->name + "')");
        g = file.readGrid(pick->name);
        file.close();
        return g;
    });

    openvdb::FloatGrid::Ptr grid;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) {
        grid = f;
    } else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base)) {
        // Tree's converting copy keeps topology, tiles and active states.
        auto tree = std::make_shared<openvdb::FloatTree>(d->tree());
        grid = openvdb::FloatGrid::create(tree);
        static_cast<openvdb::MetaMap&>(*grid) = static_cast<const openvdb::MetaMap&>(*d);
        grid->setTransform(d->transform().copy());
    } else {
        throw Error(path.string() + ": grid '" + base->getName() + "' is a " + base->type() + " grid");
    }
    const std::string original = grid->getName();
    grid->setName("density");
    if (!original.empty() && original != "density")
        grid->insertMeta("isocut_source_grid", openvdb::StringMetadata(original));
    handleNonFinite(*grid, replaceNonFinite, path.string() + " grid '" + original + "'");
    return grid;
}

void handleNonFinite(openvdb::FloatGrid& grid, std::optional<float> replacement, const std::string& what)
{
    // Leaf voxels (active or not) in parallel, one pass; then the tiles of
    // every level, which are few. "First" is the first in the tree's leaf
    // order (ascending offset within a leaf), else the first tile.
    using LeafT = openvdb::FloatTree::LeafNodeType;
    openvdb::tree::LeafManager<openvdb::FloatTree> leaves(grid.tree());
    struct Found {
        std::uint64_t count = 0;
        std::size_t leaf = std::numeric_limits<std::size_t>::max();
        openvdb::Index offset = 0;
    };
    const auto join = [](Found a, const Found& b) {
        a.count += b.count;
        if (b.leaf < a.leaf) {
            a.leaf = b.leaf;
            a.offset = b.offset;
        }
        return a;
    };
    const Found inLeaves = tbb::parallel_reduce(
        leaves.leafRange(), Found{},
        [&](const openvdb::tree::LeafManager<openvdb::FloatTree>::LeafRange& range, Found f) {
            for (auto it = range.begin(); it; ++it) {
                const float* v = it->buffer().data();
                for (openvdb::Index i = 0; i < LeafT::SIZE; ++i) {
                    if (std::isfinite(v[i])) continue;
                    if (it.pos() < f.leaf) {
                        f.leaf = it.pos();
                        f.offset = i;
                    }
                    ++f.count;
                }
            }
            return f;
        },
        join);
    std::uint64_t count = inLeaves.count;
    openvdb::Coord first;
    if (inLeaves.count) first = leaves.leaf(inLeaves.leaf).offsetToGlobalCoord(inLeaves.offset);
    auto tiles = grid.tree().cbeginValueAll();
    tiles.setMaxDepth(tiles.getLeafDepth() - 1);
    for (; tiles; ++tiles) {
        if (std::isfinite(*tiles)) continue;
        if (count == 0) first = tiles.getCoord();
        count += tiles.getVoxelCount();
    }
    const bool badBackground = !std::isfinite(grid.background());
    if (count == 0 && !badBackground) return;
    if (!replacement) {
        std::ostringstream os;
        os << what << ": ";
        if (count) {
            os << count << " NaN/Inf voxel" << (count > 1 ? "s" : "") << ", the first at (" << first.x()
               << "," << first.y() << "," << first.z() << ")";
            if (badBackground) os << ", and a NaN/Inf background";
        } else {
            os << "the background value is NaN/Inf";
        }
        os << "; pass --replace-nonfinite VALUE to replace them";
        throw Error(os.str());
    }
    const float r = *replacement;
    leaves.foreach ([r](LeafT& leaf, std::size_t) {
        float* v = leaf.buffer().data();
        for (openvdb::Index i = 0; i < LeafT::SIZE; ++i)
            if (!std::isfinite(v[i])) v[i] = r;
    });
    auto set = grid.tree().beginValueAll();
    set.setMaxDepth(set.getLeafDepth() - 1);
    for (; set; ++set)
        if (!std::isfinite(*set)) set.setValue(r);
    if (badBackground) grid.tree().root().setBackground(r, false);
}

}  // namespace isocut
