#include "volume/nrrd_reader.h"

#include "util/error.h"
#include "volume/file_bytes.h"
#include "volume/geometry_check.h"
#include "volume/gzip.h"
#include "volume/raw_reader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

namespace isocut {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace((unsigned char)s[b])) ++b;
    while (e > b && std::isspace((unsigned char)s[e - 1])) --e;
    return std::string(s.substr(b, e - b));
}

// Lower case with runs of blanks collapsed to one space ("unsigned   short").
std::string normalised(std::string_view s)
{
    std::string out;
    for (char c : trim(s)) {
        if (std::isspace((unsigned char)c)) {
            if (!out.empty() && out.back() != ' ') out += ' ';
        } else {
            out += char(std::tolower((unsigned char)c));
        }
    }
    return out;
}

// Where a header problem is: "file:line 4: field 'sizes': ".
struct Where {
    const std::string& file;
    int line;
    std::string field;

    [[noreturn]] void fail(const std::string& problem) const
    {
        std::ostringstream os;
        os << file << ":" << line << ": ";
        if (!field.empty()) os << "field '" << field << "': ";
        os << problem;
        throw Error(os.str());
    }
};

std::vector<std::string> words(const std::string& value)
{
    std::istringstream is(value);
    std::vector<std::string> out;
    for (std::string w; is >> w;) out.push_back(w);
    return out;
}

long long parseInteger(const std::string& text, const Where& at)
{
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE) at.fail("'" + text + "' is not an integer");
    return v;
}

double parseReal(const std::string& text, const Where& at)
{
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') at.fail("'" + text + "' is not a number");
    return v;
}

// Exactly n whitespace-separated numbers.
std::vector<std::string> exactlyN(const std::string& value, std::size_t n, const Where& at)
{
    std::vector<std::string> w = words(value);
    if (w.size() != n)
        at.fail("expected " + std::to_string(n) + " values, found " + std::to_string(w.size()) + " ('" +
                value + "')");
    return w;
}

// "(1,0,0) (0, 1, 0) none" → vectors; a "none" becomes an empty vector.
std::vector<std::vector<double>> parseVectors(const std::string& value, const Where& at)
{
    std::vector<std::vector<double>> out;
    std::size_t p = 0;
    while (p < value.size()) {
        if (std::isspace((unsigned char)value[p])) {
            ++p;
        } else if (value.compare(p, 4, "none") == 0) {
            out.emplace_back();
            p += 4;
        } else if (value[p] == '(') {
            const std::size_t close = value.find(')', p);
            if (close == std::string::npos) at.fail("unclosed '(' in '" + value + "'");
            std::vector<double> vec;
            std::string inner = value.substr(p + 1, close - p - 1);
            std::size_t q = 0;
            while (q <= inner.size()) {
                std::size_t comma = inner.find(',', q);
                if (comma == std::string::npos) comma = inner.size();
                vec.push_back(parseReal(trim(std::string_view(inner).substr(q, comma - q)), at));
                q = comma + 1;
            }
            out.push_back(vec);
            p = close + 1;
        } else {
            at.fail("expected '(x,y,z)' or 'none' in '" + value + "'");
        }
    }
    return out;
}

VoxelType nrrdType(const std::string& value, const Where& at)
{
    static const std::map<std::string, VoxelType> types = {
        {"signed char", VoxelType::I8},
        {"int8", VoxelType::I8},
        {"int8_t", VoxelType::I8},
        {"uchar", VoxelType::U8},
        {"unsigned char", VoxelType::U8},
        {"uint8", VoxelType::U8},
        {"uint8_t", VoxelType::U8},
        {"short", VoxelType::I16},
        {"short int", VoxelType::I16},
        {"signed short", VoxelType::I16},
        {"signed short int", VoxelType::I16},
        {"int16", VoxelType::I16},
        {"int16_t", VoxelType::I16},
        {"ushort", VoxelType::U16},
        {"unsigned short", VoxelType::U16},
        {"unsigned short int", VoxelType::U16},
        {"uint16", VoxelType::U16},
        {"uint16_t", VoxelType::U16},
        {"int", VoxelType::I32},
        {"signed int", VoxelType::I32},
        {"int32", VoxelType::I32},
        {"int32_t", VoxelType::I32},
        {"uint", VoxelType::U32},
        {"unsigned int", VoxelType::U32},
        {"uint32", VoxelType::U32},
        {"uint32_t", VoxelType::U32},
        {"float", VoxelType::F32},
        {"double", VoxelType::F64},
    };
    const std::string n = normalised(value);
    if (const auto it = types.find(n); it != types.end()) return it->second;
    if (n.find("long") != std::string::npos || n.find("64") != std::string::npos || n == "block")
        at.fail("type '" + value + "' is not supported (64-bit integers and blocks are not read)");
    at.fail("unknown type '" + value +
            "'; NRRD types: signed char, uchar, short, ushort, int, uint, float, double (and their aliases)");
}

