#include "volume/vti_reader.h"

#include "util/error.h"
#include "volume/base64.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"
#include "volume/gzip.h"
#include "volume/header_text.h"
#include "volume/voxel_type.h"

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace isocut {

namespace fs = std::filesystem;

namespace {

// One start tag of the XML part: its name, attributes, and (for a DataArray)
// where its text content lies in the file.
struct Tag {
    std::string name;
    std::map<std::string, std::string> attrs;
    std::size_t contentBegin = 0, contentEnd = 0;  // [begin, end) of the text up to the next tag

    const std::string* get(const std::string& key) const
    {
        const auto it = attrs.find(key);
        return it == attrs.end() ? nullptr : &it->second;
    }
};

// The XML part of the file, as a flat list of start tags with the nesting that
// matters here: which tags lie inside <PointData>. The scan stops at
// <AppendedData>, whose content is binary; appendedStart is just after its '_'.
struct VtiXml {
    std::vector<Tag> tags;
    std::vector<bool> inPointData;
    bool haveAppended = false;
    Tag appended;
    std::size_t appendedStart = 0;
};

VtiXml scanXml(const Bytes& b, const std::string& file)
{
    VtiXml x;
    const char* s = reinterpret_cast<const char*>(b.data());
    const std::size_t n = b.size();
    std::size_t p = 0;
    int pointDataDepth = 0;
    auto fail = [&](const std::string& why) -> void {
        throw Error(file + ": XML at byte " + std::to_string(p) + ": " + why);
    };
    while (true) {
        while (p < n && s[p] != '<') ++p;
        if (p >= n) break;
        if (n - p >= 4 && std::memcmp(s + p, "<!--", 4) == 0) {
            const char* e = static_cast<const char*>(memmem(s + p, n - p, "-->", 3));
            if (!e) fail("a comment that never ends");
            p = std::size_t(e - s) + 3;
            continue;
        }
        if (n - p >= 2 && (s[p + 1] == '?' || s[p + 1] == '!')) {
            while (p < n && s[p] != '>') ++p;
            continue;
        }
        ++p;
        bool closing = false;
        if (p < n && s[p] == '/') {
            closing = true;
            ++p;
        }
        Tag t;
        while (p < n && (std::isalnum((unsigned char)s[p]) || s[p] == '_' || s[p] == ':')) t.name += s[p++];
        if (t.name.empty()) fail("a tag without a name");
        bool selfClosing = false;
        while (true) {
            while (p < n && std::isspace((unsigned char)s[p])) ++p;
            if (p >= n) fail("tag <" + t.name + "> never ends");
            if (s[p] == '>') {
                ++p;
                break;
            }
            if (s[p] == '/' && p + 1 < n && s[p + 1] == '>') {
                selfClosing = true;
                p += 2;
                break;
            }
            std::string key;
            while (p < n && !std::isspace((unsigned char)s[p]) && s[p] != '=' && s[p] != '>' && s[p] != '/')
                key += s[p++];
            while (p < n && std::isspace((unsigned char)s[p])) ++p;
            if (key.empty() || p >= n || s[p] != '=')
                fail("attribute '" + key + "' of <" + t.name + "> has no value");
            ++p;
            while (p < n && std::isspace((unsigned char)s[p])) ++p;
            if (p >= n || (s[p] != '"' && s[p] != '\'')) fail("attribute '" + key + "' is not quoted");
            const char q = s[p++];
            const std::size_t v0 = p;
            while (p < n && s[p] != q) ++p;
            if (p >= n) fail("attribute '" + key + "' never ends");
            t.attrs[key] = std::string(s + v0, p - v0);
            ++p;
        }
        if (closing) {
            if (t.name == "PointData") pointDataDepth = 0;
            continue;
        }
        if (t.name == "AppendedData") {
            std::size_t q = p;
            while (q < n && s[q] != '_') ++q;
            if (q >= n) fail("<AppendedData> has no '_' before its data");
            x.haveAppended = true;
            x.appended = t;
            x.appendedStart = q + 1;
            break;  // binary from here on
        }
        if (t.name == "PointData" && !selfClosing) pointDataDepth = 1;
        t.contentBegin = p;
        std::size_t e = p;
        while (e < n && s[e] != '<') ++e;
        t.contentEnd = e;
        x.inPointData.push_back(pointDataDepth > 0 && t.name != "PointData");
        x.tags.push_back(std::move(t));
    }
    return x;
}

VoxelType vtkType(const std::string& name, const std::string& where)
{
    static const std::map<std::string, VoxelType> types{
        {"Int8", VoxelType::I8},         {"UInt8", VoxelType::U8},        {"Int16", VoxelType::I16},
        {"UInt16", VoxelType::U16},      {"Int32", VoxelType::I32},       {"UInt32", VoxelType::U32},
        {"Float32", VoxelType::F32},     {"Float64", VoxelType::F64},     {"Char", VoxelType::I8},
        {"UnsignedChar", VoxelType::U8}, {"Short", VoxelType::I16},       {"UnsignedShort", VoxelType::U16},
        {"Int", VoxelType::I32},         {"UnsignedInt", VoxelType::U32}, {"Float", VoxelType::F32},
        {"Double", VoxelType::F64}};
    const auto it = types.find(name);
    if (it == types.end())
        throw Error(where + ": array type '" + name +
                    "' is not read (Int8, UInt8, Int16, UInt16, Int32, UInt32, "
                    "Float32, Float64)");
    return it->second;
}

const std::string& required(const Tag& t, const std::string& key, const std::string& file)
{
    const std::string* v = t.get(key);
    if (!v) throw Error(file + ": <" + t.name + "> has no " + key + " attribute");
    return *v;
}

// The bytes of an encoded stream: base64 text (decoded a piece at a time, as
// VTK writes it) or raw binary.
struct Stream {
    const char* text = nullptr;  // base64 characters, or raw bytes
    std::size_t size = 0;
    bool base64 = true;
    std::string what;

    // n decoded bytes from character (or byte) position pos.
    Bytes take(std::size_t pos, std::size_t n) const
    {
        if (base64) {
            const std::size_t chars = base64Length(n);
            if (pos > size || chars > size - pos)
                throw Error(what + ": base64 data ends after " + std::to_string(size) + " characters; " +
                            std::to_string(pos + chars) + " are needed");
            Bytes b = decodeBase64(text + pos, chars, what);
            if (b.size() < n) throw Error(what + ": base64 data decodes to fewer bytes than its header says");
            b.resize(n);
            return b;
        }
        if (pos > size || n > size - pos)
            throw Error(what + ": data ends after " + std::to_string(size) + " bytes; " +
                        std::to_string(pos) + " + " + std::to_string(n) + " are needed");
        return Bytes(text + pos, text + pos + n);
    }
    std::size_t encodedLength(std::size_t n) const { return base64 ? base64Length(n) : n; }
};

std::uint64_t word(const Bytes& b, std::size_t i, std::size_t w, ByteOrder order)
{
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < w; ++k) {
        const std::size_t at = order == ByteOrder::Little ? i * w + w - 1 - k : i * w + k;
        v = (v << 8) | b[at];
    }
    return v;
}

// The array's bytes, header and blocks undone.
Bytes arrayBytes(const Stream& st, std::size_t pos, std::size_t w, bool zlib, ByteOrder order,
                 std::size_t expected)
{
    if (!zlib) {
        // Header and data are one stream: its first word is the byte count.
        const Bytes head = st.take(pos, w);
        const std::uint64_t count = word(head, 0, w, order);
        if (count != expected)
            throw Error(st.what + ": the array holds " + std::to_string(count) + " bytes; the extent needs " +
                        std::to_string(expected));
        Bytes all = st.take(pos, w + expected);
        return Bytes(all.begin() + std::ptrdiff_t(w), all.end());
    }
    // Compressed: a header [blocks, block size, last block size, compressed sizes...]
    // encoded on its own, then the blocks as one stream.
    const Bytes head3 = st.take(pos, 3 * w);
    const std::uint64_t blocks = word(head3, 0, w, order), blockSize = word(head3, 1, w, order);
    std::uint64_t last = word(head3, 2, w, order);
    if (blocks == 0) {
        if (expected != 0) throw Error(st.what + ": the compressed array has no blocks");
        return {};
    }
    if (blockSize == 0 || blocks > expected / blockSize + 1 || blocks > (std::uint64_t(1) << 40) / w)
        throw Error(st.what + ": the compression header's " + std::to_string(blocks) + " blocks of " +
                    std::to_string(blockSize) + " bytes cannot hold the extent's " +
                    std::to_string(expected) + " bytes");
    if (last == 0) last = blockSize;  // VTK writes 0 when the last block is full
    if (last > blockSize) throw Error(st.what + ": the last block is larger than the block size");
    const std::uint64_t total = (blocks - 1) * blockSize + last;
    if (total != expected)
        throw Error(st.what + ": the compressed blocks hold " + std::to_string(total) +
                    " bytes; the extent needs " + std::to_string(expected));
    const std::size_t headBytes = std::size_t((3 + blocks) * w);
    const Bytes head = st.take(pos, headBytes);
    std::vector<std::uint64_t> sizes(blocks);
    std::uint64_t compressed = 0;
    const std::size_t dataPos = pos + st.encodedLength(headBytes);
    const std::size_t left = dataPos > st.size ? 0 : st.size - dataPos;
    const std::size_t available = st.base64 ? left / 4 * 3 : left;
    for (std::size_t i = 0; i < blocks; ++i) {
        sizes[i] = word(head, 3 + i, w, order);
        compressed += sizes[i];
        if (compressed > available)
            throw Error(st.what + ": the data is cut short: its first " + std::to_string(i + 1) +
                        " compressed blocks need " + std::to_string(compressed) + " bytes, the file holds " +
                        std::to_string(available) + " after the header");
    }
    const Bytes packed = st.take(dataPos, std::size_t(compressed));
    Bytes out;
    out.reserve(expected);
    std::size_t at = 0;
    for (std::size_t i = 0; i < blocks; ++i) {
        const std::string blockWhat = st.what + " (block " + std::to_string(i + 1) + ")";
        const Bytes block = gunzip(packed.data() + at, std::size_t(sizes[i]), blockWhat);
        const std::uint64_t want = i + 1 == blocks ? last : blockSize;
        if (block.size() != want)
            throw Error(blockWhat + ": inflates to " + std::to_string(block.size()) + " bytes, not " +
                        std::to_string(want));
        out.insert(out.end(), block.begin(), block.end());
        at += std::size_t(sizes[i]);
    }
    return out;
}

}  // namespace

