// The mesh-route suite in quick mode, as isocut-bench --quick mesh-route runs
// it: generated stand-ins, every table filled, every ratio a positive number,
// and the side-by-side pictures written. No timing is asserted.
#include "bench/suite.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace isocut {
namespace {

TEST(MeshRouteSuite, QuickRunFillsEveryTableAndWritesThePictures)
{
    BenchOptions opt;
    opt.quick = true;
    opt.volumesDir = testing::scratchDir();  // quick mode never reads it
    opt.picturesDir = testing::scratchDir() / "pictures";
    const std::vector<Table> tables = runMeshRoute(opt);
    ASSERT_EQ(tables.size(), 4u);
    EXPECT_EQ(tables[0].name, "mesh_route_frame");
    EXPECT_EQ(tables[0].rows.size(), 6u);  // three datasets × two sizes
    EXPECT_EQ(tables[1].rows.size(), 6u);
    EXPECT_EQ(tables[2].rows.size(), 3u);
    EXPECT_EQ(tables[3].rows.size(), 15u);
    for (const Table& t : tables)
        for (const auto& row : t.rows) {
            ASSERT_EQ(row.size(), t.columns.size()) << t.name;
            for (std::size_t c = 0; c < row.size(); ++c)
                if (row[c].value) {
                    EXPECT_TRUE(std::isfinite(*row[c].value) && *row[c].value >= 0)
                        << t.name << " " << t.columns[c];
                }
        }
    // cast / Embree shaded and the new cut's ratios are numbers.
    for (const auto& row : tables[0].rows) EXPECT_GT(row[5].value.value_or(0), 0);
    const auto col = [&](const Table& t, const std::string& name) {
        const auto it = std::find(t.columns.begin(), t.columns.end(), name);
        EXPECT_NE(it, t.columns.end()) << name;
        return std::size_t(it - t.columns.begin());
    };
    for (const auto& row : tables[1].rows) {
        EXPECT_GT(row[col(tables[1], "(clip + rebuild) / extract")].value.value_or(0), 0);
        EXPECT_GT(row[col(tables[1], "extract / (floor + depths)")].value.value_or(0), 0);
        EXPECT_GT(row[col(tables[1], "hits/pixel")].value.value_or(0), 0);
    }
    for (const char* name : {"CThead", "MRbrain", "hydrogen"})
        for (int size : {64, 128}) {
            const auto stem = std::string("mesh_route_") + name + "_" + std::to_string(size);
            EXPECT_TRUE(std::filesystem::exists(opt.picturesDir / (stem + ".png"))) << stem;
            EXPECT_TRUE(std::filesystem::exists(opt.picturesDir / (stem + "_cut.png"))) << stem;
        }
}

}  // namespace
}  // namespace isocut
