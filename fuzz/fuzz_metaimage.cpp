// The MetaImage reader: the whole input is a .mha file (header and LOCAL data,
// or a header naming a detached data file; data.raw and data.zraw hold the
// input's tail so "ElementDataFile = data.raw" headers find something).
#include "fuzz_support.h"
#include "volume/metaimage_reader.h"

#include <cmath>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const auto header = fuzz::writeFile("v.mha", data, size);
    fuzz::writeFile("data.raw", data + size / 2, size - size / 2);
    fuzz::writeFile("data.zraw", data + size / 2, size - size / 2);
    fuzz::expectOnlyErrors([&] {
        const DenseVolume v = readMetaImage(header);
        ISOCUT_FUZZ_CHECK(v.values.size() == v.voxelCount());
        for (int a = 0; a < 3; ++a) ISOCUT_FUZZ_CHECK(v.dims[a] >= 1 && v.spacing[a] > 0);
        for (float x : v.values) ISOCUT_FUZZ_CHECK(std::isfinite(x));
    });
    return 0;
}
