// isocut-view as a person would use it, replayed from volumes/scripts under
// Xvfb + Mesa: the window opens and closes with no GL error, and every frame
// the script captures equals isocut-render of the scene the viewer saved with
// it, pixel for pixel (the viewer draws the extracted image 1:1).
#include "image/image_file.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;
using namespace isocut;
using isocut::testing::binDir;
using isocut::testing::runApp;
using isocut::testing::scratchDir;
using isocut::testing::sourceDir;

namespace {

std::string quote(const std::string& s)
{
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

std::string readAll(const fs::path& p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Session {
    int exitCode = -1;
    std::string out, err;
};

// Runs isocut-view under xvfb-run with a fresh server (-a) and the screen the
// scripts are written for.
Session runViewer(const std::vector<std::string>& args, const fs::path& dir)
{
    std::string cmd = "ISOCUT_NO_PROGRESS=1 xvfb-run -a -s '-screen 0 1280x1024x24' " +
                      quote((binDir() / "isocut-view").string());
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " >" + quote((dir / "view.out").string()) + " 2>" + quote((dir / "view.err").string()) +
           " </dev/null";
    const int status = std::system(cmd.c_str());
    Session s;
    s.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    s.out = readAll(dir / "view.out");
    s.err = readAll(dir / "view.err");
    return s;
}

std::vector<std::string> screenshots(const fs::path& script)
{
    std::vector<std::string> names;
    std::istringstream in(readAll(script));
    for (std::string line; std::getline(in, line);) {
        std::istringstream w(line);
        std::string cmd, name;
        if (w >> cmd >> name && cmd == "screenshot") names.push_back(name);
    }
    return names;
}

// Every screenshot equals isocut-render of its saved scene, and consecutive
// shots differ (each step of the session changed the image).
void checkSession(const fs::path& dir, const fs::path& script, const Session& s)
{
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("script done: 0 GL error(s), 0 failure(s)"), std::string::npos) << s.out << s.err;
    EXPECT_EQ(s.err.find("GL error"), std::string::npos) << s.err;
    const auto names = screenshots(script);
    ASSERT_GE(names.size(), 2u);
    Rgb8Image previous;
    for (const std::string& n : names) {
        SCOPED_TRACE(n);
        ASSERT_TRUE(fs::exists(dir / (n + ".png")));
        ASSERT_TRUE(fs::exists(dir / (n + ".json")));
        const fs::path ref = dir / (n + "-render.png");
        const auto r = runApp("isocut-render", {(dir / (n + ".json")).string(), "-o", ref.string(), "-q"});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const Rgb8Image shot = readRgb8(dir / (n + ".png")), want = readRgb8(ref);
        ASSERT_EQ(shot.width, want.width);
        ASSERT_EQ(shot.height, want.height);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < shot.rgb.size(); ++i) differ += shot.rgb[i] != want.rgb[i];
        EXPECT_EQ(differ, 0u) << "bytes differing from isocut-render of the saved scene";
        if (!previous.rgb.empty()) {
            EXPECT_NE(shot, previous) << "the step before this shot changed nothing";
        }
        previous = shot;
    }
}

}  // namespace

TEST(ViewSession, ScriptedSessionEqualsRenderOfTheSavedScenes)
{
    const fs::path dir = scratchDir();
    const fs::path script = sourceDir() / "volumes" / "scripts" / "session.txt";
    const Session s =
        runViewer({"--size", "256x256", "--script", script.string(), "--out", dir.string()}, dir);
    checkSession(dir, script, s);
}

TEST(ViewSession, ScriptedCtheadSession)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    const fs::path dir = scratchDir();
    const fs::path script = sourceDir() / "volumes" / "scripts" / "cthead.txt";
    const Session s = runViewer({(sourceDir() / "volumes" / "scenes" / "cthead.json").string(), "--script",
                                 script.string(), "--out", dir.string()},
                                dir);
    checkSession(dir, script, s);
}

TEST(ViewSession, OpensAConvertedVdbAndOrbitsIt)
{
    const fs::path dir = scratchDir();
    const auto c = runApp("isocut-convert", {"-g", "torus:res=48", "-o", (dir / "torus.vdb").string()});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const fs::path script = dir / "vdb.txt";
    std::ofstream(script) << "wait-cast\nscreenshot first\ndrag left 60 60 90 40 3\nscroll 2\nwait-cast\n"
                             "screenshot second\nquit\n";
    const Session s = runViewer({(dir / "torus.vdb").string(), "--size", "160x120", "--script",
                                 script.string(), "--out", dir.string()},
                                dir);
    checkSession(dir, script, s);
}

TEST(ViewSession, BadScriptIsRefusedBeforeAnyWindow)
{
    const fs::path dir = scratchDir();
    std::ofstream(dir / "bad.txt") << "wait 1\nfly 3\n";
    const Session s = runViewer({"--script", (dir / "bad.txt").string()}, dir);
    EXPECT_EQ(s.exitCode, 1);
    EXPECT_NE(s.err.find("bad.txt:2: unknown command 'fly'"), std::string::npos) << s.err;
}
