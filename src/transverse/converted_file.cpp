#include "transverse/converted_file.h"

#include "util/atomic_file.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/value_stats.h"
#include "volume/vdb_reader.h"

#include <algorithm>

namespace isocut {

std::vector<float> ConvertedVolume::thresholds() const
{
    std::vector<float> t;
    for (const auto& m : masks) t.push_back(m->metaValue<float>("threshold"));
    return t;
}

std::string maskGridName(std::size_t i)
{
    return i == 0 ? "transverse" : "transverse_" + std::to_string(i);
}

void writeConverted(const std::filesystem::path& path, ConvertedVolume& volume, const std::string& source,
                    const std::string& version)
{
    initOpenVDB();
    if (!volume.density) throw Error("nothing to write to '" + path.string() + "': no density grid");
    const ValueStats stats = valueStats(*volume.density, 1);
    openvdb::GridPtrVec grids;
    auto stamp = [&](openvdb::GridBase& g) {
        g.insertMeta("isocut_version", openvdb::StringMetadata(version));
        g.insertMeta("source", openvdb::StringMetadata(source));
        g.insertMeta("spacing", openvdb::Vec3DMetadata(volume.density->voxelSize()));
        g.insertMeta("value_min", openvdb::FloatMetadata(stats.min));
        g.insertMeta("value_max", openvdb::FloatMetadata(stats.max));
    };
    volume.density->setName("density");
    stamp(*volume.density);
    grids.push_back(volume.density);
    for (std::size_t i = 0; i < volume.masks.size(); ++i) {
        volume.masks[i]->setName(maskGridName(i));
        stamp(*volume.masks[i]);
        grids.push_back(volume.masks[i]);
    }
    writeAtomically(path, [&](const std::filesystem::path& tmp) {
        try {
            openvdb::io::File file(tmp.string());
            file.write(grids);
            file.close();
        } catch (const openvdb::Exception& e) {
            throw Error("cannot write '" + path.string() + "': " + e.what());
        }
    });
}

ConvertedVolume readConverted(const std::filesystem::path& path, const std::string& gridName,
                              std::optional<float> replaceNonFinite)
{
    initOpenVDB();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error("'" + path.string() + "': no such file");
    ConvertedVolume out;
    // The density as every reader takes it ("density", else the first float
    // grid), so a converted file and any other .vdb open alike.
    out.density = readVdb(path, gridName, replaceNonFinite);
    // Masks were classified from the file's "density" grid; another grid has none.
    if (out.density->getMetadata<openvdb::StringMetadata>("isocut_source_grid")) return out;
    try {
        openvdb::io::File file(path.string());
        file.open(false);
        std::vector<std::pair<std::size_t, openvdb::MaskGrid::Ptr>> masks;
        for (auto name = file.beginName(); name != file.endName(); ++name) {
            if (name.gridName().rfind("transverse", 0) != 0) continue;
            auto m = openvdb::gridPtrCast<openvdb::MaskGrid>(file.readGrid(name.gridName()));
            if (!m) continue;
            const std::string n = name.gridName();
            const std::size_t idx = n == "transverse" ? 0 : std::stoul(n.substr(11));
            masks.emplace_back(idx, m);
        }
        file.close();
        std::sort(masks.begin(), masks.end(), [](auto& a, auto& b) { return a.first < b.first; });
        for (auto& [i, m] : masks) out.masks.push_back(m);
    } catch (const openvdb::Exception& e) {
        throw Error("'" + path.string() + "': not a readable OpenVDB file (" + e.what() + ")");
    } catch (const std::logic_error&) {
        throw Error("'" + path.string() + "': malformed transverse grid name");
    }
    return out;
}

ConvertedHeader readConvertedHeader(const std::filesystem::path& path, const std::string& gridName)
{
    initOpenVDB();
    ConvertedHeader out;
    try {
        openvdb::io::File file(path.string());
        file.open(false);
        if (!file.hasGrid("density") || (!gridName.empty() && gridName != "density")) return out;
        const openvdb::GridBase::Ptr density = file.readGridMetadata("density");
        const auto inside = density->getMetadata<openvdb::StringMetadata>("isocut_inside");
        out.insideBelow = inside && inside->value() == "below";
        std::vector<std::pair<std::size_t, float>> masks;
        for (auto name = file.beginName(); name != file.endName(); ++name) {
            const std::string n = name.gridName();
            if (n.rfind("transverse", 0) != 0) continue;
            const openvdb::GridBase::Ptr m = file.readGridMetadata(n);
            const auto T = m->getMetadata<openvdb::FloatMetadata>("threshold");
            if (!m->isType<openvdb::MaskGrid>() || !T) continue;
            masks.emplace_back(n == "transverse" ? 0 : std::stoul(n.substr(11)), T->value());
        }
        file.close();
        std::sort(masks.begin(), masks.end());
        for (const auto& [i, T] : masks) out.thresholds.push_back(T);
    } catch (const openvdb::Exception& e) {
        throw Error("'" + path.string() + "': not a readable OpenVDB file (" + e.what() + ")");
    } catch (const std::logic_error&) {
        throw Error("'" + path.string() + "': malformed transverse grid name");
    }
    return out;
}

}  // namespace isocut
