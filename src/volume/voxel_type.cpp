#include "volume/voxel_type.h"

#include "util/error.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <utility>

namespace isocut {

namespace {

struct TypeName {
    const char* name;
    VoxelType type;
};

// The first name of each type is its canonical one.
constexpr TypeName kNames[] = {
    {"u8", VoxelType::U8},
    {"uint8", VoxelType::U8},
    {"uchar", VoxelType::U8},
    {"unsigned char", VoxelType::U8},
    {"uint8_t", VoxelType::U8},
    {"i8", VoxelType::I8},
    {"int8", VoxelType::I8},
    {"signed char", VoxelType::I8},
    {"int8_t", VoxelType::I8},
    {"u16", VoxelType::U16},
    {"uint16", VoxelType::U16},
    {"ushort", VoxelType::U16},
    {"unsigned short", VoxelType::U16},
    {"uint16_t", VoxelType::U16},
    {"i16", VoxelType::I16},
    {"int16", VoxelType::I16},
    {"short", VoxelType::I16},
    {"int16_t", VoxelType::I16},
    {"u32", VoxelType::U32},
    {"uint32", VoxelType::U32},
    {"uint", VoxelType::U32},
    {"unsigned int", VoxelType::U32},
    {"uint32_t", VoxelType::U32},
    {"i32", VoxelType::I32},
    {"int32", VoxelType::I32},
    {"int", VoxelType::I32},
    {"int32_t", VoxelType::I32},
    {"f32", VoxelType::F32},
    {"float32", VoxelType::F32},
    {"float", VoxelType::F32},
    {"f64", VoxelType::F64},
    {"float64", VoxelType::F64},
    {"double", VoxelType::F64},
};

std::string lower(std::string s)
{
    for (char& c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

template <typename T> void decodeAs(const unsigned char* src, std::size_t count, bool swap, float* dst)
{
    // memcpy keeps unaligned reads defined; the compiler turns it into a load.
    for (std::size_t n = 0; n < count; ++n) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, src + n * sizeof(T), sizeof(T));
        if (swap) std::reverse(b, b + sizeof(T));
        T v;
        std::memcpy(&v, b, sizeof(T));
        dst[n] = float(v);
    }
}

}  // namespace

ByteOrder nativeByteOrder()
{
    return std::endian::native == std::endian::big ? ByteOrder::Big : ByteOrder::Little;
}

std::size_t bytesPerVoxel(VoxelType t)
{
    switch (t) {
    case VoxelType::U8:
    case VoxelType::I8:
        return 1;
    case VoxelType::U16:
    case VoxelType::I16:
        return 2;
    case VoxelType::U32:
    case VoxelType::I32:
    case VoxelType::F32:
        return 4;
    case VoxelType::F64:
        return 8;
    }
    return 1;
}

const char* voxelTypeName(VoxelType t)
{
    for (const TypeName& n : kNames)
        if (n.type == t) return n.name;
    return "?";
}

std::string voxelTypeNames()
{
    std::string s;
    for (const TypeName& n : kNames) {
        if (!s.empty()) s += ", ";
        s += n.name;
    }
    return s;
}

VoxelType parseVoxelType(const std::string& name)
{
    const std::string l = lower(name);
    for (const TypeName& n : kNames)
        if (l == n.name) return n.type;
    throw Error("unknown voxel type '" + name + "'; valid types: " + voxelTypeNames());
}

ByteOrder parseByteOrder(const std::string& name)
{
    const std::string l = lower(name);
    if (l == "little" || l == "le" || l == "little-endian") return ByteOrder::Little;
    if (l == "big" || l == "be" || l == "big-endian") return ByteOrder::Big;
    throw Error("unknown byte order '" + name + "'; valid: little, big");
}

void decodeVoxels(const unsigned char* src, std::size_t count, VoxelType t, ByteOrder order, float* dst)
{
    const bool swap = order != nativeByteOrder();
    switch (t) {
    case VoxelType::U8:
        decodeAs<std::uint8_t>(src, count, false, dst);
        break;
    case VoxelType::I8:
        decodeAs<std::int8_t>(src, count, false, dst);
        break;
    case VoxelType::U16:
        decodeAs<std::uint16_t>(src, count, swap, dst);
        break;
    case VoxelType::I16:
        decodeAs<std::int16_t>(src, count, swap, dst);
        break;
    case VoxelType::U32:
        decodeAs<std::uint32_t>(src, count, swap, dst);
        break;
    case VoxelType::I32:
        decodeAs<std::int32_t>(src, count, swap, dst);
        break;
    case VoxelType::F32:
        decodeAs<float>(src, count, swap, dst);
        break;
    case VoxelType::F64:
        decodeAs<double>(src, count, swap, dst);
        break;
    }
}

}  // namespace isocut
