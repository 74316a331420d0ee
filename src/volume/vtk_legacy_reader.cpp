#include "volume/vtk_legacy_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"
#include "volume/header_text.h"
#include "volume/voxel_type.h"

#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace isocut {

namespace fs = std::filesystem;

namespace {

VoxelType legacyType(const std::string& name, const std::string& where)
{
    static const std::map<std::string, VoxelType> types{
        {"unsigned_char", VoxelType::U8},   {"char", VoxelType::I8},
        {"unsigned_short", VoxelType::U16}, {"short", VoxelType::I16},
        {"unsigned_int", VoxelType::U32},   {"int", VoxelType::I32},
        {"float", VoxelType::F32},          {"double", VoxelType::F64}};
    const auto it = types.find(lowerText(name));
    if (it == types.end())
        throw Error(
            where + ": scalar type '" + name +
            "' is not read (unsigned_char, char, unsigned_short, short, unsigned_int, int, float, double)");
    return it->second;
}

// Lines of the header, one at a time, remembering the line number.
struct Lines {
    const Bytes& b;
    const std::string& file;
    std::size_t pos = 0;
    int number = 0;

    bool next(std::string& out)
    {
        if (pos >= b.size()) return false;
        std::size_t e = pos;
        while (e < b.size() && b[e] != '\n') ++e;
        out.assign(reinterpret_cast<const char*>(b.data()) + pos, e - pos);
        if (!out.empty() && out.back() == '\r') out.pop_back();
        pos = e < b.size() ? e + 1 : e;
        ++number;
        return true;
    }
    // The next line that is not blank, or fail naming what was expected.
    std::string expect(const std::string& what)
    {
        std::string l;
        while (next(l))
            if (!trimText(l).empty()) return trimText(l);
        throw Error(file + ": the file ends before " + what);
    }
    std::string at() const { return file + ":" + std::to_string(number); }
};

}  // namespace

DenseVolume readVtkLegacy(const fs::path& path, std::optional<float> replaceNonFinite)
{
    const std::string file = path.string();
    const Bytes bytes = readFileBytes(path);
    Lines in{bytes, file};
    std::string l;
    if (!in.next(l) || lowerText(l).rfind("# vtk datafile version", 0) != 0)
        throw Error(file + ": no '# vtk DataFile Version' line (not a legacy VTK file)");
    if (!in.next(l)) throw Error(file + ": the file ends before its title line");
    const std::string mode = lowerText(in.expect("ASCII or BINARY"));
    if (mode != "ascii" && mode != "binary")
        throw Error(in.at() + ": expected ASCII or BINARY, found '" + mode.substr(0, 40) + "'");
    const bool binary = mode == "binary";
    {
        const std::vector<std::string> w = splitWords(in.expect("DATASET"));
        if (w.size() != 2 || lowerText(w[0]) != "dataset")
            throw Error(in.at() + ": expected 'DATASET STRUCTURED_POINTS'");
        if (lowerText(w[1]) != "structured_points")
            throw Error(in.at() + ": dataset " + w[1] + "; only STRUCTURED_POINTS is read");
    }
    DenseVolume v;
    std::array<long long, 3> dims{0, 0, 0};
    bool haveDims = false;
    long long points = -1;
    while (true) {
        const std::string line = in.expect("POINT_DATA");
        const std::vector<std::string> w = splitWords(line);
        const std::string key = lowerText(w[0]);
        const std::string rest = trimText(line.substr(w[0].size()));
        const std::string where = in.at() + ": " + w[0];
        if (key == "dimensions") {
            const auto d = integersText(rest, 3, where);
            for (int a = 0; a < 3; ++a) {
                if (d[a] < 1)
                    throw Error(where + ": size " + std::to_string(d[a]) + " of axis " + "xyz"[a] +
                                "; every size must be at least 1");
                dims[a] = d[a];
            }
            haveDims = true;
        } else if (key == "spacing" || key == "aspect_ratio") {
            const auto s = realsText(rest, 3, where);
            for (int a = 0; a < 3; ++a) v.spacing[a] = s[a];
        } else if (key == "origin") {
            const auto o = realsText(rest, 3, where);
            for (int a = 0; a < 3; ++a) v.origin[a] = o[a];
        } else if (key == "point_data") {
            points = integersText(rest, 1, where)[0];
            break;
        } else if (key == "cell_data") {
            throw Error(where + ": cell data only; isocut reads point data");
        } else {
            throw Error(where + ": unexpected keyword in the STRUCTURED_POINTS header");
        }
    }
    if (!haveDims) throw Error(in.at() + ": no DIMENSIONS line before POINT_DATA");
    checkGeometry(v.spacing, v.origin, file);
    const std::string scalars = in.expect("SCALARS");
    const std::vector<std::string> sw = splitWords(scalars);
    const std::string swhere = in.at() + ": SCALARS";
    if (lowerText(sw[0]) != "scalars")
        throw Error(in.at() + ": expected 'SCALARS name type' after POINT_DATA, found '" + sw[0] +
                    "' (only scalar point data is read)");
    if (sw.size() < 3 || sw.size() > 4) throw Error(swhere + ": expected 'SCALARS name type [components]'");
    const VoxelType type = legacyType(sw[2], swhere);
    if (sw.size() == 4 && parseIntegerText(sw[3], swhere) != 1)
        throw Error(swhere + ": " + sw[3] + " components; only one is read");
    const std::size_t count = checkedVoxelCount(dims, bytesPerVoxel(type), file);
    if (points < 0 || std::size_t(points) != count)
        throw Error(file + ": POINT_DATA " + std::to_string(points) + " disagrees with DIMENSIONS (" +
                    std::to_string(count) + " points)");
    // LOOKUP_TABLE is optional: peek at the next line.
    {
        const std::size_t save = in.pos;
        const int saveNumber = in.number;
        std::string peek;
        bool table = false;
        while (in.next(peek)) {
            if (trimText(peek).empty() && !binary) continue;
            table = lowerText(trimText(peek)).rfind("lookup_table", 0) == 0;
            break;
        }
        if (!table) {
            in.pos = save;
            in.number = saveNumber;
        }
    }
    v.dims = {int(dims[0]), int(dims[1]), int(dims[2])};
    v.values.resize(count);
    const std::size_t need = count * bytesPerVoxel(type);
    if (binary) {
        if (bytes.size() - in.pos < need)
            throw Error(file + ": binary data holds " + std::to_string(bytes.size() - in.pos) +
                        " bytes; the dims need " + std::to_string(need));
        decodeVoxels(bytes.data() + in.pos, count, type, ByteOrder::Big, v.values.data());
    } else {
        const std::string body(reinterpret_cast<const char*>(bytes.data()) + in.pos, bytes.size() - in.pos);
        const char* p = body.c_str();
        for (std::size_t i = 0; i < count; ++i) {
            char* end = nullptr;
            const double d = std::strtod(p, &end);
            if (end == p)
                throw Error(file + ": ascii value " + std::to_string(i + 1) + " of " + std::to_string(count) +
                            " is missing or not a number");
            v.values[i] = float(d);
            p = end;
        }
    }
    v.source = file;
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
