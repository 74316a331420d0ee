// The raw reader's decode path: a layout from the first bytes (dims, voxel
// type, byte order, header skip), the rest as the file's bytes, both plain and
// as a file (gzip when the bytes start with the gzip magic).
#include "fuzz_support.h"
#include "volume/raw_reader.h"

#include <cmath>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    fuzz::Bytes in(data, size);
    RawLayout layout;
    for (int a = 0; a < 3; ++a) layout.dims[a] = in.take<std::int16_t>();  // negative and zero too
    const std::uint8_t type = in.take<std::uint8_t>();
    layout.type = VoxelType(type % 8);
    layout.order = (type & 0x80) ? ByteOrder::Big : ByteOrder::Little;
    layout.headerBytes = in.take<std::uint16_t>() % 512;
    const bool viaFile = (type & 0x40) != 0;
    const bool replace = (type & 0x20) != 0;
    fuzz::expectOnlyErrors([&] {
        DenseVolume v;
        if (viaFile) {
            const auto p = fuzz::writeFile(
                in.size() >= 2 && in.data()[0] == 0x1f && in.data()[1] == 0x8b ? "v.raw.gz" : "v.raw",
                in.data(), in.size());
            v = readRaw(p, layout, replace ? std::optional<float>(0.0f) : std::nullopt);
        } else {
            v = decodeRawBytes(in.data(), in.size(), layout, "fuzz input");
        }
        ISOCUT_FUZZ_CHECK(v.values.size() == v.voxelCount());
        for (int a = 0; a < 3; ++a) ISOCUT_FUZZ_CHECK(v.dims[a] == layout.dims[a]);
        // readRaw replaces non-finite samples when asked (decodeRawBytes
        // decodes only, NaN and all: that was a harness bug, crash-8b214e44).
        if (viaFile && replace)
            for (float x : v.values) ISOCUT_FUZZ_CHECK(std::isfinite(x));
    });
    return 0;
}
