// Helpers every test executable shares: where the real datasets are, a scratch
// directory, and where the project's own files are.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace isocut::testing {

// ../shared/volumes beside the repo (or $ISOCUT_SHARED_VOLUMES), or empty. When it is missing the calling
// test fails under CI (CI=true) and skips with a message elsewhere; so call it
// as: `const auto dir = sharedVolumes(); if (dir.empty()) return;`
std::filesystem::path sharedVolumes();

// A fresh empty directory under the system temp dir, unique per test.
std::filesystem::path scratchDir();

// How many entries dir holds (the apps' tests: a refusal writes nothing).
std::size_t fileCount(const std::filesystem::path& dir);

// The repository root (for volumes/, scenes, golden images).
std::filesystem::path sourceDir();

// The directory holding the built apps (isocut-convert, ...); $ISOCUT_BIN_DIR
// overrides the build's own.
std::filesystem::path binDir();

}  // namespace isocut::testing

// Fails under CI, skips elsewhere, when the shared datasets are missing.
#define ISOCUT_REQUIRE_SHARED_VOLUMES(var)                                                                   \
    const std::filesystem::path var = ::isocut::testing::sharedVolumes();                                    \
    if (var.empty()) {                                                                                       \
        if (::isocut::testing::inCI()) FAIL() << "../shared/volumes is missing (required in CI)";            \
        GTEST_SKIP() << "../shared/volumes not found; set ISOCUT_SHARED_VOLUMES";                            \
    }

namespace isocut::testing {
bool inCI();
}

// Whether this build runs under ASan or TSan. Their allocators abort on a
// failed allocation instead of calling the new-handler, and they reserve
// terabytes of address space, so that a test cannot cap it (ulimit -v).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ISOCUT_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ISOCUT_UNDER_SANITIZER 1
#endif
#endif
namespace isocut::testing {
#ifdef ISOCUT_UNDER_SANITIZER
inline constexpr bool kUnderSanitizer = true;
#else
inline constexpr bool kUnderSanitizer = false;
#endif
}  // namespace isocut::testing

namespace isocut::testing {

struct RunResult {
    int exitCode = -1;
    std::string out, err;
};

// Runs binDir()/app with the arguments (each shell-quoted), capturing stdout
// and stderr. Progress bars are off (ISOCUT_NO_PROGRESS).
RunResult runApp(const std::string& app, const std::vector<std::string>& args);
// The same for any program (a path, or a name looked up on the PATH: mpirun).
RunResult runProgram(const std::string& program, const std::vector<std::string>& args);
// binDir()/app under `mpirun -np ranks`, as CI runs it: as root, ranks past
// the cores allowed, no single-copy shared memory (containers often forbid
// it), and ended after 5 minutes, so that a collective one rank never
// reaches fails the test instead of hanging it.
RunResult runMpi(int ranks, const std::string& app, const std::vector<std::string>& args);

}  // namespace isocut::testing
