#include "same_tree.h"
#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/density_grid.h"
#include "volume/nrrd_reader.h"
#include "volume/open_volume.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

std::pair<float, float> activeRange(const openvdb::FloatGrid& g)
{
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (auto it = g.cbeginValueOn(); it; ++it) {
        lo = std::min(lo, *it);
        hi = std::max(hi, *it);
    }
    return {lo, hi};
}

TEST(OpenVolume, InfersFormatsFromPaths)
{
    const fs::path dir = scratchDir();
    writeBytes(dir / "CT.1", ByteVec(8, 0));
    EXPECT_EQ(volumeFormatFor(dir / "a.raw"), "raw");
    EXPECT_EQ(volumeFormatFor(dir / "a.RAW.gz"), "raw");
    EXPECT_EQ(volumeFormatFor(dir / "a.bin"), "raw");
    EXPECT_EQ(volumeFormatFor(dir / "a.nrrd"), "nrrd");
    EXPECT_EQ(volumeFormatFor(dir / "a.nhdr"), "nrrd");
    EXPECT_EQ(volumeFormatFor(dir / "a.vdb"), "vdb");
    EXPECT_EQ(volumeFormatFor(dir / "a.tif"), "tiff");
    EXPECT_EQ(volumeFormatFor(dir / "s*.tiff"), "tiff");
    EXPECT_EQ(volumeFormatFor(dir / "CT"), "stanford");
    EXPECT_EQ(volumeFormatFor(dir / "a.nii"), "nifti");
    EXPECT_EQ(volumeFormatFor(dir / "a.nii.gz"), "nifti");
    EXPECT_EQ(volumeFormatFor(dir / "a.hdr"), "nifti");
    EXPECT_EQ(volumeFormatFor(dir / "a.mha"), "mha");
    EXPECT_EQ(volumeFormatFor(dir / "a.MHD"), "mha");
    EXPECT_EQ(volumeFormatFor(dir / "a.vti"), "vti");
    EXPECT_EQ(volumeFormatFor(dir / "a.vtk"), "vtk");
    EXPECT_EQ(volumeFormatFor(fs::path((dir / "CT").string() + ".*")), "stanford");
    expectError([&] { volumeFormatFor(dir / "MR"); }, {"MR", "no such file"});
    writeText(dir / "notes.txt", "x");
    expectError([&] { volumeFormatFor(dir / "notes.txt"); }, {"notes.txt", "format"});
}

TEST(OpenVolume, RawBecomesDensityGridWithSpacing)
{
    const fs::path file = scratchDir() / "v.raw";
    std::vector<double> values(4 * 3 * 2);
    for (std::size_t n = 0; n < values.size(); ++n) values[n] = double(n) * 10;
    writeBytes(file, encode<std::uint16_t>(values, ByteOrder::Big));
    VolumeRequest req;
    req.path = file;
    req.raw.dims = {4, 3, 2};
    req.raw.type = VoxelType::U16;
    req.raw.order = ByteOrder::Big;
    req.raw.spacing = {1, 1, 2};
    const auto g = openVolume(req);
    EXPECT_EQ(g->getName(), "density");
    EXPECT_EQ(g->activeVoxelCount(), openvdb::Index64(24));
    EXPECT_EQ(spacingOf(*g), (std::array<double, 3>{1, 1, 2}));
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(3, 2, 1)), 230.0f);
    EXPECT_EQ(cubeDomain(*g), openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(2, 1, 0)));

    req.spacing = std::array<double, 3>{0.5, 0.5, 0.5};  // the request's spacing wins
    EXPECT_EQ(spacingOf(*openVolume(req)), (std::array<double, 3>{0.5, 0.5, 0.5}));
}

// 136 x 130 x 264 floats (partial leaves along every axis): a constant
// 128^3 corner (one tile once merged), constant 8^3 blocks, +0 and -0 apart,
// and a ramp, so every kind of node meets slab boundaries.
std::vector<double> slabTestValues(const std::array<long long, 3>& d)
{
    std::vector<double> v(std::size_t(d[0] * d[1] * d[2]));
    for (long long z = 0; z < d[2]; ++z)
        for (long long y = 0; y < d[1]; ++y)
            for (long long x = 0; x < d[0]; ++x) {
                double f = 0.5 * double(x) + 0.25 * double(y) - 0.125 * double(z);
                if (x < 128 && y < 128 && z < 128)
                    f = 3.0;
                else if (z >= 200 && z < 216 && x < 64)
                    f = (x / 8) % 2 ? 0.0 : -0.0;
                else if (z >= 240)
                    f = 7.0 + double((x / 8 + y / 8 + z / 8) % 3);
                v[std::size_t((z * d[1] + y) * d[0] + x)] = f;
            }
    return v;
}

