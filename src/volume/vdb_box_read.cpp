#include "volume/vdb_box_read.h"

#include "util/error.h"
#include "volume/tile_keeping_clip.h"

#include <openvdb/io/Archive.h>
#include <openvdb/io/Compression.h>
#include <openvdb/io/GridDescriptor.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <streambuf>
#include <vector>

namespace isocut {

namespace {

namespace vio = openvdb::io;

// A tree that reads only the nodes of a box. OpenVDB's Archive calls the
// tree's readTopology and readBuffers (virtual in TreeBase), so this tree is
// read through the library's own grid read; the reading grid is handed over
// to a plain TreeT afterwards (takeInto).
template <class TreeT> class BoxReadTree final : public TreeT {
  public:
    using ValueT = typename TreeT::ValueType;
    using RootT = typename TreeT::RootNodeType;
    using UpperT = typename RootT::ChildNodeType;   // 4096^3
    using LowerT = typename UpperT::ChildNodeType;  // 128^3: kept or dropped whole
    using LeafT = typename LowerT::ChildNodeType;

    BoxReadTree(const openvdb::CoordBBox& box, const BeforeLeafValues& before) : box_(box), before_(before) {}

    void readTopology(std::istream& is, bool fromHalf) override
    {
        this->clearAllAccessors();
        openvdb::TreeBase::readTopology(is, fromHalf);  // the buffer count
        RootT& root = this->root();
        ValueT background;
        is.read(reinterpret_cast<char*>(&background), sizeof background);
        root.setBackground(background, false);
        // Every node reader and the clip read the background through the
        // stream; it must outlive the buffers' pass, as the root's own does.
        vio::setGridBackgroundValuePtr(is, &root.background());

        openvdb::Index tiles = 0, children = 0;
        is.read(reinterpret_cast<char*>(&tiles), sizeof tiles);
        is.read(reinterpret_cast<char*>(&children), sizeof children);
        for (openvdb::Index n = 0; n < tiles; ++n) {
            openvdb::Int32 xyz[3];
            ValueT value;
            bool active = false;
            is.read(reinterpret_cast<char*>(xyz), sizeof xyz);
            is.read(reinterpret_cast<char*>(&value), sizeof value);
            is.read(reinterpret_cast<char*>(&active), sizeof active);
            if (!is) throw openvdb::IoError("the tree's root tiles end early");
            root.addTile(openvdb::Coord(xyz), value, active);  // the clip at the end trims them
        }
        for (openvdb::Index n = 0; n < children; ++n) {
            openvdb::Int32 xyz[3];
            is.read(reinterpret_cast<char*>(xyz), sizeof xyz);
            std::unique_ptr<UpperT> upper = readUpper(is, openvdb::Coord(xyz), background, fromHalf);
            if (upper) root.addChild(upper.release());
            if (!is) throw openvdb::IoError("the tree's topology ends early");
        }
    }

    void readBuffers(std::istream& is, bool fromHalf) override
    {
        this->clearAllAccessors();
        if (before_) before_(keptLeaves_);
        const vio::StreamMetadata::Ptr meta = vio::getStreamMetadataPtr(is);
        typename LeafT::NodeMaskType mask;
        for (const Run& run : runs_) {
            if (run.lower) {
                run.lower->readBuffers(is, box_, fromHalf);  // reads, skips and clips its leaves
                continue;
            }
            // A dropped node's leaves, as a leaf outside the box skips itself
            // (LeafNode::readBuffers): its value mask precedes its values here
            // too, and the stream's leaf count must advance for the per-leaf
            // sizes of delayed-load metadata.
            for (std::uint64_t l = 0; l < run.skippedLeaves; ++l) {
                mask.load(is);
                vio::readCompressedValues<ValueT>(is, nullptr, LeafT::SIZE, mask, fromHalf);
                if (meta) meta->setLeaf(meta->leaf() + 1);
            }
        }
        if (!is) throw openvdb::IoError("the leaves' values end early");
        runs_.clear();
        clipKeepingTiles(static_cast<TreeT&>(*this), box_);
    }

    void readBuffers(std::istream&, const openvdb::CoordBBox&, bool) override
    {
        throw openvdb::NotImplementedError("BoxReadTree reads its own box");
    }

    // Moves the nodes and tiles into `out`, a tree of the same background.
    void takeInto(TreeT& out)
    {
        RootT& from = this->root();
        RootT& to = out.root();
        std::vector<openvdb::Coord> childOrigins;
        for (auto it = from.cbeginValueAll(); it; ++it) to.addTile(it.getCoord(), *it, it.isValueOn());
        for (auto it = from.cbeginChildOn(); it; ++it) childOrigins.push_back(it.getCoord());
        for (const openvdb::Coord& c : childOrigins)
            to.addChild(from.template stealNode<UpperT>(c, from.background(), false));
        this->clear();
    }

  private:
    // The buffers' pass in the file's order: a kept 128^3 node reads its
    // leaves, a run of dropped ones skips theirs.
    struct Run {
        LowerT* lower = nullptr;
        std::uint64_t skippedLeaves = 0;
    };

    void skip(std::uint64_t leaves)
    {
        if (leaves == 0) return;
        if (runs_.empty() || runs_.back().lower) runs_.push_back(Run{});
        runs_.back().skippedLeaves += leaves;
    }

    bool overlaps(const openvdb::Coord& origin, int dim) const
    {
        return box_.hasOverlap(openvdb::CoordBBox(origin, origin.offsetBy(dim - 1)));
    }

    // A 4096^3 node as InternalNode::readTopology reads it (the format of
    // file version 222 on: the masks, then every slot's value compressed,
    // then the children), keeping only the children that meet the box. A
    // node outside the box is still read, for its children's leaf counts,
    // and dropped (nullptr).
    std::unique_ptr<UpperT> readUpper(std::istream& is, const openvdb::Coord& origin,
                                      const ValueT& background, bool fromHalf)
    {
        auto upper = std::make_unique<UpperT>(openvdb::PartialCreate(), origin, background);
        typename UpperT::NodeMaskType childMask, valueMask;
        childMask.load(is);
        valueMask.load(is);
        std::vector<ValueT> values(UpperT::NUM_VALUES);
        vio::readCompressedValues(is, values.data(), UpperT::NUM_VALUES, valueMask, fromHalf);
        const bool keep = overlaps(origin, UpperT::DIM);
        if (keep)
            for (openvdb::Index i = 0; i < UpperT::NUM_VALUES; ++i)
                if (!childMask.isOn(i)) upper->addTile(i, values[i], valueMask.isOn(i));
        for (auto it = childMask.beginOn(); it; ++it) {
            const openvdb::Coord c = upper->offsetToGlobalCoord(it.pos());
            auto lower = std::make_unique<LowerT>(openvdb::PartialCreate(), c, background);
            lower->readTopology(is, fromHalf);
            if (keep && overlaps(c, LowerT::DIM)) {
                for (auto leaf = lower->cbeginChildOn(); leaf; ++leaf)
                    keptLeaves_ += box_.hasOverlap(leaf->getNodeBoundingBox());
                runs_.push_back(Run{lower.get(), 0});
                upper->addChild(lower.release());
            } else {
                // Outside the box: the clip would replace it by a background
                // tile, which it already is here.
                skip(lower->leafCount());
            }
        }
        if (!keep) return nullptr;
        return upper;
    }

    openvdb::CoordBBox box_;
    BeforeLeafValues before_;
    std::vector<Run> runs_;
    std::size_t keptLeaves_ = 0;
};

// A file's bytes through a buffer that seeks within itself. The leaves of
// dropped nodes are skipped by seeks of a few hundred bytes each, 100,000 of
// them in a large level set; a std::ifstream turns every seek into a system
// call and a refill (libstdc++'s filebuf does not seek within its buffer),
// which made each rank's open 20-40% slower than the delayed-loading read.
class FileReadBuffer final : public std::streambuf {
  public:
    explicit FileReadBuffer(const std::filesystem::path& path)
        : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)), bytes_(std::size_t(1) << 20)
    {
        setg(bytes_.data(), bytes_.data(), bytes_.data());
    }
    ~FileReadBuffer() override
    {
        if (fd_ >= 0) ::close(fd_);
    }
    FileReadBuffer(const FileReadBuffer&) = delete;
    FileReadBuffer& operator=(const FileReadBuffer&) = delete;
    bool isOpen() const { return fd_ >= 0; }

