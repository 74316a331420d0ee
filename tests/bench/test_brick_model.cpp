// The bricks suite in quick mode: a row per volume, brick count and balance, every
// merged buffer identical to the whole volume's, the bricks' hits adding up,
// and a model that is a finite time.
#include "bench/suite.h"
#include "support/test_support.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <algorithm>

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
    // Two volumes × (1 brick; 2, 3 and 4 bricks as slabs by work and by
    // memory; 4 as a grid by both).
    ASSERT_EQ(t.rows.size(), 18u);
    const auto col = [&](const std::string& name) {
        const auto it = std::find(t.columns.begin(), t.columns.end(), name);
        EXPECT_NE(it, t.columns.end()) << name;
        return std::size_t(it - t.columns.begin());
    };
    int grids = 0;
    for (const auto& row : t.rows) {
        ASSERT_EQ(row.size(), t.columns.size());
        const std::string shape = row[col("shape")].text;  // "nx×ny×nz"
        const std::string what =
            row[0].text + " " + row[1].text + " " + shape + " " + row[col("balance")].text;
        EXPECT_EQ(row[col("identical")].text, "yes") << what;
        EXPECT_GT(row[col("model ms")].value.value_or(0), 0) << what;
        EXPECT_GE(row[col("bricks' sum ms")].value.value_or(0),
                  row[col("slowest brick ms")].value.value_or(0));
        // The bricks hold at least the whole volume between them.
        EXPECT_GE(row[col("bricks' memory")].value.value_or(0), 0.999) << what;
        EXPECT_GE(row[col("largest / (1/N)")].value.value_or(0), 0.999) << what;
        // A brick's flat bits cover its own cubes (and its ghosts', whole
        // leaves of them: most of these small stand-ins), under the whole
        // volume's once there are bricks to share.
        const double bits = row[col("largest flat bits / whole's")].value.value_or(-1);
        if (row[1].text == "1")
            EXPECT_DOUBLE_EQ(bits, 1.0) << what;
        else
            EXPECT_LT(bits, 0.95) << what;
        int dims[3] = {0, 0, 0};
        std::size_t at = 0;
        for (int a = 0; a < 3; ++a) {
            const std::size_t next = shape.find("×", at);
            dims[a] = std::stoi(shape.substr(at, next - at));
            at = next == std::string::npos ? next : next + std::string("×").size();
        }
        EXPECT_EQ(dims[0] * dims[1] * dims[2], int(row[1].value.value_or(0))) << what;
        if (std::count(dims, dims + 3, 1) < 2) ++grids;
    }
    EXPECT_EQ(grids, 4) << "4 bricks of each stand-in come as a grid too, by work and by memory";
    EXPECT_EQ(t.rows[0][col("sent bytes/pixel")].value.value_or(-1), 0) << "one brick sends nothing";
    EXPECT_EQ(t.rows[1][col("balance")].text, "work");
    EXPECT_EQ(t.rows[2][col("balance")].text, "memory");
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
    const auto mpirun = [&](const std::vector<std::string>& suite) {
        std::vector<std::string> args{"--quick", "--results", (dir / "results").string()};
        args.insert(args.end(), suite.begin(), suite.end());
        return testing::runMpi(2, "isocut-bench", args);
    };
    const auto r = mpirun({"distributed"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("mpirun -np 2: the cast over the ranks"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bricks as a grid by work"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| yes |"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("| NO |"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "results" / "distributed.csv"));
    const auto byMemory = mpirun({"distributed", "--balance", "memory"});
    ASSERT_EQ(byMemory.exitCode, 0) << byMemory.out << byMemory.err;
    EXPECT_NE(byMemory.out.find("bricks as a grid by memory"), std::string::npos) << byMemory.out;
    EXPECT_NE(byMemory.out.find("| yes |"), std::string::npos) << byMemory.out;
    EXPECT_EQ(byMemory.out.find("| NO |"), std::string::npos) << byMemory.out;
    const auto other = mpirun({"table1"});
    EXPECT_NE(other.exitCode, 0);
    EXPECT_NE(other.err.find("only the distributed suite"), std::string::npos) << other.err;
    std::filesystem::remove_all(dir);
}

// rank-memory runs mpirun -np N isocut-render itself: both reads of the
// level set give one process's buffer, and each row says what it measured.
TEST(MpiRender, TheRankMemorySuiteMeasuresBothReads)
{
    const std::filesystem::path dir = testing::scratchDir();
    const auto r =
        testing::runApp("isocut-bench", {"--quick", "--results", (dir / "results").string(), "rank-memory"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("| 2 | 1x1x2 | box read |"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| 2 | 1x1x2 | OpenVDB clip |"), std::string::npos) << r.out;
    // The bound on peak RSS, where RSS means what it does: ASan's
    // quarantine keeps freed memory resident (a rank whose balanced brick
    // differs from its first read holds both) and pads every allocation.
    if (!testing::kUnderSanitizer) EXPECT_NE(r.out.find("| 2 of 2 |"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("| NO |"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "results" / "rank_memory.csv"));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace isocut