// An uncompressed raw file is read a slab at a time (VolumeRequest::slabBytes)
// and merged: the grid is the whole read's, node for node, bit for bit.
TEST(OpenVolume, ARawFileReadInSlabsIsTheGridOfTheWholeRead)
{
    const fs::path file = scratchDir() / "slabs.raw";
    const std::array<long long, 3> dims{136, 130, 264};
    writeBytes(file, encode<float>(slabTestValues(dims), ByteOrder::Little));
    VolumeRequest req;
    req.path = file;
    req.raw.dims = dims;
    req.raw.type = VoxelType::F32;
    req.raw.spacing = {0.5, 0.5, 1.25};
    RawLayout layout = req.raw;
    ASSERT_TRUE(isPlainRaw(file, layout));
    const openvdb::FloatGrid::Ptr whole = makeDensityGrid(readRaw(file, layout));
    ASSERT_GT(whole->tree().activeTileCount(), 0u);
    for (std::size_t bytes :
         {std::size_t(1), std::size_t(1200000), std::size_t(3000000), std::size_t(64) << 20}) {
        SCOPED_TRACE(bytes);
        req.slabBytes = bytes;  // 8, 16, 40 and all 264 slices a slab
        expectSameTree(*openVolume(req), *whole);
    }
}

TEST(OpenVolume, NonFiniteVoxelsOfARawFileReadInSlabsAreCountedOverTheWholeFile)
{
    const fs::path file = scratchDir() / "nan.raw";
    const std::array<long long, 3> dims{20, 12, 40};
    std::vector<double> v(std::size_t(dims[0] * dims[1] * dims[2]), 1.0);
    v[std::size_t((17 * 12 + 3) * 20 + 5)] = std::nan("");
    v[std::size_t((33 * 12 + 0) * 20 + 0)] = std::numeric_limits<double>::infinity();
    v[std::size_t((39 * 12 + 11) * 20 + 19)] = std::nan("");
    writeBytes(file, encode<float>(v, ByteOrder::Little));
    VolumeRequest req;
    req.path = file;
    req.raw.dims = dims;
    req.raw.type = VoxelType::F32;
    req.slabBytes = 1;  // 8 slices a slab
    std::string wholeMessage;
    try {
        readRaw(file, req.raw);
    } catch (const Error& e) {
        wholeMessage = e.what();
    }
    ASSERT_NE(wholeMessage.find("3 NaN/Inf voxels, the first at (5,3,17)"), std::string::npos)
        << wholeMessage;
    try {
        openVolume(req);
        ADD_FAILURE() << "NaN voxels were not refused";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), wholeMessage);
    }
    req.replaceNonFinite = -2.0f;
    const auto replaced = openVolume(req);
    EXPECT_EQ(replaced->tree().getValue(openvdb::Coord(5, 3, 17)), -2.0f);
    EXPECT_EQ(replaced->background(), -2.0f);  // the minimum, a replaced voxel's
    expectSameTree(*replaced, *makeDensityGrid(readRaw(file, req.raw, -2.0f)));
}

// The same for raw-encoded NRRD, attached (the header in front) and
// detached (a data file beside it), with its spacings; a NaN is
// refused with the whole read's message.
TEST(OpenVolume, ARawEncodedNrrdReadInSlabsIsTheGridOfTheWholeRead)
{
    const fs::path dir = scratchDir();
    const std::array<long long, 3> dims{136, 130, 264};
    std::vector<double> values = slabTestValues(dims);
    const ByteVec data = encode<float>(values, ByteOrder::Little);
    const std::string head = "NRRD0004\ntype: float\ndimension: 3\nsizes: 136 130 264\nendian: little\n"
                             "encoding: raw\nspacings: 0.5 0.75 2\n";
    ByteVec attached(head.begin(), head.end());
    attached.push_back('\n');
    attached.insert(attached.end(), data.begin(), data.end());
    writeBytes(dir / "a.nrrd", attached);
    writeText(dir / "d.nhdr", head + "data file: d.raw\n");
    writeBytes(dir / "d.raw", data);
    for (const char* name : {"a.nrrd", "d.nhdr"}) {
        SCOPED_TRACE(name);
        VolumeRequest req;
        req.path = dir / name;
        req.slabBytes = 1;  // 8 slices a slab
        ASSERT_TRUE(nrrdRawData(req.path));
        expectSameTree(*openVolume(req), *makeDensityGrid(readNrrd(req.path)));
    }
    values[std::size_t((100 * 130 + 7) * 136 + 9)] = std::nan("");
    writeBytes(dir / "d.raw", encode<float>(values, ByteOrder::Little));
    std::string wholeMessage;
    try {
        readNrrd(dir / "d.nhdr");
    } catch (const Error& e) {
        wholeMessage = e.what();
    }
    ASSERT_NE(wholeMessage.find("1 NaN/Inf voxel, the first at (9,7,100)"), std::string::npos)
        << wholeMessage;
    VolumeRequest req;
    req.path = dir / "d.nhdr";
    req.slabBytes = 1;
    try {
        openVolume(req);
        ADD_FAILURE() << "a NaN voxel was not refused";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), wholeMessage);
    }
}

