#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "util/error.h"
#include "volume/density_grid.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace isocut;

TEST(ConvertedFile, RoundTripKeepsGridsAndMetadata)
{
    DenseVolume v;
    v.dims = {12, 10, 9};
    v.spacing = {1, 1, 2};
    v.values.resize(v.voxelCount());
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 12; ++i) v.at(i, j, k) = float(i + j + k);
    ConvertedVolume cv;
    cv.density = makeDensityGrid(v);
    const std::vector<float> Ts = {10.f, 5.5f};
    cv.masks = classifyTransverse(*cv.density, Ts);
    const auto dir = isocut::testing::scratchDir();
    writeConverted(dir / "out.vdb", cv, "test:ramp", "9.9.9");

    const ConvertedVolume back = readConverted(dir / "out.vdb");
    ASSERT_TRUE(back.density);
    ASSERT_EQ(back.masks.size(), 2u);
    EXPECT_EQ(back.thresholds(), Ts);
    EXPECT_EQ(back.density->activeVoxelCount(), v.voxelCount());
    EXPECT_EQ(back.density->voxelSize(), openvdb::Vec3d(1, 1, 2));
    for (int s = 0; s < 2; ++s) {
        EXPECT_EQ(back.masks[s]->activeVoxelCount(), cv.masks[s]->activeVoxelCount());
        EXPECT_TRUE(back.masks[s]->tree().hasSameTopology(cv.masks[s]->tree()));
        EXPECT_EQ(back.masks[s]->metaValue<std::string>("source"), "test:ramp");
        EXPECT_EQ(back.masks[s]->metaValue<std::string>("isocut_version"), "9.9.9");
        EXPECT_FLOAT_EQ(back.masks[s]->metaValue<float>("value_max"), 11 + 9 + 8);
    }
    EXPECT_EQ(back.density->metaValue<openvdb::Vec3d>("spacing"), openvdb::Vec3d(1, 1, 2));
}

TEST(ConvertedFile, RefusesMissingAndForeignFiles)
{
    const auto dir = isocut::testing::scratchDir();
    EXPECT_THROW(readConverted(dir / "nope.vdb"), Error);
    std::ofstream(dir / "junk.vdb") << "not a vdb file at all";
    try {
        readConverted(dir / "junk.vdb");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("junk.vdb"), std::string::npos) << e.what();
    }
}
