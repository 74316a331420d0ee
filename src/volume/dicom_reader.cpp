#include "volume/dicom_reader.h"

#include "util/error.h"
#include "volume/geometry_check.h"

#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

namespace isocut {

namespace fs = std::filesystem;

namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037),
    kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kPixelSpacing(0x0028, 0x0030),
    kDescription(0x0008, 0x103e), kModality(0x0008, 0x0060), kFrames(0x0028, 0x0008);

std::string trimmed(const char* s)
{
    if (!s) return {};
    std::string t(s);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\0')) t.pop_back();
    std::size_t b = 0;
    while (b < t.size() && t[b] == ' ') ++b;
    return t.substr(b);
}

// "a\b\c" → numbers; nullopt unless exactly n finite values.
std::optional<std::vector<double>> numbers(const std::string& s, std::size_t n)
{
    std::vector<double> out;
    std::stringstream is(s);
    for (std::string part; std::getline(is, part, '\\');) {
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        while (end && *end == ' ') ++end;
        if (part.empty() || !end || *end != '\0' || !std::isfinite(v)) return std::nullopt;
        out.push_back(v);
    }
    if (out.size() != n) return std::nullopt;
    return out;
}

struct Scan {
    fs::path dir;
    std::optional<fs::path> file;  // the file the caller named, if any
    std::vector<std::string> files;
    gdcm::Scanner scanner;
};

void scan(const fs::path& path, Scan& s)
{
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path.string() + ": no such file or directory");
    if (fs::is_directory(path, ec)) {
        s.dir = path;
    } else {
        s.dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
        s.file = path;
    }
    for (const auto& e : fs::directory_iterator(s.dir, ec))
        if (e.is_regular_file(ec)) s.files.push_back(e.path().string());
    std::sort(s.files.begin(), s.files.end());
    for (const gdcm::Tag& t : {kSeriesUid, kPosition, kOrientation, kRows, kColumns, kPixelSpacing,
                               kDescription, kModality, kFrames})
        s.scanner.AddTag(t);
    s.scanner.Scan(s.files);
}

std::vector<DicomSeriesInfo> seriesOf(const Scan& s, std::map<std::string, std::vector<std::string>>& members)
{
    std::map<std::string, DicomSeriesInfo> by;
    for (const std::string& f : s.files) {
        if (!s.scanner.IsKey(f.c_str())) continue;
        const char* uidValue = s.scanner.GetValue(f.c_str(), kSeriesUid);
        if (!uidValue || !s.scanner.GetValue(f.c_str(), kRows)) continue;  // not an image
        const std::string uid = trimmed(uidValue);
        DicomSeriesInfo& info = by[uid];
        info.uid = uid;
        if (info.files++ == 0) {
            info.description = trimmed(s.scanner.GetValue(f.c_str(), kDescription));
            info.modality = trimmed(s.scanner.GetValue(f.c_str(), kModality));
        }
        members[uid].push_back(f);
    }
    std::vector<DicomSeriesInfo> out;
    for (auto& [uid, info] : by) out.push_back(info);
    std::stable_sort(out.begin(), out.end(),
                     [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) { return a.files > b.files; });
    if (out.empty())
        throw Error(s.dir.string() + ": no DICOM image files (" + std::to_string(s.files.size()) +
                    " files looked at)");
    return out;
}

std::string listing(const std::vector<DicomSeriesInfo>& all)
{
    std::string out;
    for (std::size_t i = 0; i < all.size(); ++i) {
        out +=
            "\n  " + std::to_string(i) + ": " + all[i].uid + "  (" + std::to_string(all[i].files) + " files";
        if (!all[i].modality.empty()) out += ", " + all[i].modality;
        if (!all[i].description.empty()) out += ", '" + all[i].description + "'";
        out += ")";
    }
    return out;
}

struct Slice {
    std::string file;
    std::array<double, 3> position{};
    double distance = 0;  // along the normal
};

std::string vec(const std::array<double, 3>& v)
{
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v[0], v[1], v[2]);
    return buf;
}