  protected:
    int_type underflow() override
    {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        base_ += egptr() - eback();
        const ssize_t n = ::pread(fd_, bytes_.data(), bytes_.size(), base_);
        if (n <= 0) {
            setg(bytes_.data(), bytes_.data(), bytes_.data());
            return traits_type::eof();
        }
        setg(bytes_.data(), bytes_.data(), bytes_.data() + n);
        return traits_type::to_int_type(*gptr());
    }

    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override
    {
        if (dir == std::ios_base::cur) return seekTo(base_ + (gptr() - eback()) + off);
        if (dir == std::ios_base::beg) return seekTo(off);
        const off_t end = ::lseek(fd_, 0, SEEK_END);
        return end < 0 ? pos_type(off_type(-1)) : seekTo(end + off);
    }

    pos_type seekpos(pos_type pos, std::ios_base::openmode) override { return seekTo(off_type(pos)); }

  private:
    pos_type seekTo(off_type target)
    {
        if (target < 0) return pos_type(off_type(-1));
        if (target >= base_ && target <= base_ + (egptr() - eback())) {
            setg(eback(), eback() + (target - base_), egptr());
        } else {
            base_ = target;  // the next underflow reads from here
            setg(bytes_.data(), bytes_.data(), bytes_.data());
        }
        return pos_type(target);
    }

