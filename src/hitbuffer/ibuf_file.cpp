#include "hitbuffer/ibuf_file.h"

#include "util/atomic_file.h"
#include "util/error.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace isocut {

static_assert(std::endian::native == std::endian::little,
              ".ibuf files are little-endian, as is this machine");

namespace {

constexpr char kMagic[8] = {'I', 'S', 'O', 'C', 'U', 'T', 'I', 'B'};
constexpr std::size_t kHeaderSize = 64;
constexpr std::size_t kChecksumAt = 56;

struct Fnv1a64 {
    std::uint64_t h = 0xcbf29ce484222325ull;
    void add(const void* data, std::size_t n)
    {
        const auto* p = static_cast<const unsigned char*>(data);
        std::uint64_t v = h;
        for (std::size_t i = 0; i < n; ++i) v = (v ^ p[i]) * 0x100000001b3ull;
        h = v;
    }
};

template <class T> void put(unsigned char* at, T v)
{
    std::memcpy(at, &v, sizeof v);
}
template <class T> T get(const unsigned char* at)
{
    T v;
    std::memcpy(&v, at, sizeof v);
    return v;
}

// The payload arrays in file order, with their element sizes.
template <class F> void forEachArray(const HitChannels& c, F&& f)
{
    f(c.offsets.data(), c.offsets.size() * 4);
    f(c.depth.data(), c.depth.size() * 4);
    f(c.intensity.data(), c.intensity.size());
    f(c.normal.data(), c.normal.size() * 4);
    f(c.surfaceKind.data(), c.surfaceKind.size());
    f(c.texture.data(), c.texture.size() * 2);
}

std::string hex(std::uint64_t v)
{
    char s[19];
    std::snprintf(s, sizeof s, "0x%016llx", static_cast<unsigned long long>(v));
    return s;
}

template <class T> void take(std::vector<T>& v, std::size_t n, const unsigned char*& p)
{
    v.resize(n);
    if (n) std::memcpy(v.data(), p, n * sizeof(T));
    p += n * sizeof(T);
}

}  // namespace

void saveHitBuffer(const std::filesystem::path& path, const HitBuffer& buffer, std::uint64_t fingerprint)
{
    unsigned char header[kHeaderSize] = {};
    std::memcpy(header, kMagic, 8);
    put<std::uint32_t>(header + 8, kIbufVersion);
    put<std::uint32_t>(header + 12, buffer.layout().channels);
    put<std::uint64_t>(header + 16, fingerprint);
    put<std::uint32_t>(header + 24, std::uint32_t(buffer.width()));
    put<std::uint32_t>(header + 28, std::uint32_t(buffer.height()));
    put<std::uint64_t>(header + 32, buffer.hitCount());
    put<std::uint64_t>(header + 40, buffer.droppedHits());
    put<std::uint32_t>(header + 48, std::uint32_t(buffer.maxHitsPerRay()));
    Fnv1a64 sum;
    sum.add(header, kChecksumAt);
    forEachArray(buffer.channels(), [&](const void* p, std::size_t n) { sum.add(p, n); });
    put<std::uint64_t>(header + kChecksumAt, sum.h);

    writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) throw Error("cannot write '" + path.string() + "': cannot open for writing");
        out.write(reinterpret_cast<const char*>(header), kHeaderSize);
        forEachArray(buffer.channels(), [&](const void* p, std::size_t n) {
            out.write(static_cast<const char*>(p), std::streamsize(n));
        });
        out.close();
        if (!out) throw Error("cannot write '" + path.string() + "': write failed (disk full?)");
    });
}

HitBuffer loadHitBuffer(const std::filesystem::path& path, std::optional<std::uint64_t> expectedFingerprint)
{
    std::string name = path.string();  // (not "'" + ...: GCC 12 warns falsely, -Wrestrict)
    name.insert(name.begin(), '\'');
    name.push_back('\'');
    auto fail = [&](const std::string& problem) {
        return Error("intersection buffer " + name + ": " + problem);
    };

    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw fail("cannot open the file");
    const std::streamoff length = in.tellg();
    if (length < 0) throw fail("cannot read the file");
    std::vector<unsigned char> bytes(static_cast<std::size_t>(length));
    in.seekg(0);
    if (!bytes.empty() && !in.read(reinterpret_cast<char*>(bytes.data()), length))
        throw fail("cannot read the file");
    const std::size_t size = bytes.size();

    if (size >= 8 && std::memcmp(bytes.data(), kMagic, 8) != 0)
        throw fail("not an isocut intersection buffer (bad magic)");
    if (size < kHeaderSize)
        throw fail("truncated: " + std::to_string(size) + " bytes, the header alone needs " +
                   std::to_string(kHeaderSize));
    const unsigned char* h = bytes.data();
    const auto version = get<std::uint32_t>(h + 8);
    if (version != kIbufVersion)
        throw fail("unsupported version " + std::to_string(version) + " (this build reads version " +
                   std::to_string(kIbufVersion) + ")");
    const HitLayout layout{get<std::uint32_t>(h + 12)};
    if ((layout.channels & ~kAllChannels) != 0)
        throw fail("unknown channels in mask " + hex(layout.channels) + " (corrupt?)");
    const auto fingerprint = get<std::uint64_t>(h + 16);
    if (expectedFingerprint && fingerprint != *expectedFingerprint)
        throw fail("fingerprint mismatch: cast for another scene or camera (file " + hex(fingerprint) +
                   ", expected " + hex(*expectedFingerprint) + ")");
    const auto width = get<std::uint32_t>(h + 24), height = get<std::uint32_t>(h + 28);
    const auto hits = get<std::uint64_t>(h + 32);
    const auto dropped = get<std::uint64_t>(h + 40);
    const auto cap = get<std::uint32_t>(h + 48);
    if (width > (1u << 16) || height > (1u << 16) || hits > (std::uint64_t(1) << 48) || cap > 0x7fffffffu)
        throw fail("implausible header (size " + std::to_string(width) + "x" + std::to_string(height) + ", " +
                   std::to_string(hits) + " hits; corrupt?)");

    const std::uint64_t pixels = std::uint64_t(width) * height;
    const std::uint64_t payload = (pixels + 1) * 4 + hits * std::uint64_t(layout.bytesPerHit());
    if (size - kHeaderSize < payload)
        throw fail("truncated: " + std::to_string(size) + " bytes, the header says " +
                   std::to_string(kHeaderSize + payload));
    if (size - kHeaderSize > payload)
        throw fail(std::to_string(size - kHeaderSize - payload) +
                   " trailing bytes after the payload (corrupt?)");

    Fnv1a64 sum;
    sum.add(h, kChecksumAt);
    sum.add(h + kHeaderSize, payload);
    if (sum.h != get<std::uint64_t>(h + kChecksumAt)) throw fail("checksum mismatch (the file is corrupt)");

    HitChannels c;
    const unsigned char* p = h + kHeaderSize;
    take(c.offsets, pixels + 1, p);
    take(c.depth, hits, p);
    take(c.intensity, layout.has(Channel::Intensity) ? hits : 0, p);
    take(c.normal, layout.has(Channel::Normal) ? hits : 0, p);
    take(c.surfaceKind, layout.has(Channel::SurfaceKind) ? hits : 0, p);
    take(c.texture, layout.has(Channel::Texture) ? hits : 0, p);
    try {
        return HitBuffer(int(width), int(height), layout, std::move(c), dropped, int(cap));
    } catch (const Error& e) {
        throw fail(e.what());
    }
}

}  // namespace isocut
