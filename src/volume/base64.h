// Base64 decoding (RFC 4648, the alphabet VTK's XML writer uses) for the
// inline and appended binary arrays of .vti files.
#pragma once

#include "volume/file_bytes.h"

#include <cstddef>
#include <string>

namespace isocut {

// Decodes count characters at text; whitespace is skipped, '=' padding ends a
// group. Throws isocut::Error naming `what` for any other character or a
// group cut short.
Bytes decodeBase64(const char* text, std::size_t count, const std::string& what);

// The number of characters base64 encodes n bytes in (with padding).
inline std::size_t base64Length(std::size_t n)
{
    return (n + 2) / 3 * 4;
}

}  // namespace isocut
