#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/stanford_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

double valueAt(int i, int j, int k)
{
    return double((i * 31 + j * 17 + k * 1009) % 4096);
}

// prefix.1 .. prefix.n, each w x h big-endian u16 with valueAt.
void writeSlices(const fs::path& prefix, int w, int h, std::initializer_list<int> numbers)
{
    for (int n : numbers) {
        std::vector<double> v;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) v.push_back(valueAt(i, j, n - 1));
        writeBytes(stanfordSlicePath(prefix, n), encode<std::uint16_t>(v, ByteOrder::Big));
    }
}

TEST(StanfordReader, CountsSlicesAndReadsBigEndian)
{
    const fs::path prefix = scratchDir() / "head";
    writeSlices(prefix, 6, 5, {1, 2, 3, 4});
    StanfordLayout layout;
    layout.width = 6;
    layout.height = 5;
    const DenseVolume v = readStanford(prefix, layout);
    EXPECT_EQ(v.dims, (std::array<int, 3>{6, 5, 4}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 2}));  // the archive's 1:1:2
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 6; ++i) ASSERT_EQ(v.at(i, j, k), float(valueAt(i, j, k)));
}

TEST(StanfordReader, GivenSliceCountAndSpacing)
{
    const fs::path prefix = scratchDir() / "s";
    writeSlices(prefix, 3, 2, {1, 2, 3});
    StanfordLayout layout;
    layout.width = 3;
    layout.height = 2;
    layout.slices = 2;
    layout.spacing = {0.5, 0.5, 1.5};
    const DenseVolume v = readStanford(prefix, layout);
    EXPECT_EQ(v.dims[2], 2);
    EXPECT_EQ(v.spacing, layout.spacing);
    EXPECT_EQ(v.at(2, 1, 1), float(valueAt(2, 1, 1)));
}

TEST(StanfordReader, GapInTheSetNamesTheFirstMissingFile)
{
    const fs::path prefix = scratchDir() / "gap";
    writeSlices(prefix, 2, 2, {1, 2, 3, 5});
    StanfordLayout layout;
    layout.width = layout.height = 2;
    expectError([&] { readStanford(prefix, layout); }, {"gap.4", "gap.5"});
    layout.slices = 5;  // stated count: the same first missing file
    expectError([&] { readStanford(prefix, layout); }, {"gap.4"});
}

TEST(StanfordReader, NoFirstSlice)
{
    const fs::path prefix = scratchDir() / "none";
    expectError([&] { readStanford(prefix); }, {"none.1", "no such file"});
}

TEST(StanfordReader, WrongSizedSliceNamesFileAndBothByteCounts)
{
    const fs::path prefix = scratchDir() / "odd";
    writeSlices(prefix, 4, 4, {1, 2});
    writeBytes(stanfordSlicePath(prefix, 3), ByteVec(30, 0));
    StanfordLayout layout;
    layout.width = layout.height = 4;
    expectError([&] { readStanford(prefix, layout); }, {"odd.3", "30 bytes", "32 bytes"});
}

TEST(StanfordReader, PrefixFromPathForms)
{
    const fs::path dir = scratchDir();
    writeSlices(dir / "CT", 2, 2, {1, 2});
    EXPECT_EQ(stanfordPrefix(dir / "CT"), dir / "CT");
    EXPECT_EQ(stanfordPrefix(fs::path((dir / "CT").string() + ".*")), dir / "CT");
    EXPECT_EQ(stanfordPrefix(dir / "CT.2"), dir / "CT");
    EXPECT_FALSE(stanfordPrefix(dir / "MR").has_value());
    EXPECT_FALSE(stanfordPrefix(dir / "CT.raw").has_value());
}

TEST(StanfordReader, RealCTheadAndItsReadTime)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const auto t0 = std::chrono::steady_clock::now();
    const DenseVolume v = readStanford(dir / "CThead" / "CThead");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ timing ] CThead 256x256x113 read in %.1f ms\n", seconds * 1e3);
    EXPECT_EQ(v.dims, (std::array<int, 3>{256, 256, 113}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 2}));
    const auto r = valueRange(v);
    EXPECT_EQ(r.min, 0.0f);
    EXPECT_EQ(r.max, 3272.0f);
}

TEST(StanfordReader, RealMRbrain)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const DenseVolume v = readStanford(dir / "MRbrain" / "MRbrain");
    EXPECT_EQ(v.dims, (std::array<int, 3>{256, 256, 109}));
    const auto r = valueRange(v);
    EXPECT_EQ(r.min, 1026.0f);
    EXPECT_EQ(r.max, 5119.0f);
}

}  // namespace
}  // namespace isocut
