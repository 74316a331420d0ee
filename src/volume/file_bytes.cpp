#include "volume/file_bytes.h"

#include "util/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace isocut {

namespace fs = std::filesystem;

std::uint64_t fileSize(const fs::path& path)
{
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) throw Error(path.string() + ": no such file");
    if (!fs::is_regular_file(st)) throw Error(path.string() + ": not a regular file");
    const std::uintmax_t n = fs::file_size(path, ec);
    if (ec) throw Error(path.string() + ": cannot read its size: " + ec.message());
    return n;
}

Bytes readFileBytes(const fs::path& path)
{
    const std::uint64_t size = fileSize(path);
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) throw Error(path.string() + ": cannot open: " + std::strerror(errno));
    Bytes bytes(size);
    const std::size_t got = size ? std::fread(bytes.data(), 1, size, f.get()) : 0;
    if (got != size)
        throw Error(path.string() + ": read " + std::to_string(got) + " of " + std::to_string(size) +
                    " bytes");
    return bytes;
}

}  // namespace isocut
