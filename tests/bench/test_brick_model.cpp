// The bricks suite in quick mode: a row per volume and brick count, every
// merged buffer identical to the whole volume's, the bricks' hits adding up,
// and a model that is a finite time.
#include "bench/suite.h"
#include "support/test_support.h"
#include "util/error.h"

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
        EXPECT_GT(row[8].value.value_or(0), 0) << row[0].text;          // model ms
        EXPECT_GE(row[4].value.value_or(0), row[3].value.value_or(0));  // sum ≥ slowest
    }
    EXPECT_EQ(t.rows[0][6].value.value_or(-1), 0) << "one brick sends nothing";
}

TEST(DistributedBench, OutsideMpirunItSaysHowToRunIt)
{
    BenchOptions opt;
    opt.quick = true;
    try {
        runDistributed(opt);
        FAIL() << "ran without mpirun";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("mpirun -np"), std::string::npos) << e.what();
    }
}

// The same suite under mpirun, as a user runs it: rank 0 prints the table,
// the merged buffer is the one process's; any other suite is refused there.
TEST(MpiRender, TheDistributedSuiteRunsUnderMpirun)
{
    const std::filesystem::path dir = testing::scratchDir();
    const auto mpirun = [&](const std::string& suite) {
        return testing::runProgram("mpirun", {"-np", "2", "--oversubscribe", "--allow-run-as-root", "--mca",
                                              "btl_vader_single_copy_mechanism", "none",
                                              (testing::binDir() / "isocut-bench").string(), "--quick",
                                              "--results", (dir / "results").string(), suite});
    };
    const auto r = mpirun("distributed");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("mpirun -np 2: the cast over the ranks"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| yes |"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("| NO |"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "results" / "distributed.csv"));
    const auto other = mpirun("table1");
    EXPECT_NE(other.exitCode, 0);
    EXPECT_NE(other.err.find("only the distributed suite"), std::string::npos) << other.err;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace isocut
