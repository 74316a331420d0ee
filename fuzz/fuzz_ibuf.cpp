// The .ibuf loader: the input is the file. A buffer that loads satisfies
// HitBuffer's invariants (the loader checks them; here they are checked again
// from outside) and saves to a file that loads back to the same bytes.
#include "fuzz_support.h"
#include "hitbuffer/ibuf_file.h"

#include <cmath>

using namespace isocut;

// ISOCUT_FUZZ_WRITE_SEEDS=DIR writes the committed seeds (small valid files)
// into DIR and exits: how fuzz/corpus/ibuf/ was made.
extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    const char* dir = std::getenv("ISOCUT_FUZZ_WRITE_SEEDS");
    if (!dir) return 0;
    HitChannels a;
    a.offsets = {0, 2, 2, 3, 3};
    a.depth = {0.5f, 2.0f, INFINITY};
    a.intensity = {10, 200, 255};
    saveHitBuffer(std::filesystem::path(dir) / "intensity_2x2.ibuf",
                  HitBuffer(2, 2, HitLayout{std::uint32_t(Channel::Intensity)}, a), 7);
    HitChannels b = a;
    b.normal = {0x12345678u, 0u, 0xffffffffu};
    b.surfaceKind = {packSurfaceKind(0, Crossing::Enter), packSurfaceKind(1, Crossing::Exit),
                     packSurfaceKind(63, Crossing::Touch)};
    b.texture = {0, 65535, 100};
    saveHitBuffer(std::filesystem::path(dir) / "all_channels_4x1.ibuf",
                  HitBuffer(4, 1, HitLayout{kAllChannels}, b, 5, 2), 99);
    std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const auto path = fuzz::writeFile("in.ibuf", data, size);
    fuzz::expectOnlyErrors([&] {
        const HitBuffer b = loadHitBuffer(path);
        const auto offsets = b.offsets();
        ISOCUT_FUZZ_CHECK(offsets.size() == b.pixelCount() + 1);
        ISOCUT_FUZZ_CHECK(offsets[0] == 0 && offsets.back() == b.hitCount());
        for (std::size_t p = 0; p < b.pixelCount(); ++p) {
            ISOCUT_FUZZ_CHECK(b.begin(p) <= b.end(p));
            for (std::uint32_t i = b.begin(p); i < b.end(p); ++i) {
                ISOCUT_FUZZ_CHECK(!std::isnan(b.depth()[i]));
                if (i > b.begin(p)) ISOCUT_FUZZ_CHECK(b.depth()[i - 1] <= b.depth()[i]);
                (void)b.hit(i);
            }
        }
        const auto again = fuzz::scratch() / "again.ibuf";
        saveHitBuffer(again, b, 42);
        const HitBuffer c = loadHitBuffer(again, 42);
        ISOCUT_FUZZ_CHECK(c.hitCount() == b.hitCount() && c.pixelCount() == b.pixelCount());
        ISOCUT_FUZZ_CHECK(std::equal(c.depth().begin(), c.depth().end(), b.depth().begin()));
    });
    return 0;
}
