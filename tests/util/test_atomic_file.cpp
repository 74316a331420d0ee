#include "util/atomic_file.h"
#include "util/error.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>

namespace fs = std::filesystem;
using isocut::writeAtomically;

static std::string slurp(const fs::path& p)
{
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AtomicFile, WritesAndRenames)
{
    const fs::path dir = isocut::testing::scratchDir();
    const fs::path out = dir / "a.txt";
    writeAtomically(out, [](const fs::path& tmp) { std::ofstream(tmp) << "hello"; });
    EXPECT_EQ(slurp(out), "hello");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, FailureKeepsExistingFileAndLeavesNoTemporary)
{
    const fs::path dir = isocut::testing::scratchDir();
    const fs::path out = dir / "a.txt";
    std::ofstream(out) << "old";
    EXPECT_THROW(writeAtomically(out,
                                 [](const fs::path& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw isocut::Error("boom");
                                 }),
                 isocut::Error);
    EXPECT_EQ(slurp(out), "old");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, MissingDirectoryIsNamed)
{
    try {
        writeAtomically("/nonexistent-isocut-dir/x.vdb", [](const fs::path&) {});
        FAIL() << "expected an error";
    } catch (const isocut::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-isocut-dir"), std::string::npos);
    }
}
