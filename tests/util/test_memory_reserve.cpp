#include "support/test_support.h"
#include "util/error.h"
#include "util/memory_reserve.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <new>
#include <string>

using namespace isocut;

namespace {

// The process's size now, in bytes (/proc/self/statm's first field).
std::size_t processSize()
{
    unsigned long long pages = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
        std::fclose(f);
    }
    return std::size_t(pages) * std::size_t(sysconf(_SC_PAGESIZE));
}

// Lowers the soft address-space limit to the process's size plus `room`
// while it lives, and puts the old limit back.
class AddressSpaceLimit {
  public:
    explicit AddressSpaceLimit(std::size_t room)
    {
        getrlimit(RLIMIT_AS, &old_);
        rlimit lower = old_;
        lower.rlim_cur = processSize() + room;
        ok_ = setrlimit(RLIMIT_AS, &lower) == 0;
    }
    ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &old_); }
    bool ok() const { return ok_; }

  private:
    rlimit old_{};
    bool ok_ = false;
};

constexpr std::size_t kMB = std::size_t(1) << 20;

}  // namespace

TEST(MemoryReserve, RequireAddressSpaceRefusesWhatTheLimitCannotHoldAndSaysWhy)
{
    if (isocut::testing::kUnderSanitizer)
        GTEST_SKIP() << "needs the plain allocator and an address space the test can cap (test_support.h)";
    requireAddressSpace(std::size_t(1) << 40, "no limit");  // unlimited here: never refuses
    std::string message;
    {
        const AddressSpaceLimit limit(200 * kMB);
        ASSERT_TRUE(limit.ok());
        requireAddressSpace(50 * kMB, "a small brick");
        try {
            requireAddressSpace(400 * kMB, "a big brick");
        } catch (const Error& e) {
            message = e.what();
        }
    }
    EXPECT_NE(message.find("a big brick needs about 400 MB more"), std::string::npos) << message;
    EXPECT_NE(message.find("ulimit -v"), std::string::npos) << message;
}

// The first failed allocation gives the reserve back and still fails; what
// runs then (here a 16 MB allocation, as a destructor or a message would
// make) has the reserve's room, which it would not have had.
TEST(MemoryReserve, AFailedAllocationReleasesTheReserveForWhatFollows)
{
    if (isocut::testing::kUnderSanitizer)
        GTEST_SKIP() << "needs the plain allocator and an address space the test can cap (test_support.h)";
    ASSERT_TRUE(holdMemoryReserve(32 * kMB));
    ASSERT_TRUE(memoryReserveHeld());
    bool failed = false, followed = false;
    {
        const AddressSpaceLimit limit(8 * kMB);
        ASSERT_TRUE(limit.ok());
        try {
            auto big = std::make_unique<char[]>(256 * kMB);
            big[0] = 1;
        } catch (const std::bad_alloc&) {
            failed = true;
            EXPECT_FALSE(memoryReserveHeld());
            auto after = std::make_unique<char[]>(16 * kMB);  // fits only in the reserve's room
            after[16 * kMB - 1] = 1;
            followed = true;
        }
    }
    EXPECT_TRUE(failed);
    EXPECT_TRUE(followed);
    EXPECT_TRUE(holdMemoryReserve(32 * kMB));  // held again for what comes next
    EXPECT_TRUE(memoryReserveHeld());
}
