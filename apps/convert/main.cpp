// isocut-convert: a volume in, a .vdb out holding the "density" grid and one
// "transverse" MaskGrid per threshold (the cubes a ray must look inside).
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "util/error.h"
#include "util/failure.h"
#include "util/format.h"
#include "util/limits.h"
#include "util/memory_reserve.h"
#include "util/progress.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"
#include "volume/open_volume.h"
#include "volume/value_stats.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace fs = std::filesystem;
using namespace isocut;

namespace {

constexpr const char* kDefaultVolume = "nested:res=128";

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

void printHistogram(const ValueStats& s, const std::vector<float>& Ts)
{
    const std::uint64_t peak = *std::max_element(s.bins.begin(), s.bins.end());
    const double w = (double(s.max) - s.min) / double(s.bins.size());
    for (std::size_t b = 0; b < s.bins.size(); ++b) {
        const double lo = s.min + w * double(b), hi = lo + w;
        const int bar = peak ? int(std::ceil(40.0 * double(s.bins[b]) / double(peak))) : 0;
        std::string marks;
        for (float T : Ts)
            if (T >= lo && (T < hi || (b + 1 == s.bins.size() && T <= hi))) {
                char m[48];
                std::snprintf(m, sizeof m, " <- T=%g", T);
                marks += m;
            }
        std::printf("  %12.6g .. %-12.6g %12s %s%s\n", lo, hi, withCommas(s.bins[b]).c_str(),
                    std::string(std::size_t(bar), '#').c_str(), marks.c_str());
    }
}

}  // namespace

