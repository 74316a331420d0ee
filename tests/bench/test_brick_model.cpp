// The bricks suite in quick mode: a row per volume and brick count, every
// merged buffer identical to the whole volume's, the bricks' hits adding up,
// and a model that is a finite time.
#include "bench/suite.h"

#include <gtest/gtest.h>

namespace isocut {
namespace {

TEST(BrickModel, QuickRunMergesToTheWholeBufferForEveryCount)
{
    BenchOptions opt;
    opt.quick = true;
    opt.repeats = 1;
    const std::vector<Table> tables = runBricks(opt);
    ASSERT_EQ(tables.size(), 1u);
    const Table& t = tables.front();
    ASSERT_EQ(t.rows.size(), 6u);  // two volumes × 1, 2, 3 bricks
    for (const auto& row : t.rows) {
        ASSERT_EQ(row.size(), t.columns.size());
        EXPECT_EQ(row[10].text, "yes") << row[0].text << " " << row[1].text;
        EXPECT_GT(row[8].value.value_or(0), 0) << row[0].text;  // model ms
        EXPECT_GE(row[4].value.value_or(0), row[3].value.value_or(0));  // sum ≥ slowest
    }
    EXPECT_EQ(t.rows[0][6].value.value_or(-1), 0) << "one brick sends nothing";
}

}  // namespace
}  // namespace isocut
