// Helpers the reader tests share: write known bytes to a scratch file in any
// voxel type and byte order, gzip them, and check that a call fails with an
// isocut::Error whose message carries given pieces (the file, the numbers).
#pragma once

#include "util/error.h"
#include "volume/voxel_type.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <vector>

namespace isocut::testing {

using ByteVec = std::vector<unsigned char>;

inline void writeBytes(const std::filesystem::path& path, const ByteVec& bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << path;
}

inline void writeText(const std::filesystem::path& path, const std::string& text)
{
    writeBytes(path, ByteVec(text.begin(), text.end()));
}

inline ByteVec concat(ByteVec a, const ByteVec& b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// values as samples of type T in the given byte order.
template <typename T> ByteVec encode(const std::vector<double>& values, ByteOrder order)
{
    ByteVec out;
    for (double x : values) {
        // Integers wrap (through int64, which holds every test value; a
        // double out of T's range converted directly is undefined).
        T v;
        if constexpr (std::is_integral_v<T>)
            v = T(static_cast<std::int64_t>(x));
        else
            v = T(x);
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (order != nativeByteOrder()) std::reverse(b, b + sizeof(T));
        out.insert(out.end(), b, b + sizeof(T));
    }
    return out;
}

inline ByteVec encodeAs(VoxelType t, const std::vector<double>& values, ByteOrder order)
{
    switch (t) {
    case VoxelType::U8:
        return encode<std::uint8_t>(values, order);
    case VoxelType::I8:
        return encode<std::int8_t>(values, order);
    case VoxelType::U16:
        return encode<std::uint16_t>(values, order);
    case VoxelType::I16:
        return encode<std::int16_t>(values, order);
    case VoxelType::U32:
        return encode<std::uint32_t>(values, order);
    case VoxelType::I32:
        return encode<std::int32_t>(values, order);
    case VoxelType::F32:
        return encode<float>(values, order);
    case VoxelType::F64:
        return encode<double>(values, order);
    }
    return {};
}

// A gzip stream (not zlib) of bytes.
inline ByteVec gzipBytes(const ByteVec& bytes)
{
    z_stream zs{};
    EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    ByteVec out(deflateBound(&zs, uLong(bytes.size())) + 32);
    zs.next_in = const_cast<unsigned char*>(bytes.data());
    zs.avail_in = uInt(bytes.size());
    zs.next_out = out.data();
    zs.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

// Runs f, expects an isocut::Error, and expects its message to contain every piece.
inline void expectError(const std::function<void()>& f, std::initializer_list<std::string> pieces)
{
    try {
        f();
        ADD_FAILURE() << "no isocut::Error thrown";
    } catch (const isocut::Error& e) {
        const std::string msg = e.what();
        for (const std::string& p : pieces)
            EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
}

}  // namespace isocut::testing