    int fd_;
    std::vector<char> bytes_;
    off_type base_ = 0;  // the file offset of eback()
};

// The file through OpenVDB's Archive, as File::open and File::readGrid read
// it, with the stream isocut's own (no memory mapping: nothing is loaded late,
// and no page of the file counts in the process's memory).
class BoxArchive final : public vio::Archive {
  public:
    openvdb::GridBase::Ptr read(const std::filesystem::path& path, const std::string& gridName,
                                const openvdb::CoordBBox& box, const BeforeLeafValues& before)
    {
        FileReadBuffer bytes(path);
        if (!bytes.isOpen()) throw Error(path.string() + ": cannot open");
        std::istream is(&bytes);
        readHeader(is);
        if (fileVersion() < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION || !inputHasGridOffsets())
            return nullptr;
        auto streamMeta = std::make_shared<vio::StreamMetadata>();
        streamMeta->setSeekable(true);
        vio::setStreamMetadataPtr(is, streamMeta, /*transfer=*/false);
        setFormatVersion(is);
        setLibraryVersion(is);
        setDataCompression(is);
        openvdb::MetaMap fileMeta;
        fileMeta.readMeta(is);

        std::optional<vio::GridDescriptor> pick;
        const std::int32_t count = readGridCount(is);
        for (std::int32_t n = 0; n < count && is; ++n) {
            vio::GridDescriptor gd;
            gd.read(is);
            if (!pick && gd.gridName() == gridName) pick = gd;
            gd.seekToEnd(is);
        }
        if (!pick) throw Error(path.string() + ": no grid named '" + gridName + "'");
        if (pick->isInstance()) return nullptr;
        if (pick->gridType() == openvdb::FloatGrid::gridType())
            return readAs<openvdb::FloatTree>(is, *pick, box, before);
        if (pick->gridType() == openvdb::DoubleGrid::gridType())
            return readAs<openvdb::DoubleTree>(is, *pick, box, before);
        throw Error(path.string() + ": grid '" + gridName + "' is a " + pick->gridType() + " grid");
    }

  private:
    template <class TreeT>
    static openvdb::GridBase::Ptr readAs(std::istream& is, const vio::GridDescriptor& gd,
                                         const openvdb::CoordBBox& box, const BeforeLeafValues& before)
    {
        auto reading = std::make_shared<BoxReadTree<TreeT>>(box, before);
        auto grid = openvdb::Grid<TreeT>::create(reading);
        grid->setSaveFloatAsHalf(gd.saveFloatAsHalf());
        gd.seekToGrid(is);
        Archive::readGrid(grid, gd, is);
        auto plain = std::make_shared<TreeT>(reading->background());
        reading->takeInto(*plain);
        grid->setTree(plain);
        return grid;
    }
};

}  // namespace

openvdb::GridBase::Ptr readVdbBox(const std::filesystem::path& path, const std::string& gridName,
                                  const openvdb::CoordBBox& box, const BeforeLeafValues& beforeLeafValues)
{
    return BoxArchive().read(path, gridName, box, beforeLeafValues);
}

}  // namespace isocut