DenseVolume readVti(const fs::path& path, std::optional<float> replaceNonFinite)
{
    const std::string file = path.string();
    const Bytes bytes = readFileBytes(path);
    const VtiXml x = scanXml(bytes, file);

    const Tag* vtkFile = nullptr;
    const Tag* image = nullptr;
    std::vector<const Tag*> pieces;
    const Tag* pointData = nullptr;
    std::vector<const Tag*> arrays;
    bool cellArrays = false;
    for (std::size_t i = 0; i < x.tags.size(); ++i) {
        const Tag& t = x.tags[i];
        if (t.name == "VTKFile" && !vtkFile) vtkFile = &t;
        if (t.name == "ImageData" && !image) image = &t;
        if (t.name == "Piece") pieces.push_back(&t);
        if (t.name == "PointData" && !pointData) pointData = &t;
        if (t.name == "DataArray") {
            if (x.inPointData[i])
                arrays.push_back(&t);
            else
                cellArrays = true;
        }
    }
    if (!vtkFile) throw Error(file + ": no <VTKFile> element (not a VTK XML file)");
    const std::string* type = vtkFile->get("type");
    if (!type || *type != "ImageData")
        throw Error(file + ": a VTK XML file of type '" + (type ? *type : std::string()) +
                    "'; only ImageData (.vti) is read");
    if (!image) throw Error(file + ": no <ImageData> element");
    if (pieces.size() != 1)
        throw Error(file + ": " + std::to_string(pieces.size()) + " pieces; only a single piece is read");

    ByteOrder order = ByteOrder::Little;
    if (const std::string* bo = vtkFile->get("byte_order")) {
        if (*bo == "BigEndian")
            order = ByteOrder::Big;
        else if (*bo != "LittleEndian")
            throw Error(file + ": byte_order '" + *bo + "' (expected LittleEndian or BigEndian)");
    }
    std::size_t w = 4;
    if (const std::string* ht = vtkFile->get("header_type")) {
        if (*ht == "UInt64")
            w = 8;
        else if (*ht != "UInt32")
            throw Error(file + ": header_type '" + *ht + "' (expected UInt32 or UInt64)");
    }
    bool zlib = false;
    if (const std::string* c = vtkFile->get("compressor")) {
        if (*c == "vtkZLibDataCompressor")
            zlib = true;
        else if (!c->empty())
            throw Error(file + ": compressor '" + *c + "' is not read (only vtkZLibDataCompressor)");
    }

    const std::string what = file + ": <ImageData>";
    const auto whole = integersText(required(*image, "WholeExtent", file), 6, what + " WholeExtent");
    const auto extent = integersText(required(*pieces[0], "Extent", file), 6, file + ": <Piece> Extent");
    for (long long e : whole)
        if (e < -(1LL << 40) || e > (1LL << 40))
            throw Error(what + " WholeExtent: " + std::to_string(e) + " is out of range");
    std::array<long long, 3> dims{};
    for (int a = 0; a < 3; ++a) {
        dims[a] = whole[2 * a + 1] - whole[2 * a] + 1;
        if (dims[a] < 1)
            throw Error(what + " WholeExtent: axis " + std::string(1, "xyz"[a]) + " runs from " +
                        std::to_string(whole[2 * a]) + " to " + std::to_string(whole[2 * a + 1]) +
                        " (no points)");
    }
    if (extent != whole)
        throw Error(file +
                    ": the piece's Extent differs from the WholeExtent; only a piece covering the whole "
                    "image is read");
    DenseVolume v;
    if (const std::string* s = image->get("Spacing")) {
        const auto sp = realsText(*s, 3, what + " Spacing");
        for (int a = 0; a < 3; ++a) v.spacing[a] = sp[a];
    }
    std::array<double, 3> origin{0, 0, 0};
    if (const std::string* o = image->get("Origin")) {
        const auto op = realsText(*o, 3, what + " Origin");
        for (int a = 0; a < 3; ++a) origin[a] = op[a];
    }
    checkGeometry(v.spacing, origin, what);
    if (const std::string* d = image->get("Direction")) {
        // Row-major D, world = Origin + D (Spacing * ijk): axis a is column a.
        const auto m = realsText(*d, 9, what + " Direction");
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) v.axes[a][c] = m[3 * c + a];
        checkAxes(v.axes, what + " Direction");
    }
    // Point (i,j,k) of the extent lies at Origin + D (Spacing * (i,j,k)); the
    // dense volume starts at the extent's first point.
    for (int c = 0; c < 3; ++c) {
        v.origin[c] = origin[c];
        for (int a = 0; a < 3; ++a) v.origin[c] += double(whole[2 * a]) * v.spacing[a] * v.axes[a][c];
    }

    if (arrays.empty())
        throw Error(file + (cellArrays ? ": only cell data arrays; isocut reads point data"
                                       : ": no point data array"));
    const Tag* array = arrays[0];
    if (const std::string* scalars = pointData->get("Scalars")) {
        for (const Tag* a : arrays)
            if (const std::string* nm = a->get("Name"); nm && *nm == *scalars) array = a;
    }
    const std::string arrayName = array->get("Name") ? *array->get("Name") : std::string("(unnamed)");
    const std::string awhat = file + ": array '" + arrayName + "'";
    if (const std::string* nc = array->get("NumberOfComponents"))
        if (parseIntegerText(*nc, awhat + " NumberOfComponents") != 1)
            throw Error(awhat + ": " + *nc + " components; only scalar arrays are read");
    const VoxelType vt = vtkType(required(*array, "type", file), awhat);
    const std::size_t count = checkedVoxelCount(dims, bytesPerVoxel(vt), awhat);
    v.dims = {int(dims[0]), int(dims[1]), int(dims[2])};
    v.values.resize(count);
    const std::size_t expected = count * bytesPerVoxel(vt);

    const std::string format = required(*array, "format", file);
    const char* text = reinterpret_cast<const char*>(bytes.data());
    if (format == "ascii") {
        const std::string body(text + array->contentBegin, array->contentEnd - array->contentBegin);
        const std::vector<std::string> w0 = splitWords(body);
        if (w0.size() != count)
            throw Error(awhat + ": holds " + std::to_string(w0.size()) + " ascii values; the extent needs " +
                        std::to_string(count));
        for (std::size_t i = 0; i < count; ++i) {
            char* end = nullptr;
            const double d = std::strtod(w0[i].c_str(), &end);
            if (*end != '\0')
                throw Error(awhat + ": ascii value " + std::to_string(i + 1) + " ('" + w0[i] +
                            "') is not a number");
            v.values[i] = float(d);
        }
    } else {
        Stream st;
        st.what = awhat;
        std::string compact;
        std::size_t pos = 0;
        if (format == "binary") {
            // Inline base64: whitespace between groups is allowed, so drop it first.
            for (std::size_t i = array->contentBegin; i < array->contentEnd; ++i)
                if (!std::isspace((unsigned char)text[i])) compact += text[i];
            st.text = compact.data();
            st.size = compact.size();
        } else if (format == "appended") {
            if (!x.haveAppended) throw Error(awhat + ": format appended, but the file has no <AppendedData>");
            const std::string enc = x.appended.get("encoding") ? *x.appended.get("encoding") : "";
            if (enc != "base64" && enc != "raw")
                throw Error(file + ": <AppendedData> encoding '" + enc + "' (expected raw or base64)");
            st.base64 = enc == "base64";
            st.text = text + x.appendedStart;
            st.size = bytes.size() - x.appendedStart;
            const long long off = parseIntegerText(required(*array, "offset", file), awhat + " offset");
            if (off < 0 || std::size_t(off) > st.size)
                throw Error(awhat + ": offset " + std::to_string(off) + " lies outside the appended data (" +
                            std::to_string(st.size) + " bytes)");
            pos = std::size_t(off);
        } else {
            throw Error(awhat + ": format '" + format + "' (expected ascii, binary or appended)");
        }
        const Bytes raw = arrayBytes(st, pos, w, zlib, order, expected);
        decodeVoxels(raw.data(), count, vt, order, v.values.data());
    }
    v.source = file;
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
