// The cast suite in quick mode: every table filled, and what the bounds must
// do whatever the timing: never more traversal steps per ray than the cast
// from the box (the counts are the two casts' own statistics). That the hits
// are the same is tests/render/test_ray_bounds.cpp's. The tree-reads tables
// must find the dense copy's outputs identical. No timing is asserted.
#include "bench/suite.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace isocut {
namespace {

TEST(CastSpeedSuite, QuickRunFillsEveryTableAndTheBoundsNeverAddSteps)
{
    BenchOptions opt;
    opt.quick = true;
    opt.repeats = 1;
    const std::vector<Table> tables = runCastSpeed(opt);
    ASSERT_EQ(tables.size(), 4u);  // depth bounds, then tree reads, each at two sizes
    for (const Table& t : tables) {
        ASSERT_EQ(t.rows.size(), 12u) << t.name;  // three volumes × two traversals × image, buffer
        if (t.name.rfind("cast_tree_reads_", 0) == 0) {
            // The tree against its dense copy: a ratio, and the same outputs bit for bit.
            for (const auto& row : t.rows) {
                ASSERT_EQ(row.size(), t.columns.size());
                EXPECT_GT(row[5].value.value_or(0), 0) << t.name;
                EXPECT_EQ(row[6].text, "identical") << t.name << " " << row[0].text << " " << row[1].text;
                EXPECT_GT(row[7].value.value_or(0), 0) << t.name;  // the dense copy's MB
            }
            continue;
        }  // three volumes × two traversals × image, buffer
        for (const auto& row : t.rows) {
            ASSERT_EQ(row.size(), t.columns.size());
            EXPECT_GT(row[5].value.value_or(0), 0) << t.name;  // the speed-up is a number
            const std::string steps = row[6].text;             // "before → after"
            const auto arrow = steps.find(" → ");
            ASSERT_NE(arrow, std::string::npos) << steps;
            EXPECT_LE(std::stod(steps.substr(arrow + 5)), std::stod(steps.substr(0, arrow))) << steps;
        }
    }
}

}  // namespace
}  // namespace isocut
