#include "util/memory_reserve.h"

#include "util/error.h"

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <new>
#include <string>

namespace isocut {
namespace {

struct Block {
    void* p = nullptr;
    std::size_t bytes = 0;
};

std::mutex reserveMutex;
Block reserve;

void release()
{
    std::lock_guard lock(reserveMutex);
    if (reserve.p) munmap(reserve.p, reserve.bytes);
    reserve = {};
}

// operator new calls this when it cannot allocate. Throwing here makes that
// allocation fail as it would have; only the room for what follows is new.
void onAllocationFailure()
{
    release();
    throw std::bad_alloc();
}

}  // namespace

bool holdMemoryReserve(std::size_t bytes)
{
    std::set_new_handler(onAllocationFailure);
    std::lock_guard lock(reserveMutex);
    if (reserve.p) return true;
    // A private writable mapping counts against ulimit -v and, without
    // overcommit, against the commit limit, as the allocations it stands in
    // for do; untouched, it takes no RAM.
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return false;
    reserve = {p, bytes};
    return true;
}

bool memoryReserveHeld()
{
    std::lock_guard lock(reserveMutex);
    return reserve.p != nullptr;
}

void requireAddressSpace(std::size_t bytes, const std::string& what)
{
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
    unsigned long long pages = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
        std::fclose(f);
    }
    if (pages == 0) return;
    const double mb = 1024.0 * 1024.0;
    const double used = double(pages) * double(sysconf(_SC_PAGESIZE)), cap = double(limit.rlim_cur);
    const double slack = 16 * mb;
    if (used + double(bytes) + slack <= cap) return;
    const auto inMb = [&](double b) { return std::to_string(static_cast<long long>(b / mb + 0.5)) + " MB"; };
    throw Error("out of memory: " + what + " needs about " + inMb(double(bytes)) +
                " more, and the address-space limit (ulimit -v) of " + inMb(cap) + " leaves " +
                inMb(used < cap ? cap - used : 0.0));
}

}  // namespace isocut