struct Line {
    std::string text;
    int number;
};

NrrdHeader parseHeader(const fs::path& path, const Bytes& bytes)
{
    const std::string file = path.string();
    NrrdHeader h;

    // Split header lines up to the first empty line (or the end of the file).
    std::vector<Line> lines;
    std::size_t pos = 0;
    bool ended = false;
    int number = 0;
    while (pos < bytes.size()) {
        std::size_t nl = pos;
        while (nl < bytes.size() && bytes[nl] != '\n') ++nl;
        std::string text(reinterpret_cast<const char*>(bytes.data()) + pos, nl - pos);
        if (!text.empty() && text.back() == '\r') text.pop_back();
        ++number;
        pos = nl < bytes.size() ? nl + 1 : nl;
        if (text.empty() && number > 1) {
            ended = true;
            break;
        }
        lines.push_back({text, number});
        if (number == 1) {
            const bool magic = text.size() == 8 && text.compare(0, 7, "NRRD000") == 0 &&
                               std::isdigit((unsigned char)text[7]);
            if (!magic)
                throw Error(file + ":1: not a NRRD file: the first line is '" + text.substr(0, 40) +
                            "', expected the magic NRRD0001..NRRD0005");
        }
    }
    if (lines.empty()) throw Error(file + ": empty file, not a NRRD file (no NRRD000x magic)");
    h.dataOffset = pos;

    std::optional<long long> dimension;
    bool haveType = false, haveSizes = false, haveEncoding = false, haveEndian = false;
    bool haveDirections = false;
    std::string sizesValue;
    std::vector<std::string> spacingWords;
    int sizesLine = 0, spacingsLine = 0;

    for (std::size_t n = 1; n < lines.size(); ++n) {
        const std::string& text = lines[n].text;
        const int ln = lines[n].number;
        if (text[0] == '#') continue;
        if (text.find(":=") != std::string::npos) continue;  // key/value pair: free-form metadata
        const std::size_t colon = text.find(':');
        if (colon == std::string::npos) Where{file, ln, ""}.fail("'" + text + "' is not 'field: value'");
        const std::string field = normalised(std::string_view(text).substr(0, colon));
        const std::string value = trim(std::string_view(text).substr(colon + 1));
        const Where at{file, ln, field};

        if (field == "dimension") {
            dimension = parseInteger(value, at);
            if (*dimension != 3)
                at.fail("dimension is " + value + "; only 3-dimensional volumes are read (sizes X Y Z)");
        } else if (field == "type") {
            h.type = nrrdType(value, at);
            haveType = true;
        } else if (field == "sizes") {
            sizesValue = value;
            sizesLine = ln;
            haveSizes = true;
        } else if (field == "spacings") {
            spacingWords = words(value);
            spacingsLine = ln;
        } else if (field == "encoding") {
            const std::string e = normalised(value);
            if (e == "raw")
                h.encoding = NrrdHeader::Encoding::Raw;
            else if (e == "gzip" || e == "gz")
                h.encoding = NrrdHeader::Encoding::Gzip;
            else if (e == "ascii" || e == "text" || e == "txt")
                h.encoding = NrrdHeader::Encoding::Ascii;
            else
                at.fail("encoding '" + value + "' is not supported (raw, gzip and ascii are)");
            haveEncoding = true;
        } else if (field == "endian") {
            const std::string e = normalised(value);
            if (e == "little")
                h.order = ByteOrder::Little;
            else if (e == "big")
                h.order = ByteOrder::Big;
            else
                at.fail("'" + value + "' is neither little nor big");
            haveEndian = true;
        } else if (field == "space directions") {
            const auto vecs = parseVectors(value, at);
            if (vecs.size() != 3) at.fail("expected 3 directions, found " + std::to_string(vecs.size()));
            for (int a = 0; a < 3; ++a) {
                if (vecs[a].size() != 3)
                    at.fail("direction " + std::to_string(a + 1) +
                            " is not a 3-vector (a 3-D space is needed)");
                const double d = vecs[a][a];
                for (int b = 0; b < 3; ++b)
                    if (b != a && std::abs(vecs[a][b]) > 1e-9 * std::abs(d))
                        at.fail("direction " + std::to_string(a + 1) +
                                " is not along its axis; only diagonal space directions are read");
                if (!(d > 0))
                    at.fail("direction " + std::to_string(a + 1) +
                            " is not positive; flipped axes are not read");
                h.spacing[a] = d;
            }
            haveDirections = true;
        } else if (field == "space origin") {
            const auto vecs = parseVectors(value, at);
            if (vecs.size() != 1 || vecs[0].size() != 3) at.fail("expected one '(x,y,z)'");
            h.origin = {vecs[0][0], vecs[0][1], vecs[0][2]};
        } else if (field == "byte skip" || field == "byteskip") {
            h.byteSkip = parseInteger(value, at);
            if (h.byteSkip < -1) at.fail("must be -1 or at least 0, is " + value);
        } else if (field == "line skip" || field == "lineskip") {
            h.lineSkip = parseInteger(value, at);
            if (h.lineSkip < 0) at.fail("must be at least 0, is " + value);
        } else if (field == "data file" || field == "datafile") {
            if (value.empty() || normalised(value) == "list" || words(value).size() > 1)
                at.fail("'" + value + "': only a single data file is read (no LIST or file patterns)");
            const fs::path data(value);
            h.dataFile = data.is_absolute() ? data : path.parent_path() / data;
        }
        // Other fields (content, kinds, centers, space, units, ...) do not change the samples.
    }

    const int last = lines.back().number;
    if (!dimension) Where{file, last, ""}.fail("header has no 'dimension' field");
    if (!haveType) Where{file, last, ""}.fail("header has no 'type' field");
    if (!haveSizes) Where{file, last, ""}.fail("header has no 'sizes' field");
    if (!haveEncoding) Where{file, last, ""}.fail("header has no 'encoding' field");
    {
        const Where at{file, sizesLine, "sizes"};
        const auto w = exactlyN(sizesValue, 3, at);
        for (int a = 0; a < 3; ++a) {
            h.sizes[a] = parseInteger(w[a], at);
            if (h.sizes[a] < 1)
                at.fail("size " + std::to_string(a + 1) + " is " + w[a] + "; must be at least 1");
        }
    }
    if (!spacingWords.empty() && !haveDirections) {
        const Where at{file, spacingsLine, "spacings"};
        if (spacingWords.size() != 3)
            at.fail("expected 3 values, found " + std::to_string(spacingWords.size()));
        for (int a = 0; a < 3; ++a) {
            const double s = normalised(spacingWords[a]) == "nan" ? 1.0 : parseReal(spacingWords[a], at);
            if (!(std::isfinite(s) && s > 0))
                at.fail("spacing " + std::to_string(a + 1) + " is " + spacingWords[a] + "; must be > 0");
            h.spacing[a] = s;
        }
    }
    if (!haveEndian && bytesPerVoxel(h.type) > 1 && h.encoding != NrrdHeader::Encoding::Ascii)
        Where{file, last, ""}.fail("header has no 'endian' field, which multi-byte type data needs");
    if (h.byteSkip == -1 && h.encoding != NrrdHeader::Encoding::Raw)
        Where{file, last, "byte skip"}.fail("-1 (data at the end) is only valid with raw encoding");
    if (h.dataFile.empty() && !ended)
        Where{file, last, ""}.fail("header has no 'data file' and no empty line before attached data");
    checkGeometry(h.spacing, h.origin, file);
    return h;
}