TEST(OpenVolume, RawNeedsDimsUnlessTheNameSaysThem)
{
    const fs::path dir = scratchDir();
    writeBytes(dir / "plain.raw", ByteVec(8, 1));
    VolumeRequest req;
    req.path = dir / "plain.raw";
    expectError([&] { openVolume(req); }, {"plain.raw", "dims"});

    writeBytes(dir / "blob_2x2x3_uint16.raw",
               encode<std::uint16_t>(std::vector<double>(12, 300), ByteOrder::Little));
    req.path = dir / "blob_2x2x3_uint16.raw";
    const auto g = openVolume(req);
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(),
              openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(1, 1, 2)));
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(1, 1, 2)), 300.0f);

    const auto layout = rawLayoutFromName("hydrogen_atom_128x128x128_uint8.raw");
    ASSERT_TRUE(layout.has_value());
    EXPECT_EQ(layout->dims, (std::array<long long, 3>{128, 128, 128}));
    EXPECT_EQ(layout->type, VoxelType::U8);
    EXPECT_EQ(rawLayoutFromName("x_64x64x64_float32.raw.gz")->type, VoxelType::F32);
    EXPECT_FALSE(rawLayoutFromName("x_64x64_float32.raw").has_value());
    EXPECT_FALSE(rawLayoutFromName("x_4x4x4_quux.raw").has_value());
}

TEST(OpenVolume, NrrdStanfordAndUnknownFormat)
{
    const fs::path dir = scratchDir();
    writeText(dir / "a.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 1\nspacings: 3 4 5\n"
                              "encoding: raw\n\n\x07\x09");
    VolumeRequest req;
    req.path = dir / "a.nrrd";
    auto g = openVolume(req);
    EXPECT_EQ(spacingOf(*g), (std::array<double, 3>{3, 4, 5}));
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(1, 0, 0)), 9.0f);

    for (int n = 1; n <= 3; ++n)
        writeBytes(dir / ("S." + std::to_string(n)), encode<std::uint16_t>({1, 2, 3, 4}, ByteOrder::Big));
    req = {};
    req.path = dir / "S";
    req.stanford.width = 2;
    req.stanford.height = 2;
    g = openVolume(req);
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(),
              openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(1, 1, 2)));
    EXPECT_EQ(spacingOf(*g), (std::array<double, 3>{1, 1, 2}));

    req.format = "pgm";
    expectError([&] { openVolume(req); },
                {"pgm", "raw, stanford, nrrd, tiff, vdb, dicom, nifti, mha, vti, vtk"});
}

TEST(OpenVolume, VdbRefusesSpacingAndKeepsItsTransform)
{
    const fs::path file = scratchDir() / "v.vdb";
    initOpenVDB();
    auto grid = openvdb::DoubleGrid::create(0.0);
    grid->setName("rho");
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.25));
    grid->tree().setValue(openvdb::Coord(1, 2, 3), 4.5);
    openvdb::io::File(file.string()).write({grid});
    VolumeRequest req;
    req.path = file;
    const auto g = openVolume(req);
    EXPECT_EQ(g->getName(), "density");
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(1, 2, 3)), 4.5f);
    EXPECT_DOUBLE_EQ(g->voxelSize()[0], 0.25);
    req.spacing = std::array<double, 3>{1, 1, 1};
    expectError([&] { openVolume(req); }, {"v.vdb", "transform"});
}

TEST(OpenVolume, HelpNamesEveryFormat)
{
    const std::string help = volumeFormatsHelp();
    for (const char* word : {"raw", "stanford", "nrrd", "tiff", "vdb", ".nhdr", "--replace-nonfinite", "u16",
                             "mha", ".mhd", "vti", "vtk"})
        EXPECT_NE(help.find(word), std::string::npos) << word;
}

