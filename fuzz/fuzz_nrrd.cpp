// The NRRD reader: the whole input is a .nrrd file (header and attached data,
// or a header naming a detached data file; a second file data.raw holds the
// input's tail so "data file: data.raw" headers find something).
#include "fuzz_support.h"
#include "volume/nrrd_reader.h"

#include <cmath>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const auto header = fuzz::writeFile("v.nrrd", data, size);
    fuzz::writeFile("data.raw", data + size / 2, size - size / 2);
    fuzz::expectOnlyErrors([&] {
        const NrrdHeader h = readNrrdHeader(header);
        for (int a = 0; a < 3; ++a) ISOCUT_FUZZ_CHECK(h.sizes[a] >= 1);
    });
    fuzz::expectOnlyErrors([&] {
        const DenseVolume v = readNrrd(header);
        ISOCUT_FUZZ_CHECK(v.values.size() == v.voxelCount());
        for (float x : v.values)
            ISOCUT_FUZZ_CHECK(std::isfinite(x));  // non-finite is an error unless replaced
    });
    return 0;
}
