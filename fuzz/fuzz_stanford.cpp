// The Stanford slice reader: a layout from the first bytes (small width and
// height, slice count or 0 = count the files, voxel type, byte order), the
// rest cut into slice files prefix.1, prefix.2, ... whose sizes may be wrong.
#include "fuzz_support.h"
#include "volume/stanford_reader.h"

#include <cmath>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    fuzz::Bytes in(data, size);
    StanfordLayout layout;
    layout.width = in.take<std::int8_t>();
    layout.height = in.take<std::int8_t>();
    layout.slices = in.take<std::int8_t>() % 8;
    const std::uint8_t type = in.take<std::uint8_t>();
    layout.type = VoxelType(type % 8);
    layout.order = (type & 0x80) ? ByteOrder::Big : ByteOrder::Little;
    layout.spacing = {1.0, 1.0, (type & 0x40) ? 2.0 : double(in.take<float>())};
    const int files = 1 + in.take<std::uint8_t>() % 6;
    // Remove the previous input's slices, then write this one's.
    const auto prefix = fuzz::scratch() / "slice";
    for (int n = 1; n <= 8; ++n) std::filesystem::remove(stanfordSlicePath(prefix, n));
    const std::size_t chunk = in.size() / std::size_t(files);
    for (int n = 1; n <= files; ++n)
        fuzz::writeFile(stanfordSlicePath(prefix, n).filename().string(),
                        in.data() + std::size_t(n - 1) * chunk,
                        n == files ? in.size() - std::size_t(n - 1) * chunk : chunk);
    fuzz::expectOnlyErrors([&] {
        const DenseVolume v = readStanford(prefix, layout);
        ISOCUT_FUZZ_CHECK(v.values.size() == v.voxelCount());
        ISOCUT_FUZZ_CHECK(v.dims[0] == layout.width && v.dims[1] == layout.height);
        for (float x : v.values) ISOCUT_FUZZ_CHECK(std::isfinite(x));
    });
    return 0;
}
