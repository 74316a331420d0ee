// The scalar types and byte orders a volume file can store its samples in, and
// the one decoder every dense reader (raw, Stanford, NRRD, TIFF) shares. Samples
// become float as they are decoded: integer values keep their numeric value
// (no normalisation to [0,1]), so thresholds mean what the data's units mean.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace isocut {

enum class VoxelType { U8, I8, U16, I16, U32, I32, F32, F64 };

enum class ByteOrder { Little, Big };

// The byte order of this machine (what libtiff hands back, for instance).
ByteOrder nativeByteOrder();

std::size_t bytesPerVoxel(VoxelType t);

// The short canonical name: "u8", "i16", "f32", ...
const char* voxelTypeName(VoxelType t);

// Accepts the short names and the usual C spellings, case-insensitively:
// u8 uint8 uchar "unsigned char" | i8 int8 "signed char" | u16 uint16 ushort
// | i16 int16 short | u32 uint32 uint | i32 int32 int | f32 float32 float |
// f64 float64 double. Throws isocut::Error listing the valid names otherwise.
VoxelType parseVoxelType(const std::string& name);

// One line listing the names parseVoxelType accepts (for messages and --help).
std::string voxelTypeNames();

// "little"/"le" or "big"/"be"; throws isocut::Error otherwise.
ByteOrder parseByteOrder(const std::string& name);

// Decodes count samples of type t stored in order from src into dst.
void decodeVoxels(const unsigned char* src, std::size_t count, VoxelType t, ByteOrder order, float* dst);

}  // namespace isocut
