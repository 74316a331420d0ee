#include "bench/stand_in_file.h"

#include "util/error.h"

#include <bit>
#include <fstream>

namespace isocut {

VolumeRequest writeStandInFile(const DenseVolume& v, const std::filesystem::path& dir,
                               const std::string& stem)
{
    static_assert(std::endian::native == std::endian::little, "raw stand-ins are written little-endian");
    std::filesystem::create_directories(dir);
    const std::filesystem::path path =
        dir / (stem + "_" + std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" +
               std::to_string(v.dims[2]) + "_float32.raw");
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(v.values.data()),
                  std::streamsize(v.values.size() * sizeof(float)));
        if (!out) throw Error("cannot write the stand-in volume " + path.string());
    }
    VolumeRequest req;
    req.path = path;
    req.format = "raw";
    req.raw.dims = {v.dims[0], v.dims[1], v.dims[2]};
    req.raw.type = VoxelType::F32;
    req.rawType = VoxelType::F32;
    req.raw.origin = v.origin;
    req.raw.spacing = v.spacing;
    return req;
}

}  // namespace isocut