int main(int argc, char** argv)
{
    holdMemoryReserve();  // so that running out of memory ends with a message, not SIGABRT
    CLI::App app{
        "isocut-convert: turn a volume into a .vdb of its density and transverse cubes.\n\n"
        "A cube (8 neighbouring voxels) is transverse for threshold T when some of its\n"
        "corners are above T and some are not (a value equal to T counts as outside).\n"
        "Only those cubes can hold the surface value=T; isocut's renderer traces rays\n"
        "through them alone. The output holds the grid 'density' and one MaskGrid\n"
        "'transverse' (then 'transverse_1', ...) per threshold.\n\n"
        "Examples:\n"
        "  isocut-convert                                  # the embedded default volume\n"
        "  isocut-convert -g torus:res=128 -o torus.vdb\n"
        "  isocut-convert ../shared/volumes/CThead/CThead --spacing 1,1,2 -T 600 -T 1250 -o cthead.vdb\n"
        "  isocut-convert ../shared/volumes/MRbrain/MRbrain --spacing 1,1,2 -T 1400 -o mrbrain.vdb\n"
        "  isocut-convert hydrogen.raw --dims 128,128,128 --type u8 -T 20 -o hydrogen.vdb\n"
        "  isocut-convert ../shared/volumes/nucleon/nucleon.nrrd -T 100\n"};
    app.get_formatter()->column_width(34);

    std::string input, genSpec, output, format, type, endian, gridName, inside;
    std::vector<float> thresholds;
    std::vector<long long> dims, sliceDims;
    std::vector<double> spacing;
    std::uint64_t offset = 0;
    int slices = 0, bins = 16;
    std::optional<float> replace;
    bool quiet = false;

    app.add_option(
        "input", input,
        "Volume file: raw (.raw/.bin[.gz]), Stanford slice prefix (dir/CThead), NRRD (.nrrd/.nhdr), "
        "VDB (.vdb), TIFF (.tif/.tiff, multi-page or a directory), DICOM (a directory or one file of the "
        "series), NIfTI (.nii/.nii.gz/.hdr), MetaImage (.mha/.mhd), VTK (.vti/.vtk). Omit it and -g for the "
        "embedded default volume (" +
            std::string(kDefaultVolume) + ")");
    app.add_option("-g,--generate", genSpec,
                   "Generate a volume instead: NAME[:key=value,...] (see --help-generators)");
    app.add_option("-T,--threshold", thresholds,
                   "Threshold of a surface; repeat for several surfaces (default for generated volumes: "
                   "the field's own)");
    app.add_option("-o,--output", output, "Output .vdb (default: <input name>.vdb in the current directory)");
    app.add_option("--format", format,
                   "Force the input format: raw, stanford, nrrd, tiff, vdb, dicom, nifti, mha, vti, vtk");
    std::string series;
    std::optional<long long> frame;
    bool keepTilt = false;
    app.add_flag(
        "--keep-tilt", keepTilt,
        "DICOM: keep a gantry tilt as a sheared grid, every voxel where it was scanned (no resampling; "
        "without it a tilted series is refused)");
    app.add_option("--series", series,
                   "DICOM: the series to read, by SeriesInstanceUID or index (default: the named file's, "
                   "else the largest; the list is printed when there are several)");
    app.add_option("--frame", frame,
                   "NIfTI 4-D: the volume to read (0-based; required when there are several)");
    app.add_option("--dims", dims, "Raw: dimensions X,Y,Z (x fastest in the file)")
        ->delimiter(',')
        ->expected(3);
    app.add_option("--type", type,
                   "Raw: voxel type u8 i8 u16 i16 u32 i32 f32 f64 (default: the file name's, else u8)");
    app.add_option("--endian", endian, "Raw: byte order little|big (default little)");
    app.add_option("--offset", offset, "Raw: header bytes to skip")->capture_default_str();
    app.add_option("--slice-dims", sliceDims, "Stanford: slice size X,Y (default 256,256)")
        ->delimiter(',')
        ->expected(2);
    app.add_option("--slices", slices, "Stanford: number of slices (default: count the files)");
    app.add_option("--spacing", spacing, "Voxel spacing X,Y,Z in world units (CThead, MRbrain: 1,1,2)")
        ->delimiter(',')
        ->expected(3);
    app.add_option("--grid", gridName, "VDB: the float grid to read (default 'density', else the first)");
    app.add_option("--inside", inside,
                   "Which side of T is the solid: above (fog, CT) or below (level sets); default: below "
                   "for a VDB level set, else above");
    app.add_option("--replace-nonfinite", replace,
                   "Replace NaN/Inf voxels by this value instead of refusing");
    app.add_option("--bins", bins, "Histogram bins in the summary")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    app.add_flag("-q,--quiet", quiet, "Print only warnings and errors");
    bool helpGenerators = false, helpFormats = false;
    app.add_flag("--help-generators", helpGenerators, "List the generators and their keys");
    app.add_flag("--help-formats", helpFormats, "Describe the input formats");

    CLI11_PARSE(app, argc, argv);
    if (helpGenerators) {
        std::cout << generatorHelp();
        return 0;
    }
    if (helpFormats) {
        std::cout << volumeFormatsHelp();
        return 0;
    }

    try {
        if (!input.empty() && !genSpec.empty()) throw Error("give an input file or --generate, not both");
        if (input.empty() && genSpec.empty()) genSpec = kDefaultVolume;

        auto t0 = Clock::now();
        openvdb::FloatGrid::Ptr density;
        std::string source;
        if (!genSpec.empty()) {
            const GeneratorSpec spec = parseGeneratorSpec(genSpec);
            if (thresholds.empty()) thresholds.push_back(float(spec.threshold));
            DenseVolume v = generate(spec);
            density = makeDensityGrid(v);
            source = spec.source;
            if (output.empty()) output = std::string(fieldName(spec.field)) + ".vdb";
        } else {
            VolumeRequest req;
            req.path = input;
            req.format = format;
            // What the flags state; the rest from the file name (openVolume's rule,
            // which isocut-render and isocut-view follow too).
            if (!dims.empty()) req.raw.dims = {dims[0], dims[1], dims[2]};
            if (!type.empty()) req.rawType = parseVoxelType(type);
            if (!endian.empty()) req.rawOrder = parseByteOrder(endian);
            req.raw.headerBytes = offset;
            if (!sliceDims.empty()) {
                req.stanford.width = int(sliceDims[0]);
                req.stanford.height = int(sliceDims[1]);
            }
            req.stanford.slices = slices;
            if (!spacing.empty()) req.spacing = std::array<double, 3>{spacing[0], spacing[1], spacing[2]};
            req.gridName = gridName;
            req.series = series;
            req.frame = frame;
            req.keepTilt = keepTilt;
            req.inside = inside;
            req.replaceNonFinite = replace;
            density = openVolume(req);
            source = fs::path(input).filename().string();
            if (output.empty()) output = fs::path(input).stem().string() + ".vdb";
        }
        checkSurfaceCount(thresholds.size(), "-T");
        if (!spacing.empty() && !genSpec.empty()) {
            throw Error("--spacing applies to files; for generated volumes use the spec's spacing= key");
        }
        const double tRead = secondsSince(t0);
        // Thresholds of the field as held (a level set's T is -T: open_volume.h).
        std::vector<float> held;
        for (float T : thresholds) held.push_back(thresholdFor(*density, T));

        t0 = Clock::now();
        const ValueStats stats = valueStats(*density, bins);
        const double tStats = secondsSince(t0);
        const openvdb::CoordBBox domain = cubeDomain(*density);
        const openvdb::CoordBBox voxels = density->evalActiveVoxelBoundingBox();
        const std::uint64_t cubeCount = domain.empty() ? 0 : domain.volume();

        if (!quiet || thresholds.empty()) {
            const auto d = voxels.dim();
            const auto s = density->voxelSize();
            std::printf("input      %s\n", source.c_str());
            std::printf("dims       %d x %d x %d  (%s voxels, %s active)\n", d.x(), d.y(), d.z(),
                        withCommas(voxels.volume()).c_str(), withCommas(stats.count).c_str());
            std::printf("spacing    %g %g %g\n", s[0], s[1], s[2]);
            std::printf("transform  %s\n", describeTransform(*density).c_str());
            std::printf("values     min %g  max %g  mean %g\n", stats.min, stats.max, stats.mean);
            // Constant blocks are tiles (volume/density_grid.h): air costs a tile, not a leaf.
            std::printf("memory     density grid %s (%s leaf nodes, %s active tiles)\n",
                        megabytes(density->memUsage()).c_str(),
                        withCommas(density->tree().leafCount()).c_str(),
                        withCommas(density->tree().activeTileCount()).c_str());
            if (insideBelow(*density))
                std::printf("inside     below T (a level set): held as -phi, thresholds are of phi\n");
            std::printf("histogram  (%zu bins, voxel counts%s)\n", stats.bins.size(),
                        insideBelow(*density) ? ", of -phi" : "");
            printHistogram(stats, held);
        }
        if (thresholds.empty()) {
            // After the summary, so the histogram the message points to is there.
            std::string msg = "no threshold: give one or more -T VALUE (the histogram above shows the "
                              "values; e.g. CThead skin 600, bone 1250)";
            if (const auto s = suggestThreshold(*density)) {
                char buf[64];
                // + 0 prints a level set's -0 as 0.
                std::snprintf(buf, sizeof buf, "%g", thresholdFor(*density, s->value) + 0.0f);
                msg += "; suggested: -T " + std::string(buf) + ", " + s->why;
            }
            throw Error(msg);
        }
        for (float T : held)
            if (!(T >= stats.min && T < stats.max))
                std::fprintf(stderr,
                             "isocut-convert: warning: threshold %g lies outside the value range [%g, %g]: "
                             "no surface\n",
                             T, stats.min, stats.max);

        t0 = Clock::now();
        std::vector<openvdb::MaskGrid::Ptr> masks;
        {
            Progress progress("classify", std::max<std::uint64_t>(1, cubeCount / 512));
            masks = classifyTransverse(*density, held, &progress);
        }
        const double tClassify = secondsSince(t0);

        t0 = Clock::now();
        ConvertedVolume cv{density, masks};
        writeConverted(output, cv, source, ISOCUT_VERSION);
        const double tWrite = secondsSince(t0);

        if (!quiet) {
            for (std::size_t s = 0; s < masks.size(); ++s) {
                const std::uint64_t n = masks[s]->activeVoxelCount();
                std::printf(
                    "surface    T=%g: %s transverse cubes (%.3f%% of %s), %s leaf nodes, %s  [grid '%s']\n",
                    thresholds[s], withCommas(n).c_str(),
                    cubeCount ? 100.0 * double(n) / double(cubeCount) : 0.0, withCommas(cubeCount).c_str(),
                    withCommas(masks[s]->tree().leafCount()).c_str(), megabytes(masks[s]->memUsage()).c_str(),
                    maskGridName(s).c_str());
            }
            const double mvox = tClassify > 0 ? double(voxels.volume()) / tClassify / 1e6 : 0.0;
            std::printf(
                "times      read %.3f s, stats %.3f s, classify %.3f s (%.0f M voxels/s, %zu threshold%s), "
                "write %.3f s\n",
                tRead, tStats, tClassify, mvox, thresholds.size(), thresholds.size() > 1 ? "s" : "", tWrite);
            std::printf("output     %s (%s)\n", output.c_str(), megabytes(fs::file_size(output)).c_str());
        }
        return 0;
    } catch (const Error& e) {
        std::fprintf(stderr, "isocut-convert: error: %s\n", e.what());
    } catch (const openvdb::Exception& e) {
        std::fprintf(stderr, "isocut-convert: error: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isocut-convert: error: %s\n", failureMessage(e).c_str());
    }
    return 1;
}
