#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/vtk_legacy_reader.h"

#include <gtest/gtest.h>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

const std::string kHead = "# vtk DataFile Version 3.0\nsome title\n";

std::vector<double> ramp()
{
    std::vector<double> v(24);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = double(i) * 5 - 40;
    return v;
}

TEST(VtkLegacyReader, BinaryIsBigEndianWithGeometry)
{
    const fs::path file = scratchDir() / "a.vtk";
    const std::string h = kHead +
                          "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nORIGIN -1 2 3.5\n"
                          "SPACING 0.5 1 2\nPOINT_DATA 24\nSCALARS density short 1\nLOOKUP_TABLE default\n";
    writeBytes(file, concat(ByteVec(h.begin(), h.end()), encode<std::int16_t>(ramp(), ByteOrder::Big)));
    const DenseVolume v = readVtkLegacy(file);
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    for (std::size_t n = 0; n < 24; ++n) ASSERT_EQ(v.values[n], float(ramp()[n])) << n;
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 1, 2}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{-1, 2, 3.5}));
}

TEST(VtkLegacyReader, AsciiWithoutLookupTable)
{
    const fs::path file = scratchDir() / "b.vtk";
    std::string values;
    for (double x : ramp()) values += std::to_string(x) + (values.size() % 3 ? "\n" : " ");
    writeText(file, kHead +
                        "ASCII\n\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nASPECT_RATIO 1 1 3\n"
                        "POINT_DATA 24\nSCALARS s float\n" +
                        values);
    const DenseVolume v = readVtkLegacy(file);
    for (std::size_t n = 0; n < 24; ++n) ASSERT_EQ(v.values[n], float(ramp()[n])) << n;
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 3}));
}

TEST(VtkLegacyReader, BadInputIsRefusedByName)
{
    const fs::path dir = scratchDir();
    const std::string sp = "DATASET STRUCTURED_POINTS\n";
    // Truncated binary data: both byte counts.
    const std::string h = kHead + "BINARY\n" + sp + "DIMENSIONS 4 3 2\nPOINT_DATA 24\nSCALARS s short\n";
    writeBytes(dir / "t.vtk", concat(ByteVec(h.begin(), h.end()), ByteVec(47, 0)));
    expectError([&] { readVtkLegacy(dir / "t.vtk"); }, {"t.vtk", "47", "48"});
    writeText(dir / "z.vtk", kHead + "ASCII\n" + sp + "DIMENSIONS 4 0 2\n");
    expectError([&] { readVtkLegacy(dir / "z.vtk"); }, {"z.vtk:5", "DIMENSIONS", "at least 1"});
    writeText(dir / "w.vtk",
              kHead + "ASCII\n" + sp + "DIMENSIONS 1 1 1\nPOINT_DATA 1\nSCALARS s vtkIdType\n0\n");
    expectError([&] { readVtkLegacy(dir / "w.vtk"); }, {"w.vtk:7", "'vtkIdType' is not read"});
    writeText(dir / "n.vtk", kHead + "ASCII\n" + sp + "DIMENSIONS 2 2 2\nPOINT_DATA 7\nSCALARS s float\n");
    expectError([&] { readVtkLegacy(dir / "n.vtk"); }, {"n.vtk", "POINT_DATA 7", "8 points"});
    writeText(dir / "f.vtk",
              kHead + "ASCII\n" + sp + "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS s float\n1 2 3\n");
    expectError([&] { readVtkLegacy(dir / "f.vtk"); }, {"f.vtk", "ascii value 4 of 8"});
    writeText(dir / "g.vtk", kHead + "ASCII\nDATASET RECTILINEAR_GRID\n");
    expectError([&] { readVtkLegacy(dir / "g.vtk"); }, {"g.vtk:4", "only STRUCTURED_POINTS"});
    writeText(dir / "x.vtk", "hello\n");
    expectError([&] { readVtkLegacy(dir / "x.vtk"); }, {"x.vtk", "not a legacy VTK file"});
    writeText(dir / "s.vtk", kHead + "ASCII\n" + sp + "DIMENSIONS 2 2 2\nSPACING 1 0 1\nPOINT_DATA 8\n");
    expectError([&] { readVtkLegacy(dir / "s.vtk"); }, {"s.vtk", "spacing y"});
}

}  // namespace
}  // namespace isocut
