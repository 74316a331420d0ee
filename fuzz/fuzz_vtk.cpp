// The legacy VTK STRUCTURED_POINTS reader: the whole input is a .vtk file.
#include "fuzz_support.h"
#include "volume/vtk_legacy_reader.h"

#include <cmath>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const auto file = fuzz::writeFile("v.vtk", data, size);
    fuzz::expectOnlyErrors([&] {
        const DenseVolume v = readVtkLegacy(file);
        ISOCUT_FUZZ_CHECK(v.values.size() == v.voxelCount());
        for (int a = 0; a < 3; ++a) ISOCUT_FUZZ_CHECK(v.dims[a] >= 1 && v.spacing[a] > 0);
        for (float x : v.values) ISOCUT_FUZZ_CHECK(std::isfinite(x));
    });
    return 0;
}