// Raw samples of one slice (already decoded by GDCM) → float, masked to the
// stored bits, sign-extended, rescaled.
void decodeSlice(const gdcm::Image& image, const std::vector<char>& buffer, std::size_t pixels, float* dst,
                 const std::string& what)
{
    const gdcm::PixelFormat& pf = image.GetPixelFormat();
    if (pf.GetSamplesPerPixel() != 1)
        throw Error(what + ": " + std::to_string(pf.GetSamplesPerPixel()) +
                    " samples per pixel (colour); only greyscale images are read");
    const unsigned allocated = pf.GetBitsAllocated(), stored = pf.GetBitsStored(), high = pf.GetHighBit();
    const bool isSigned = pf.GetPixelRepresentation() == 1;
    const double slope = image.GetSlope(), intercept = image.GetIntercept();
    const bool isFloat =
        pf.GetScalarType() == gdcm::PixelFormat::FLOAT32 || pf.GetScalarType() == gdcm::PixelFormat::FLOAT64;
    const std::size_t bytes = allocated / 8;
    if ((allocated != 8 && allocated != 16 && allocated != 32 && allocated != 64) || stored == 0 ||
        stored > allocated || high + 1 < stored || high >= allocated)
        throw Error(what + ": unsupported pixel layout (BitsAllocated " + std::to_string(allocated) +
                    ", BitsStored " + std::to_string(stored) + ", HighBit " + std::to_string(high) + ")");
    if (buffer.size() < pixels * bytes)
        throw Error(what + ": the pixel data holds " + std::to_string(buffer.size()) +
                    " bytes; the image needs " + std::to_string(pixels * bytes));
    const unsigned shift = high + 1 - stored;
    for (std::size_t n = 0; n < pixels; ++n) {
        const char* p = buffer.data() + n * bytes;
        double value;
        if (isFloat) {
            if (bytes == 4) {
                float f;
                std::memcpy(&f, p, 4);
                value = f;
            } else {
                double d;
                std::memcpy(&d, p, 8);
                value = d;
            }
        } else {
            std::uint64_t raw = 0;
            std::memcpy(&raw, p, bytes);  // GDCM hands samples back little-endian (this machine's order)
            raw >>= shift;
            const std::uint64_t mask = stored >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << stored) - 1;
            raw &= mask;
            if (isSigned && stored < 64 && (raw >> (stored - 1)) & 1) {
                value = double(std::int64_t(raw) - std::int64_t(std::uint64_t(1) << stored));
            } else {
                value = double(raw);
            }
        }
        dst[n] = float(value * slope + intercept);
    }
}

}  // namespace

std::vector<DicomSeriesInfo> listDicomSeries(const fs::path& path)
{
    gdcm::Trace::WarningOff();
    Scan s;
    scan(path, s);
    std::map<std::string, std::vector<std::string>> members;
    return seriesOf(s, members);
}

