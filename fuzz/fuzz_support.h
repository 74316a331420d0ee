// Shared by the fuzz targets: turn the input into a file (the readers take
// paths) and the rule every target follows — an isocut::Error is the expected
// answer to bad input; any other exception, a crash, a sanitizer report or a
// broken invariant is a bug and aborts the run so libFuzzer saves the input.
#pragma once

#include "util/error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace isocut::fuzz {

// A directory of this process's own under the temp dir (fuzzers may run in
// parallel jobs).
inline const std::filesystem::path& scratch()
{
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("isocut-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline std::filesystem::path writeFile(const std::string& name, const std::uint8_t* data, std::size_t size)
{
    const auto p = scratch() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return p;
}

[[noreturn]] inline void bug(const char* what)
{
    std::fprintf(stderr, "isocut fuzz: invariant broken: %s\n", what);
    std::abort();
}

#define ISOCUT_FUZZ_CHECK(cond)                                                                              \
    do {                                                                                                     \
        if (!(cond)) ::isocut::fuzz::bug(#cond);                                                             \
    } while (0)

// Runs fn; an isocut::Error is fine, anything else thrown is a bug.
template <class Fn> void expectOnlyErrors(Fn&& fn)
{
    try {
        fn();
    } catch (const isocut::Error&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isocut fuzz: unexpected exception (not isocut::Error): %s\n", e.what());
        std::abort();
    }
}

// Reads little pieces off the front of the input.
class Bytes {
  public:
    Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
    template <class T> T take()
    {
        T v{};
        const std::size_t k = n_ < sizeof(T) ? n_ : sizeof(T);
        std::memcpy(&v, p_, k);
        p_ += k;
        n_ -= k;
        return v;
    }
    const std::uint8_t* data() const { return p_; }
    std::size_t size() const { return n_; }

  private:
    const std::uint8_t* p_;
    std::size_t n_;
};

}  // namespace isocut::fuzz
