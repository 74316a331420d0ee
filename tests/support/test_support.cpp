#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sys/wait.h>

#include "support/test_paths.h"

namespace isocut::testing {

namespace fs = std::filesystem;

std::size_t fileCount(const fs::path& dir)
{
    return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

bool inCI()
{
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) != "" && std::string(ci) != "false" && std::string(ci) != "0";
}

fs::path sharedVolumes()
{
    const char* env = std::getenv("ISOCUT_SHARED_VOLUMES");
    fs::path p = env && *env ? fs::path(env) : fs::path(ISOCUT_DEFAULT_SHARED_VOLUMES);
    std::error_code ec;
    if (fs::is_directory(p / "CThead", ec)) return fs::weakly_canonical(p, ec);
    return {};
}

fs::path scratchDir()
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "isocut";
    for (char& c : name)
        if (c == '/') c = '_';
    std::random_device rd;
    fs::path p = fs::temp_directory_path() / ("isocut-test-" + name + "-" + std::to_string(rd()));
    fs::create_directories(p);
    return p;
}

fs::path sourceDir()
{
    const char* env = std::getenv("ISOCUT_SOURCE_DIR");
    return env && *env ? fs::path(env) : fs::path(ISOCUT_DEFAULT_SOURCE_DIR);
}

fs::path binDir()
{
    const char* env = std::getenv("ISOCUT_BIN_DIR");
    return env && *env ? fs::path(env) : fs::path(ISOCUT_DEFAULT_BIN_DIR);
}

}  // namespace isocut::testing

namespace isocut::testing {

static std::string readAll(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

static std::string shellQuote(const std::string& s)
{
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

RunResult runApp(const std::string& app, const std::vector<std::string>& args)
{
    return runProgram((binDir() / app).string(), args);
}

RunResult runProgram(const std::string& program, const std::vector<std::string>& args)
{
    const fs::path dir = scratchDir();
    std::string cmd = "ISOCUT_NO_PROGRESS=1 " + shellQuote(program);
    for (const auto& a : args) cmd += " " + shellQuote(a);
    cmd += " >" + shellQuote((dir / "stdout").string()) + " 2>" + shellQuote((dir / "stderr").string()) +
           " </dev/null";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = readAll(dir / "stdout");
    r.err = readAll(dir / "stderr");
    std::error_code ec;
    fs::remove_all(dir, ec);
    return r;
}

RunResult runMpi(int ranks, const std::string& app, const std::vector<std::string>& args)
{
    std::vector<std::string> all{"-np",
                                 std::to_string(ranks),
                                 "--timeout",
                                 "300",
                                 "--oversubscribe",
                                 "--allow-run-as-root",
                                 "--mca",
                                 "btl_vader_single_copy_mechanism",
                                 "none",
                                 (binDir() / app).string()};
    all.insert(all.end(), args.begin(), args.end());
    return runProgram("mpirun", all);
}

}  // namespace isocut::testing