// An oblique MetaImage: its TransformMatrix, spacing and offset are the grid's
// index → world map, and a forced --format reads a misnamed file.
TEST(OpenVolume, ObliqueMetaImageBecomesTheGridTransform)
{
    const fs::path dir = scratchDir();
    const double c = 0.6, s = 0.8;  // a rotation about z
    writeText(dir / "o.data", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementSpacing = 1 2 3\n"
                              "Offset = 10 20 30\nTransformMatrix = 0.6 0.8 0 -0.8 0.6 0 0 0 1\n"
                              "ElementDataFile = LOCAL\n\x01\x02\x03\x04\x05\x06\x07\x08");
    VolumeRequest req;
    req.path = dir / "o.data";
    expectError([&] { openVolume(req); }, {"o.data", "cannot tell the volume format"});
    req.format = "mha";
    const auto g = openVolume(req);
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(1, 1, 1)), 8.0f);
    const openvdb::Vec3d w = g->indexToWorld(openvdb::Vec3d(1, 1, 1));
    // origin + 1 * 1 * (c, s, 0) + 1 * 2 * (-s, c, 0) + 1 * 3 * (0, 0, 1)
    EXPECT_NEAR(w.x(), 10 + c - 2 * s, 1e-12);
    EXPECT_NEAR(w.y(), 20 + s + 2 * c, 1e-12);
    EXPECT_NEAR(w.z(), 33, 1e-12);
    const openvdb::Vec3d i = g->worldToIndex(w);
    EXPECT_NEAR((i - openvdb::Vec3d(1, 1, 1)).length(), 0, 1e-12);
    EXPECT_NEAR(spacingOf(*g)[1], 2, 1e-12);
    EXPECT_NE(describeTransform(*g).find("j step (-1.6, 1.2, 0)"), std::string::npos)
        << describeTransform(*g);
    // --spacing replaces the spacing and keeps the directions.
    req.spacing = std::array<double, 3>{1, 1, 1};
    const auto h = openVolume(req);
    const openvdb::Vec3d wj = h->indexToWorld(openvdb::Vec3d(0, 1, 0));
    EXPECT_NEAR(wj.x(), 10 - s, 1e-12);
    EXPECT_NEAR(wj.y(), 20 + c, 1e-12);
}

TEST(OpenVolume, RealDatasetsThroughOneEntryPoint)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    VolumeRequest req;
    req.path = dir / "CThead" / "CThead";
    const auto t0 = std::chrono::steady_clock::now();
    auto g = openVolume(req);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ timing ] CThead opened as a density grid (read + makeDensityGrid) in %.1f ms\n", ms);
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(),
              openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(255, 255, 112)));
    EXPECT_EQ(spacingOf(*g), (std::array<double, 3>{1, 1, 2}));
    EXPECT_EQ(activeRange(*g), std::make_pair(0.0f, 3272.0f));

    req = {};
    req.path = dir / "hydrogenAtom" / "hydrogen_atom_128x128x128_uint8.raw";  // dims from the name
    g = openVolume(req);
    EXPECT_EQ(g->activeVoxelCount(), openvdb::Index64(128) * 128 * 128);
    EXPECT_EQ(activeRange(*g).second, 250.0f);

    req = {};
    req.path = dir / "nucleon" / "nucleon.nrrd";
    EXPECT_EQ(openVolume(req)->activeVoxelCount(), openvdb::Index64(41) * 41 * 41);

    req = {};
    req.path = dir / "mha" / "HeadMRVolume.mhd";
    g = openVolume(req);
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(),
              openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(47, 61, 41)));
    EXPECT_EQ(spacingOf(*g), (std::array<double, 3>{4, 4, 4}));

    EXPECT_EQ(volumeFormatFor(dir / "dicom_ct"), "dicom");          // a directory of DICOM files
    EXPECT_EQ(volumeFormatFor(dir / "dicom_ct" / "I10"), "dicom");  // one file, by its DICM magic
    req = {};
    req.path = dir / "dicom_ct" / "I10";
    g = openVolume(req);
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(),
              openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(511, 511, 27)));
    EXPECT_EQ(activeRange(*g), std::make_pair(-1024.0f, 782.0f));
    req.series = "7";
    expectError([&] { openVolume(req); }, {"no series '7'", "STD BRAIN 5MM"});
    req.series.clear();
    req.path = dir / "nucleon" / "nucleon.nrrd";
    req.series = "0";
    expectError([&] { openVolume(req); }, {"--series picks a DICOM series"});

    req = {};
    req.path = dir / "nifti" / "MNI152_2009_template.nii.gz";
    g = openVolume(req);
    EXPECT_EQ(g->indexToWorld(openvdb::Vec3d(0, 0, 0)), openvdb::Vec3d(-96, -132, -78));
    EXPECT_EQ(activeRange(*g), std::make_pair(0.0f, 1570.0f));
    req.frame = 1;
    expectError([&] { openVolume(req); }, {"MNI152", "frame 1 is out of range", "1 volume"});

    req = {};
    req.path = dir / "vti" / "headsq.vti";
    g = openVolume(req);
    EXPECT_EQ(activeRange(*g), std::make_pair(0.0f, 4095.0f));
    EXPECT_EQ(g->indexToWorld(openvdb::Vec3d(0, 0, 0)), openvdb::Vec3d(0, 0, 1));

    req = {};
    req.path = dir / "vdb" / "sphere.vdb";
    EXPECT_GT(openVolume(req)->activeVoxelCount(), 1000u);
}

}  // namespace
}  // namespace isocut
