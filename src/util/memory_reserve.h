// What a process keeps back for running out of memory. A std::bad_alloc
// unwinds through destructors that allocate themselves (OpenVDB's Tree::clear
// gathers the nodes it frees into vectors), and through code that formats
// and agrees on the error (an MPI rank's "cannot read its brick"). With no
// memory left one of those throws again, and a second exception in flight is
// std::terminate: the process dies of SIGABRT instead of saying why.
//
// holdMemoryReserve() maps a block of address space at start-up and installs
// a new-handler: at the first allocation that fails, the block is unmapped
// and that allocation still fails (bad_alloc, as it would have), so that
// everything the unwinding and the message need has the block's room. A later
// call holds a new block (a long-running app, after it has reported the
// failure and freed what it was building).
//
// Not every library reports a failed allocation: c-blosc 1 (OpenVDB's leaf
// compression) uses a null malloc result and crashes. requireAddressSpace()
// lets a reader refuse, with a message, before it hands such a library more
// than the address-space limit (ulimit -v) leaves.
#pragma once

#include <cstddef>
#include <string>

namespace isocut {

inline constexpr std::size_t kDefaultMemoryReserve = std::size_t(32) << 20;

// Returns whether a block is held after the call (false when even the
// reserve cannot be had: the process then fails as it would without one).
bool holdMemoryReserve(std::size_t bytes = kDefaultMemoryReserve);

// Whether a block is held now (false once a failed allocation has released it).
bool memoryReserveHeld();

// Throws isocut::Error, naming `what` and the sizes, when `bytes` more (and
// 16 MB of slack) would pass the address-space limit (RLIMIT_AS). Without a
// limit, or where the process's size cannot be read, it does nothing.
void requireAddressSpace(std::size_t bytes, const std::string& what);

}  // namespace isocut