DenseVolume decodeAscii(const unsigned char* data, std::size_t size, const NrrdHeader& h,
                        const std::string& what)
{
    DenseVolume v;
    const std::size_t count = checkedVoxelCount(h.sizes, 4, what);
    v.dims = {int(h.sizes[0]), int(h.sizes[1]), int(h.sizes[2])};
    v.values.reserve(count);
    std::string text(reinterpret_cast<const char*>(data), size);
    const char* p = text.c_str();
    const char* end = p + text.size();
    while (true) {
        while (p < end && (std::isspace((unsigned char)*p) || *p == ',')) ++p;
        if (p >= end) break;
        char* next = nullptr;
        const double x = std::strtod(p, &next);
        if (next == p)
            throw Error(what + ": ascii value " + std::to_string(v.values.size() + 1) + " ('" +
                        std::string(p, std::min<std::size_t>(20, end - p)) + "') is not a number");
        if (v.values.size() == count)
            throw Error(what + ": more than the " + std::to_string(count) + " values the sizes need");
        v.values.push_back(float(x));
        p = next;
    }
    if (v.values.size() != count)
        throw Error(what + ": holds " + std::to_string(v.values.size()) +
                    " ascii values, but the sizes need " + std::to_string(count));
    return v;
}

}  // namespace

