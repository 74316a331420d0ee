// gzip (and zlib) decompression for compressed raw volumes and NRRD's "gzip"
// encoding, through zlib. Detection is by magic bytes, so a misnamed file still
// reads and a .gz name on an uncompressed file is not trusted blindly.
#pragma once

#include "volume/file_bytes.h"

#include <cstddef>
#include <string>

namespace isocut {

// True when data starts with the gzip magic 1f 8b.
bool hasGzipMagic(const unsigned char* data, std::size_t size);

// Inflates a gzip (or zlib) stream; concatenated gzip members are joined.
// `what` names the input in the isocut::Error thrown on corrupt data.
Bytes gunzip(const unsigned char* data, std::size_t size, const std::string& what);

}  // namespace isocut