DenseVolume readDicom(const fs::path& path, const std::string& series, std::optional<float> replaceNonFinite,
                      bool keepTilt)
{
    // GDCM prints its warnings to stderr; isocut says what is wrong itself.
    gdcm::Trace::WarningOff();
    gdcm::Trace::DebugOff();
    Scan s;
    scan(path, s);
    std::map<std::string, std::vector<std::string>> members;
    const std::vector<DicomSeriesInfo> all = seriesOf(s, members);

    // Which series.
    std::string uid;
    if (!series.empty()) {
        const bool index = series.find_first_not_of("0123456789") == std::string::npos && series.size() < 6;
        if (index && std::stoul(series) < all.size()) {
            uid = all[std::stoul(series)].uid;
        } else {
            for (const auto& info : all)
                if (info.uid == series) uid = series;
        }
        if (uid.empty())
            throw Error(s.dir.string() + ": no series '" + series +
                        "'; the series there are:" + listing(all));
    } else if (s.file) {
        if (!s.scanner.IsKey(s.file->string().c_str()))
            throw Error(s.file->string() + ": not a DICOM file GDCM can read");
        uid = trimmed(s.scanner.GetValue(s.file->string().c_str(), kSeriesUid));
    } else {
        uid = all.front().uid;
        if (all.size() > 1)
            std::fprintf(stderr,
                         "isocut: %s holds %zu DICOM series; reading the largest (--series picks one):%s\n",
                         s.dir.string().c_str(), all.size(), listing(all).c_str());
    }
    const std::vector<std::string>& files = members[uid];
    const std::string what = s.dir.string() + " (series " + uid + ")";
    if (files.size() < 2) throw Error(what + ": a single slice; a volume needs at least 2");

    // Geometry from the tags: one orientation, one size, positions along the normal.
    const auto value = [&](const std::string& f, const gdcm::Tag& t) {
        return trimmed(s.scanner.GetValue(f.c_str(), t));
    };
    const std::string& first = files.front();
    const auto orientation = numbers(value(first, kOrientation), 6);
    if (!orientation) throw Error(first + ": no usable ImageOrientationPatient (0020,0037)");
    const std::string rows = value(first, kRows), columns = value(first, kColumns);
    std::array<double, 3> row{(*orientation)[0], (*orientation)[1], (*orientation)[2]};
    std::array<double, 3> col{(*orientation)[3], (*orientation)[4], (*orientation)[5]};
    for (auto* d : {&row, &col}) {
        const double len = std::sqrt((*d)[0] * (*d)[0] + (*d)[1] * (*d)[1] + (*d)[2] * (*d)[2]);
        if (!(len > 0.5 && len < 1.5))
            throw Error(first + ": ImageOrientationPatient " + value(first, kOrientation) +
                        " does not hold two unit vectors");
        for (double& c : *d) c /= len;
    }
    std::array<std::array<double, 3>, 3> axes{row, col, {}};
    const std::array<double, 3> normal{row[1] * col[2] - row[2] * col[1], row[2] * col[0] - row[0] * col[2],
                                       row[0] * col[1] - row[1] * col[0]};
    axes[2] = normal;
    checkAxes(axes, first + " ImageOrientationPatient");
    std::vector<Slice> slices;
    for (const std::string& f : files) {
        const auto o = numbers(value(f, kOrientation), 6);
        if (!o) throw Error(f + ": no usable ImageOrientationPatient (0020,0037)");
        for (int c = 0; c < 6; ++c)
            if (std::abs((*o)[c] - (*orientation)[c]) > 1e-4)
                throw Error(what + ": mixed orientations: " + f + " differs from " + first +
                            " in ImageOrientationPatient");
        if (value(f, kRows) != rows || value(f, kColumns) != columns)
            throw Error(what + ": mixed sizes: " + f + " is " + value(f, kColumns) + " x " + value(f, kRows) +
                        ", " + first + " is " + columns + " x " + rows);
        const std::string frames = value(f, kFrames);
        if (!frames.empty() && std::atoi(frames.c_str()) > 1)
            throw Error(f + ": a multi-frame image (" + frames + " frames); only one slice per file is read");
        const auto p = numbers(value(f, kPosition), 3);
        if (!p) throw Error(f + ": no usable ImagePositionPatient (0020,0032)");
        Slice sl{f, {(*p)[0], (*p)[1], (*p)[2]}, 0};
        sl.distance = sl.position[0] * normal[0] + sl.position[1] * normal[1] + sl.position[2] * normal[2];
        slices.push_back(sl);
    }
    std::sort(slices.begin(), slices.end(),
              [](const Slice& a, const Slice& b) { return a.distance < b.distance; });
    std::vector<double> gaps;
    for (std::size_t k = 0; k + 1 < slices.size(); ++k) {
        const double g = slices[k + 1].distance - slices[k].distance;
        if (g < 1e-3)
            throw Error(what + ": two slices at one position " + vec(slices[k].position) + ": " +
                        slices[k].file + " and " + slices[k + 1].file + " (two acquisitions in one series?)");
        gaps.push_back(g);
    }
    std::vector<double> sorted = gaps;
    std::sort(sorted.begin(), sorted.end());
    const double gap = sorted.front();  // the smallest: a missing slice doubles one
    const double tolerance = std::max(1e-3, 0.01 * gap);
    for (std::size_t k = 0; k < gaps.size(); ++k) {
        if (std::abs(gaps[k] - gap) <= tolerance) continue;
        const double ratio = gaps[k] / gap;
        if (std::abs(ratio - std::round(ratio)) * gap <= tolerance) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%g mm", gaps[k]);
            throw Error(what + ": " + std::to_string(long(std::round(ratio)) - 1) +
                        " slice(s) missing between " + slices[k].file + " and " + slices[k + 1].file +
                        " (a gap of " + buf + " where the others are " + std::to_string(gap) + " mm)");
        }
        char buf[128];
        std::snprintf(buf, sizeof buf, "gaps of %g and %g mm", gap, gaps[k]);
        throw Error(what + ": unequal slice spacing (" + std::string(buf) + ", between " + slices[k].file +
                    " and " + slices[k + 1].file + "); isocut does not resample");
    }
    // Gantry tilt: successive positions must move along the normal only,
    // unless the tilt is kept as a shear of the grid (the header).
    std::array<double, 3> step{};  // the mean step from one slice to the next
    const std::size_t n = slices.size();
    if (n > 1)
        for (int c = 0; c < 3; ++c)
            step[c] = (slices[n - 1].position[c] - slices[0].position[c]) / double(n - 1);
    // tilted: some step moves within the slice plane. Kept, every step must
    // then be the mean one (one gantry angle), the untilted ones too.
    std::vector<double> inPlane(gaps.size()), offMean(gaps.size());
    bool tilted = false;
    for (std::size_t k = 0; k + 1 < slices.size(); ++k) {
        double d2 = 0, o2 = 0;
        for (int c = 0; c < 3; ++c) {
            const double move = slices[k + 1].position[c] - slices[k].position[c];
            d2 += (move - gaps[k] * normal[c]) * (move - gaps[k] * normal[c]);
            o2 += (move - step[c]) * (move - step[c]);
        }
        inPlane[k] = std::sqrt(d2);
        offMean[k] = std::sqrt(o2);
        tilted = tilted || inPlane[k] > tolerance;
    }
    const auto moves = [&](std::size_t k) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "positions move %g mm within the slice plane per %g mm slice",
                      inPlane[k], gaps[k]);
        return std::string(buf) + " (between " + slices[k].file + " and " + slices[k + 1].file;
    };
    for (std::size_t k = 0; tilted && k < gaps.size(); ++k) {
        if (!keepTilt && inPlane[k] > tolerance)
            throw Error(what + ": gantry tilt (a sheared volume): " + moves(k) +
                        "); isocut does not resample: --keep-tilt (scene: \"keep_tilt\": true) keeps "
                        "the tilt as a sheared grid, every voxel where it was scanned");
        if (keepTilt && offMean[k] > tolerance)
            throw Error(what + ": the gantry tilt changes from slice to slice: " + moves(k) +
                        ", unlike the others); only one tilt can be kept as a shear");
    }

    // In-plane spacing: PixelSpacing is (between rows, between columns) = (y, x).
    const auto ps = numbers(value(first, kPixelSpacing), 2);
    if (!ps) throw Error(first + ": no usable PixelSpacing (0028,0030)");
    DenseVolume v;
    v.spacing = {(*ps)[1], (*ps)[0], gap};
    if (tilted) {
        const double len = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
        for (int c = 0; c < 3; ++c) axes[2][c] = step[c] / len;
        v.spacing[2] = len;
        checkAxes(axes, what + " (the tilted slice step)");
    }
    v.axes = axes;
    v.origin = slices.front().position;
    checkGeometry(v.spacing, v.origin, what);

    // Pixels, slice by slice, through GDCM (any transfer syntax it decodes).
    std::size_t width = 0, height = 0;
    for (std::size_t k = 0; k < slices.size(); ++k) {
        const std::string& f = slices[k].file;
        gdcm::ImageReader reader;
        reader.SetFileName(f.c_str());
        if (!reader.Read())
            throw Error(f +
                        ": GDCM cannot read its image (truncated, or a transfer syntax it does not decode)");
        const gdcm::Image& image = reader.GetImage();
        if (image.GetNumberOfDimensions() == 3 && image.GetDimension(2) > 1)
            throw Error(f + ": a multi-frame image; only one slice per file is read");
        const std::size_t w = image.GetColumns(), h = image.GetRows();
        if (k == 0) {
            width = w;
            height = h;
            if (w == 0 || h == 0)
                throw Error(f + ": an image of " + std::to_string(w) + " x " + std::to_string(h));
            const std::size_t count =
                checkedVoxelCount({(long long)w, (long long)h, (long long)slices.size()}, 4, what);
            v.dims = {int(w), int(h), int(slices.size())};
            v.values.resize(count);
        } else if (w != width || h != height) {
            throw Error(what + ": mixed sizes: " + f + " is " + std::to_string(w) + " x " +
                        std::to_string(h));
        }
        // GDCM reads a file cut short in its pixel data with only a warning
        // (the missing tail left as zeros): for native (not encapsulated) data,
        // the element must end within the file.
        const gdcm::Tag pixelData(0x7fe0, 0x0010);
        if (!reader.GetFile().GetDataSet().FindDataElement(pixelData))
            throw Error(f + ": no Pixel Data (7FE0,0010)");
        const std::size_t need = image.GetBufferLength();
        const gdcm::TransferSyntax& ts = reader.GetFile().GetHeader().GetDataSetTransferSyntax();
        if (!ts.IsEncapsulated()) {
            // What the elements declare (preamble and meta header: GetFullLength; the data set)
            // against the file's size.
            const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
            const std::uint64_t declared =
                std::uint64_t(reader.GetFile().GetHeader().GetFullLength()) +
                std::uint64_t(ts.IsExplicit() ? ds.GetLength<gdcm::ExplicitDataElement>()
                                              : ds.GetLength<gdcm::ImplicitDataElement>());
            const std::uint64_t size = fs::file_size(f);
            if (declared > size)
                throw Error(f + ": the file is cut short: its elements declare " + std::to_string(declared) +
                            " bytes, the file holds " + std::to_string(size) +
                            " (the pixel data is incomplete)");
        }
        std::vector<char> buffer(need);
        if (!image.GetBuffer(buffer.data()))
            throw Error(f + ": GDCM cannot decode its pixel data (truncated or corrupt)");
        decodeSlice(image, buffer, width * height, v.values.data() + k * width * height, f);
    }
    v.source = what;
    handleNonFinite(v, replaceNonFinite ? &*replaceNonFinite : nullptr);
    return v;
}

}  // namespace isocut