namespace {

// The header's bytes: a prefix of the file when the header ends in it (the
// empty line that ends an attached header), else the whole file.
Bytes headerBytes(const fs::path& path)
{
    constexpr std::uint64_t kPrefix = 1 << 20;
    const std::uint64_t size = fileSize(path);
    if (size <= kPrefix) return readFileBytes(path);
    std::ifstream in(path, std::ios::binary);
    Bytes head(kPrefix);
    in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
    if (!in) return readFileBytes(path);
    for (std::size_t i = 1; i < head.size(); ++i)
        if (head[i] == '\n' && (head[i - 1] == '\n' || (i > 1 && head[i - 1] == '\r' && head[i - 2] == '\n')))
            return head;
    return readFileBytes(path);  // a header longer than the prefix (or a detached .nhdr)
}

}  // namespace

NrrdHeader readNrrdHeader(const fs::path& path)
{
    return parseHeader(path, headerBytes(path));
}

std::optional<NrrdRawData> nrrdRawData(const fs::path& path)
{
    const NrrdHeader h = readNrrdHeader(path);
    if (h.encoding != NrrdHeader::Encoding::Raw || h.lineSkip != 0) return std::nullopt;
    const fs::path data = h.dataFile.empty() ? path : h.dataFile;
    const std::uint64_t base = h.dataFile.empty() ? h.dataOffset : 0;
    const std::uint64_t voxelBytes =
        std::uint64_t(checkedVoxelCount(h.sizes, bytesPerVoxel(h.type), path.string())) *
        bytesPerVoxel(h.type);
    std::uint64_t skip = std::uint64_t(h.byteSkip);
    if (h.byteSkip == -1) {
        const std::uint64_t size = fileSize(data);
        skip = size >= base + voxelBytes ? size - base - voxelBytes : 0;
    }
    NrrdRawData r;
    r.file = data;
    r.layout.dims = h.sizes;
    r.layout.type = h.type;
    r.layout.order = h.order;
    r.layout.headerBytes = base + skip;
    r.layout.spacing = h.spacing;
    r.layout.origin = h.origin;
    return r;
}

DenseVolume readNrrdBox(const fs::path& path, const std::array<int, 3>& lo, const std::array<int, 3>& dims,
                        std::optional<float> replaceNonFinite)
{
    const std::optional<NrrdRawData> raw = nrrdRawData(path);
    if (!raw) return cropVolume(readNrrd(path, replaceNonFinite), lo, dims);
    DenseVolume v = readRawBox(raw->file, raw->layout, lo, dims, replaceNonFinite);
    v.source = path.string();
    return v;
}

DenseVolume readNrrd(const fs::path& path, std::optional<float> replaceNonFinite)
{
    Bytes bytes = readFileBytes(path);
    const NrrdHeader h = parseHeader(path, bytes);
    std::string what = path.string();
    std::size_t begin = h.dataOffset;
    if (!h.dataFile.empty()) {
        try {
            bytes = readFileBytes(h.dataFile);
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (the data file of " + path.string() + ")");
        }
        what = h.dataFile.string() + " (data of " + path.string() + ")";
        begin = 0;
    }
    for (long long n = 0; n < h.lineSkip; ++n) {
        while (begin < bytes.size() && bytes[begin] != '\n') ++begin;
        if (begin == bytes.size())
            throw Error(what + ": ends before the " + std::to_string(h.lineSkip) +
                        " lines 'line skip' skips");
        ++begin;
    }
    const unsigned char* data = bytes.data() + begin;
    std::size_t size = bytes.size() - begin;
    Bytes inflated;
    if (h.encoding == NrrdHeader::Encoding::Gzip) {
        inflated = gunzip(data, size, what);
        data = inflated.data();
        size = inflated.size();
        what += " (decompressed)";
    }

    const std::size_t voxelBytes =
        checkedVoxelCount(h.sizes, bytesPerVoxel(h.type), what) * bytesPerVoxel(h.type);
    std::size_t skip = 0;
    if (h.byteSkip == -1)
        skip = size >= voxelBytes ? size - voxelBytes : 0;
    else
        skip = std::size_t(h.byteSkip);
    if (skip > size)
        throw Error(what + ": 'byte skip' is " + std::to_string(skip) + " but the data holds only " +
                    std::to_string(size) + " bytes");

    DenseVolume v;
    if (h.encoding == NrrdHeader::Encoding::Ascii) {
        v = decodeAscii(data + skip, size - skip, h, what);
    } else {
        RawLayout layout;
        layout.dims = h.sizes;
        layout.type = h.type;
        layout.order = h.order;
        v = decodeRawBytes(data + skip, size - skip, layout, what);
    }
    v.spacing = h.spacing;
    v.origin = h.origin;
    v.source = path.string();
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
