#include "volume/gzip.h"

#include "util/error.h"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace isocut {

bool hasGzipMagic(const unsigned char* data, std::size_t size)
{
    return size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
}

Bytes gunzip(const unsigned char* data, std::size_t size, const std::string& what)
{
    z_stream zs{};
    // 15 + 32: accept both gzip and zlib headers.
    if (inflateInit2(&zs, 15 + 32) != Z_OK) throw Error(what + ": zlib initialisation failed");
    Bytes out;
    // A gzip stream ends with its uncompressed size mod 2^32: size the output
    // once from it; doubling below covers larger or concatenated streams.
    std::size_t guess = std::max<std::size_t>(size * 4, 1 << 16);
    if (hasGzipMagic(data, size) && size >= 18) {
        const unsigned char* t = data + size - 4;
        const std::size_t isize =
            std::size_t(t[0]) | std::size_t(t[1]) << 8 | std::size_t(t[2]) << 16 | std::size_t(t[3]) << 24;
        // Trust it only within deflate's maximum ratio (about 1032:1) and 1 GiB:
        // a truncated or corrupt file ends in arbitrary bytes.
        if (isize >= size / 2 && isize / 1032 <= size && isize <= (std::size_t(1) << 30))
            guess = std::max<std::size_t>(isize, 1);
    }
    out.resize(guess);
    std::size_t inPos = 0, outPos = 0;
    constexpr std::size_t kChunk = std::numeric_limits<uInt>::max() / 2;
    int rc = Z_OK;
    for (;;) {
        if (outPos == out.size()) out.resize(out.size() * 2);
        zs.next_in = const_cast<unsigned char*>(data + inPos);
        zs.avail_in = uInt(std::min(size - inPos, kChunk));
        zs.next_out = out.data() + outPos;
        zs.avail_out = uInt(std::min(out.size() - outPos, kChunk));
        const uInt inBefore = zs.avail_in, outBefore = zs.avail_out;
        rc = inflate(&zs, Z_NO_FLUSH);
        inPos += inBefore - zs.avail_in;
        outPos += outBefore - zs.avail_out;
        if (rc == Z_STREAM_END) {
            // Another gzip member may follow (as `cat a.gz b.gz` makes).
            if (inPos < size && hasGzipMagic(data + inPos, size - inPos)) {
                inflateReset(&zs);
                continue;
            }
            break;
        }
        if (rc == Z_BUF_ERROR && inPos == size && zs.avail_out > 0) {
            inflateEnd(&zs);
            throw Error(what + ": gzip data is truncated (ends after " + std::to_string(size) +
                        " compressed bytes)");
        }
        if (rc != Z_OK && rc != Z_BUF_ERROR) {
            const std::string msg = zs.msg ? zs.msg : "error " + std::to_string(rc);
            inflateEnd(&zs);
            throw Error(what + ": corrupt gzip data: " + msg);
        }
    }
    inflateEnd(&zs);
    out.resize(outPos);
    return out;
}

}  // namespace isocut
