// .ibuf files: an intersection buffer on disk, so reopening a view needs no
// cast. Little-endian, one fixed 64-byte header then the channels as arrays:
//
//   0  char[8]  magic "ISOCUTIB"
//   8  u32      version (kIbufVersion)
//  12  u32      channel mask (hitbuffer/hit_layout.h)
//  16  u64      fingerprint of the scene and camera the buffer was cast for
//  24  u32 u32  width, height
//  32  u64      hit count
//  40  u64      dropped hits (the per-ray cap)
//  48  u32      per-ray hit cap (0 = none)
//  52  u32      reserved, 0
//  56  u64      FNV-1a 64 over bytes [0, 56) and the whole payload
//  64           offsets u32[w*h+1] (hit indices mod 2^32: hit_buffer.h), depth f32[n], then intensity u8[n],
//               normal u32[n], surfaceKind u8[n], texture u16[n] if present
//
// The fingerprint is the caller's (camera/fingerprint.h and the scene): a
// buffer cast for another view must not be reused silently.
#pragma once

#include "hitbuffer/hit_buffer.h"

#include <cstdint>
#include <filesystem>
#include <optional>

namespace isocut {

inline constexpr std::uint32_t kIbufVersion = 1;

// Written through writeAtomically; throws isocut::Error on I/O failure.
void saveHitBuffer(const std::filesystem::path& path, const HitBuffer& buffer, std::uint64_t fingerprint);

// Throws isocut::Error naming the file and the problem: unreadable, truncated,
// bad magic, unsupported version, unknown channels, fingerprint mismatch (when
// expectedFingerprint is given), trailing bytes, checksum mismatch, or arrays
// that do not form a buffer.
HitBuffer loadHitBuffer(const std::filesystem::path& path,
                        std::optional<std::uint64_t> expectedFingerprint = std::nullopt);

}  // namespace isocut
