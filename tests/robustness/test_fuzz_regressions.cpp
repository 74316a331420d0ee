// Inputs the fuzzers (fuzz/) found that broke a library contract, replayed as
// unit tests: each must now be an isocut::Error naming the input.
#include "scene/scene_file.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <string>

namespace isocut {
namespace {

// Runs fn expecting an isocut::Error whose message holds every needle.
template <class Fn> void expectError(Fn&& fn, std::initializer_list<std::string> needles)
{
    try {
        fn();
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        for (const std::string& n : needles)
            EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not an isocut::Error: " << e.what();
    }
}

TEST(FuzzRegression, SceneNumberOverflowIsAnError)
{
    // fuzz_scene crash-0fd503f3 (fuzz/corpus/scene/regression-number-overflow):
    // nlohmann throws out_of_range 406, not parse_error, for a number beyond
    // double, and it escaped parseScene as a foreign exception.
    expectError([] { parseScene("222.222e22222222222222222{\">>s>ple\xe6", "crash.json"); },
                {"crash.json", "number overflow"});
    expectError([] { parseScene(R"({"camera": {"fov": 1e400}})", "fov.json"); }, {"fov.json", "1e400"});
    expectError([] { parseScene(R"({"surfaces": [{"threshold": -1e999}]})", "t.json"); }, {"t.json"});
}

}  // namespace
}  // namespace isocut
