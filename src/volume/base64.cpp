#include "volume/base64.h"

#include "util/error.h"

#include <array>
#include <cctype>

namespace isocut {

namespace {
constexpr std::array<signed char, 256> makeTable()
{
    std::array<signed char, 256> t{};
    for (auto& x : t) x = -1;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[(unsigned char)alphabet[i]] = (signed char)i;
    return t;
}
constexpr std::array<signed char, 256> kTable = makeTable();
}  // namespace

Bytes decodeBase64(const char* text, std::size_t count, const std::string& what)
{
    Bytes out;
    out.reserve(count / 4 * 3);
    unsigned group = 0;
    int have = 0, pad = 0;
    bool ended = false;  // a padded group closes the data
    for (std::size_t i = 0; i < count; ++i) {
        const unsigned char c = (unsigned char)text[i];
        if (std::isspace(c)) continue;
        if (ended)
            throw Error(what + ": base64 data continues after '=' padding (character " + std::to_string(i) +
                        ")");
        if (c == '=') {
            if (have < 2)
                throw Error(what + ": misplaced '=' in base64 data (character " + std::to_string(i) + ")");
            ++pad;
            group <<= 6;
        } else {
            const int v = kTable[c];
            if (v < 0 || pad)
                throw Error(what + ": byte " + std::to_string(int(c)) + " at character " + std::to_string(i) +
                            " is not base64");
            group = (group << 6) | unsigned(v);
        }
        if (++have < 4) continue;
        out.push_back((unsigned char)(group >> 16));
        if (pad < 2) out.push_back((unsigned char)(group >> 8));
        if (pad < 1) out.push_back((unsigned char)group);
        ended = pad > 0;
        group = 0;
        have = 0;
    }
    if (have != 0) throw Error(what + ": base64 data ends inside a 4-character group");
    return out;
}

}  // namespace isocut
