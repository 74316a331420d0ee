// isocut-view as a person would use it, replayed from volumes/scripts under
// Xvfb + Mesa: the window opens and closes with no GL error, and every frame
// the script captures equals isocut-render of the scene the viewer saved with
// it, pixel for pixel (the viewer draws the extracted image 1:1).
#include "image/image_compare.h"
#include "image/image_file.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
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
    // Appends, not a chain of +, which draws GCC 12's -Wrestrict false positive.
    for (const auto& a : args) cmd.append(" ").append(quote(a));
    cmd.append(" >").append(quote((dir / "view.out").string()));
    cmd.append(" 2>").append(quote((dir / "view.err").string())).append(" </dev/null");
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

TEST(ViewSession, TheRenderAreaFollowsTheWindowAndThePanelHides)
{
    // Opened with a 200x150 image beside the 340-pixel panel; every shot is
    // the render area at the size the window gives it, equal to isocut-render
    // of the scene saved with it at that size.
    const fs::path dir = scratchDir();
    const fs::path script = dir / "resize.txt";
    std::ofstream(script)
        << "wait-cast\nscreenshot opened\n"
           "resize 740 420\nwait-cast\nscreenshot wider\n"
           "key f2\nwait-cast\nscreenshot nopanel\n"
           "resize 300 260\nwait-cast\nscreenshot smaller\n"
           "key f2\nresize 600 300\nwait-cast\nscreenshot panelagain\nwindow-shot window\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "200x150", "--script", script.string(), "--out", dir.string()}, dir);
    checkSession(dir, script, s);
    const std::pair<std::string, std::pair<int, int>> sizes[] = {
        {"opened", {200, 150}},  {"wider", {400, 420}},      {"nopanel", {740, 420}},
        {"smaller", {300, 260}}, {"panelagain", {260, 300}}, {"window", {600, 300}}};
    for (const auto& [name, wh] : sizes) {
        SCOPED_TRACE(name);
        const Rgb8Image shot = readRgb8(dir / (name + ".png"));
        EXPECT_EQ(shot.width, wh.first);
        EXPECT_EQ(shot.height, wh.second);
    }
}

TEST(ViewSession, NoArgumentsOpenTheNestedSpheresCutOpenInTwoColours)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "first.txt";
    std::ofstream(script)
        << "wait-cast\nscreenshot first\nwindow-shot hint\nkey k\nwait-cast\nscreenshot nocaps\n"
           "window-shot nohint\nquit\n";
    const Session s =
        runViewer({"--size", "240x240", "--script", script.string(), "--out", dir.string()}, dir);
    checkSession(dir, script, s);
    // The first image shows both surfaces: the shell ivory (palette 0), with
    // its caps, and the inner ball red (palette 1) at the image's centre, in
    // the corner carved out of the shell.
    const Rgb8Image first = readRgb8(dir / "first.png");
    std::size_t ivory = 0, red = 0;
    for (int y = 0; y < first.height; ++y)
        for (int x = 0; x < first.width; ++x) {
            const std::uint8_t* p = first.pixel(x, y);
            const int r = p[0], g = p[1], b = p[2];
            if (r > 60 && r > 2 * g && r > 2 * b) ++red;
            if (r > 60 && g > r * 8 / 10 && b > r * 6 / 10 && b < g) ++ivory;
        }
    EXPECT_GT(red, 1000u);
    EXPECT_GT(ivory, 4000u);
    const std::uint8_t* centre = first.pixel(120, 120);
    EXPECT_TRUE(centre[0] > 60 && centre[0] > 2 * centre[1] && centre[0] > 2 * centre[2])
        << int(centre[0]) << " " << int(centre[1]) << " " << int(centre[2]);
    // The hint is over the first window shot and gone after the first key.
    const Rgb8Image hint = readRgb8(dir / "hint.png"), nohint = readRgb8(dir / "nohint.png");
    ASSERT_EQ(hint.width, 240 + 340);
    std::size_t bright = 0;  // the hint's light text on its dark band, in the image's top rows
    for (int y = 8; y < 30; ++y)
        for (int x = 0; x < 240; ++x) bright += hint.pixel(x, y)[1] > 200 && nohint.pixel(x, y)[1] < 100;
    EXPECT_GT(bright, 20u);
    const Rgb8Image shot = readRgb8(dir / "first.png");
    std::size_t sameAsShot = 0;  // the image region of the window shot under the hint is the image
    for (int y = 40; y < 240; ++y)
        for (int x = 0; x < 240; ++x)
            sameAsShot += std::equal(shot.pixel(x, y), shot.pixel(x, y) + 3, hint.pixel(x, y));
    EXPECT_EQ(sameAsShot, std::size_t(200 * 240));
}

namespace {

// The numbers after "world", "index", "density", "depth" in a pick line.
std::vector<double> numbersAfter(const std::string& line, const std::string& word, int n)
{
    std::vector<double> v;
    const auto at = line.find(" " + word + " ");
    if (at == std::string::npos) return v;
    std::istringstream in(line.substr(at + word.size() + 2));
    for (double x; int(v.size()) < n && in >> x;) v.push_back(x);
    return v;
}

}  // namespace

// HiDPI as X11 has it (a content scale, the framebuffer in window units):
// the panel and its text grow, the image stays 1:1 and is isocut-render's.
TEST(ViewSession, AUiScaleGrowsThePanelAndKeepsTheImage)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "scale.txt";
    std::ofstream(script) << "wait-cast\nscreenshot img\nwindow-shot win\nquit\n";
    const Session s = runViewer({"-g", "torus:res=48", "--size", "160x120", "--ui-scale", "2", "--script",
                                 script.string(), "--out", dir.string()},
                                dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    const Rgb8Image win = readRgb8(dir / "win.png"), img = readRgb8(dir / "img.png");
    EXPECT_EQ(win.width, 160 + 2 * 340);
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
    const auto r =
        runApp("isocut-render", {(dir / "img.json").string(), "-o", (dir / "ref.png").string(), "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readRgb8(dir / "ref.png"), img);
    // The panel's title bar is twice as tall: its colour reaches row 30 at
    // scale 2 (ImGui's default title bar is 19 rows at scale 1).
    const std::uint8_t* title = win.pixel(160 + 100, 30);
    const std::uint8_t* body = win.pixel(160 + 100, 60);
    EXPECT_NE(std::vector<std::uint8_t>(title, title + 3), std::vector<std::uint8_t>(body, body + 3));
    EXPECT_EQ(s.err.find("--ui-scale"), std::string::npos);
    const Session bad = runViewer({"--ui-scale", "9", "--script", script.string()}, dir);
    EXPECT_NE(bad.exitCode, 0);
}

TEST(ViewSession, PicksReportTheSurfaceOrCapUnderTheMouse)
{
    // The generated sphere (radius 0.75, value = 0.75 - |p|) with a keep cut
    // facing the viewer through the point under the mouse, caps on.
    const fs::path dir = scratchDir();
    const fs::path script = dir / "pick.txt";
    std::ofstream(script) << "wait-cast\npick 80 80\npick 2 2\nmove 80 80\nkey c\nkey k\n"
                             "drag left 80 80 80 50 3 ctrl\nwait-cast\n"  // the cut 30 pixels deeper
                             "pick 80 80\nmove 100 70\nwait 1\nwindow-shot overlay\nquit\n";
    const Session s = runViewer(
        {"-g", "sphere:res=48", "--size", "160x160", "--script", script.string(), "--out", dir.string()},
        dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    std::istringstream in(s.out);
    std::vector<std::string> picks;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("pick ", 0) == 0) picks.push_back(line);
    ASSERT_EQ(picks.size(), 3u) << s.out;
    // The sphere's front, on its surface: |world| = 0.75, density ~ T = 0.
    // One surface and no caps: the buffer keeps no crossings, so no "entering".
    EXPECT_NE(picks[0].find("pick 80 80: surface 1  world"), std::string::npos) << picks[0];
    const auto w = numbersAfter(picks[0], "world", 3), d = numbersAfter(picks[0], "density", 1);
    ASSERT_EQ(w.size(), 3u);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_NEAR(std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 0.75, 2.0 / 47);
    EXPECT_NEAR(d[0], 0.0, 1e-3);
    EXPECT_EQ(picks[1], "pick 2 2: nothing");
    // The cut through the front point, moved deeper, capped: the cap lies on
    // the same ray, further in, where the density is 0.75 - |p|.
    EXPECT_NE(picks[2].find("pick 80 80: cap of surface 1 on cut 0"), std::string::npos) << picks[2];
    const auto wc = numbersAfter(picks[2], "world", 3), dc = numbersAfter(picks[2], "density", 1);
    const auto dw = numbersAfter(picks[0], "depth", 1), dwc = numbersAfter(picks[2], "depth", 1);
    ASSERT_EQ(wc.size(), 3u);
    ASSERT_EQ(dc.size(), 1u);
    ASSERT_EQ(dwc.size(), 1u);
    const double r = std::sqrt(wc[0] * wc[0] + wc[1] * wc[1] + wc[2] * wc[2]);
    EXPECT_GT(dwc[0], dw[0] + 0.05);
    EXPECT_GT(dc[0], 0.05);
    EXPECT_NEAR(dc[0], 0.75 - r, 0.01);
    const Rgb8Image shot = readRgb8(dir / "overlay.png");
    EXPECT_EQ(shot.width, 160 + 340);
}

TEST(ViewSession, TwoClicksMeasureAndTheSegmentStaysOnTheVolumeAsItTurns)
{
    // A sphere sampled 41x41x21 over [-1, 1]^3, spacing 1:1:2 (0.05 across,
    // 0.1 along z): two
    // clicks while measuring ('d') join two surface points; the length printed
    // is the world distance between the picks there, and each shot (the
    // segment drawn into the image, then turned with the volume) equals
    // isocut-render of the scene saved with it, measurements included.
    const fs::path dir = scratchDir();
    const fs::path script = dir / "measure.txt";
    std::ofstream(script)
        << "wait-cast\npick 62 72\npick 98 92\nkey d\n"
           "move 62 72\npress left\nrelease left\nmove 98 92\npress left\nrelease left\n"
           "wait-cast\nscreenshot measured\n"
           "drag left 80 80 120 60 4\nwait-cast\nscreenshot turned\nwindow-shot panel\nquit\n";
    const Session s = runViewer({"-g", "sphere:res=41x41x21", "--size", "160x160", "--script",
                                 script.string(), "--out", dir.string()},
                                dir);
    checkSession(dir, script, s);
    std::istringstream in(s.out);
    std::vector<std::string> picks;
    double length = -1;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("pick ", 0) == 0) picks.push_back(line);
        if (line.rfind("measurement 1: ", 0) == 0) length = std::stod(line.substr(15));
    }
    ASSERT_EQ(picks.size(), 2u) << s.out;
    const auto a = numbersAfter(picks[0], "world", 3), b = numbersAfter(picks[1], "world", 3);
    ASSERT_EQ(a.size(), 3u) << picks[0];
    ASSERT_EQ(b.size(), 3u) << picks[1];
    const double want = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                  (a[2] - b[2]) * (a[2] - b[2]));
    EXPECT_GT(want, 0.2);
    EXPECT_NEAR(length, want, 1e-4);  // the picks print 6 digits
    const std::string saved = readAll(dir / "turned.json");
    EXPECT_NE(saved.find("\"measurements\""), std::string::npos);
    EXPECT_NE(saved.find("\"a\""), std::string::npos);
    // The segment is in the image: measurement-coloured pixels in both shots.
    for (const char* n : {"measured", "turned"}) {
        const Rgb8Image im = readRgb8(dir / (std::string(n) + ".png"));
        std::size_t yellow = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                const std::uint8_t* p = im.pixel(x, y);
                yellow += p[0] == 255 && p[1] == 214 && p[2] == 40;
            }
        EXPECT_GT(yellow, 60u) << n;
    }
}

TEST(ViewSession, TheLinkedSliceFollowsTheSelectedCutAndPicksOnItsPlane)
{
    // The generated sphere (value = 0.75 - |p|) with an x cut through the
    // centre, its slice shown ('l'): a click in the slice lands on the plane
    // with the field's value there; dragging the cut (sideways: its normal
    // is across the view) moves the slice with it.
    const fs::path dir = scratchDir();
    const fs::path script = dir / "slice.txt";
    std::ofstream(script) << "wait-cast\nkey x\nkey l\nwait 1\nslice-pick 150 150\nslice-pick 60 200\n"
                             "slice-shot first\nmove 80 80\ndrag left 80 80 110 80 4 ctrl\nwait 1\n"
                             "slice-pick 150 150\nslice-shot moved\nwindow-shot window\nquit\n";
    const Session s = runViewer(
        {"-g", "sphere:res=48", "--size", "160x160", "--script", script.string(), "--out", dir.string()},
        dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    std::istringstream in(s.out);
    std::vector<std::string> picks;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("slice-pick ", 0) == 0) picks.push_back(line);
    ASSERT_EQ(picks.size(), 3u) << s.out;
    for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(picks[std::size_t(i)]);
        const auto w = numbersAfter(picks[std::size_t(i)], "world", 3);
        const auto d = numbersAfter(picks[std::size_t(i)], "density", 1);
        ASSERT_EQ(w.size(), 3u);
        ASSERT_EQ(d.size(), 1u);
        if (i < 2) {
            EXPECT_NEAR(w[0], 0.0, 1e-6);  // on the plane x = 0
        } else {
            EXPECT_GT(std::abs(w[0]), 0.05);  // the plane moved
        }
        // Trilinear rounds the distance's cusp at the centre off by a few hundredths.
        EXPECT_NEAR(d[0], 0.75 - std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 0.05);
    }
    const Rgb8Image first = readRgb8(dir / "first.png"), moved = readRgb8(dir / "moved.png");
    EXPECT_GE(first.width, 64);
    EXPECT_EQ(first.width, first.height);
    EXPECT_NE(first, moved);
    // Each click also says what the 3D view shows on the ray through it: the
    // x = 0 plane is seen edge-on from +z, so the sphere's front.
    EXPECT_NE(picks[0].find("| in 3D: surface 1  world"), std::string::npos) << picks[0];
}

TEST(ViewSession, AClickInTheSliceOfACappedCutPicksThatPointIn3D)
{
    // A cut facing the viewer through the sphere, capped: the slice is the
    // cap, so a click in it is the 3D pick of the cap at the same point.
    const fs::path dir = scratchDir();
    const fs::path script = dir / "slice3d.txt";
    std::ofstream(script)
        << "wait-cast\nmove 80 80\nkey c\nkey k\ndrag left 80 80 80 50 3 ctrl\nwait-cast\nkey l\n"
           "wait 1\nslice-pick 140 160\nquit\n";
    const Session s = runViewer(
        {"-g", "sphere:res=48", "--size", "160x160", "--script", script.string(), "--out", dir.string()},
        dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    const auto at = s.out.find("slice-pick 140 160: ");
    ASSERT_NE(at, std::string::npos) << s.out;
    const std::string line = s.out.substr(at, s.out.find('\n', at) - at);
    const auto bar = line.find(" | in 3D: ");
    ASSERT_NE(bar, std::string::npos) << line;
    const std::string inSlice = line.substr(0, bar), in3d = line.substr(bar);
    EXPECT_NE(in3d.find("cap of surface 1 on cut 0"), std::string::npos) << line;
    const auto w = numbersAfter(inSlice, "world", 3), w3 = numbersAfter(in3d, "world", 3);
    ASSERT_EQ(w.size(), 3u);
    ASSERT_EQ(w3.size(), 3u);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(w[std::size_t(i)], w3[std::size_t(i)], 0.02) << line;  // a pixel apart at most
}

TEST(ViewSession, ABigScreenshotIsIsocutRenderAtKTimesTheImage)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "big.txt";
    std::ofstream(script) << "wait-cast\nscreenshot small\nbig-shot big 3\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x90", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("(360x270, isocut-render)"), std::string::npos) << s.out;
    const Rgb8Image big = readRgb8(dir / "big.png");
    EXPECT_EQ(big.width, 360);
    EXPECT_EQ(big.height, 270);
    EXPECT_TRUE(fs::exists(dir / "big.json"));
    // Its scene is the one shown: at scale 1 it renders the window's image.
    const auto r =
        runApp("isocut-render", {(dir / "big.json").string(), "-o", (dir / "one.png").string(), "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readRgb8(dir / "one.png"), readRgb8(dir / "small.png"));
}

// The inputs only the panel has (buttons, checkboxes, a click in the slice),
// clicked through ImGui as a person's click goes: each does what its key or
// script command does.
TEST(ViewSession, PanelClicksDoWhatTheirWidgetsSay)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "panel.txt";
    std::ofstream(script)
        << "wait-cast\nsave-scene before\nmove 60 350\nui-click facing\nwait-cast\nsave-scene cut\n"
           "ui-click caps\nwait-cast\nsave-scene caps\nkey l\nwait 2\nslice-pick 150 140\n"
           "ui-click slice 150 140\nui-click big-shot\nwait-jobs\nui-click turntable\n"
           "wait-jobs\nquit\n";
    // Tall enough for the whole panel.
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x700", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("script done: 0 GL error(s), 0 failure(s)"), std::string::npos) << s.out << s.err;
    const auto cuts = [&](const std::string& stem) { return readAll(dir / (stem + ".json")); };
    // "facing" adds a cut facing the viewer, as 'c' does.
    EXPECT_EQ(cuts("before").find("\"normal\""), std::string::npos);
    EXPECT_NE(cuts("cut").find("\"normal\""), std::string::npos);
    // The caps checkbox flips the caps.
    const bool capsBefore = cuts("cut").find("\"caps\": true") != std::string::npos;
    const bool capsAfter = cuts("caps").find("\"caps\": true") != std::string::npos;
    EXPECT_NE(capsBefore, capsAfter) << cuts("cut") << cuts("caps");
    // A click in the slice image picks what slice-pick picks at that pixel.
    std::vector<std::string> lines;
    std::istringstream out(s.out);
    for (std::string l; std::getline(out, l);)
        if (l.rfind("slice-pick 150 140:", 0) == 0) lines.push_back(l);
    ASSERT_EQ(lines.size(), 2u) << s.out;
    EXPECT_EQ(lines[0], lines[1]);
    EXPECT_EQ(lines[0].find("nan"), std::string::npos) << lines[0];  // a point inside the volume
    // The buttons write isocut-render's big screenshot (x4, the default) and turntable (72 frames).
    const Rgb8Image big = readRgb8(dir / "isocut-view-1-x4.png");
    EXPECT_EQ(big.width, 480);
    EXPECT_EQ(big.height, 2800);
    EXPECT_TRUE(fs::exists(dir / "isocut-view-turntable-2-0071.png"));
    EXPECT_FALSE(fs::exists(dir / "isocut-view-turntable-2-0072.png"));
}

TEST(ViewSession, APanelClickOnAHiddenPanelIsAScriptFailure)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "hidden.txt";
    std::ofstream(script) << "wait-cast\nkey f2\nwait 1\nui-click caps\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x90", "--script", script.string(), "--out", dir.string()}, dir);
    EXPECT_NE(s.exitCode, 0);
    EXPECT_NE(s.err.find("ui-click caps: that widget is not on the panel now (the panel is hidden)"),
              std::string::npos)
        << s.err;
}

TEST(ViewSession, ATurntableOfTheSceneShownStartsOnTheView)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "spin.txt";
    std::ofstream(script) << "wait-cast\nkey b\nwait-cast\nscreenshot view\nturntable spin 6\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x90", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("(6 frames, isocut-render"), std::string::npos) << s.out;
    ASSERT_TRUE(fs::exists(dir / "spin-0005.png"));
    EXPECT_FALSE(fs::exists(dir / "spin-0006.png"));
    EXPECT_EQ(readRgb8(dir / "spin-0000.png"), readRgb8(dir / "view.png"));
    EXPECT_NE(readRgb8(dir / "spin-0002.png"), readRgb8(dir / "view.png"));
}

TEST(ViewSession, ARecordedCameraPathRendersAsFramesEndingOnTheLastView)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "path.txt";
    std::ofstream(script)
        << "wait-cast\nkey v\ndrag left 60 60 100 40 5\nscroll 1\nwait 1\nkey v\nwait-cast\n"
           "screenshot last\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x90", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("path of 7 views: isocut-render"), std::string::npos)
        << s.out;  // start, 5 steps, wheel
    const auto r = runApp("isocut-render",
                          {(dir / "isocut-view-path-1.json").string(), "--camera-path",
                           (dir / "isocut-view-path-1.txt").string(), "-o", (dir / "frame.png").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir / "frame-0006.png"));
    EXPECT_FALSE(fs::exists(dir / "frame-0007.png"));
    EXPECT_EQ(readRgb8(dir / "frame-0006.png"), readRgb8(dir / "last.png"));
    EXPECT_NE(readRgb8(dir / "frame-0000.png"), readRgb8(dir / "last.png"));
}

TEST(ViewSession, BenchOrbitTurnsTheViewAndTimesEachFullFrame)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "orbit.txt";
    // Each step waits for its full frame, so under a budget no machine can
    // exceed (ten minutes) no step casts a preview; the steps that always
    // preview do.
    std::ofstream(script) << "wait-cast\nscreenshot before\npreview-budget 600000\nbench-orbit 3\n"
                             "screenshot after\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "120x90", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("bench-orbit 120x90, 3 steps a mode"), std::string::npos) << s.out;
    const std::size_t always = s.out.find("event-to-full-frame, a preview every step  median");
    ASSERT_NE(always, std::string::npos) << s.out;
    EXPECT_NE(s.out.find("(3 of 3 steps previewed)", always), std::string::npos) << s.out;
    const std::size_t budgeted = s.out.find("event-to-full-frame, preview budget 600000 ms  median");
    ASSERT_NE(budgeted, std::string::npos) << s.out;
    EXPECT_NE(s.out.find("(0 of 3 steps previewed)", budgeted), std::string::npos) << s.out;
    // Three steps of 2 degrees: the view has turned, and the frame shown is the full one.
    EXPECT_NE(readRgb8(dir / "before.png"), readRgb8(dir / "after.png"));
    EXPECT_EQ(s.out.find("(preview)"), std::string::npos) << s.out;
}

// A moving view shows images cast directly with the cut, and the hit buffer
// follows once it rests: the default scene (shells, a carved corner, caps)
// turned with the buffer held back shows the image pass; a cut added then (at
// the ball under the mouse, capping the shell around it) is
// cast into a new image, and that is the same picture, pixel for pixel, as
// the buffer's extraction after the release.
TEST(ViewSession, AMovingViewShowsTheImagePassAndTheBufferGivesTheSamePicture)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "moving.txt";
    // A cut added while the image is shown is cast into a new image at once.
    // Picks while the image is shown come from one ray's hits, the same as the buffer's.
    std::ofstream(script)
        << "wait-cast\nscreenshot before\nhold-buffer on\n"
           "drag left 80 80 110 60 3\nwait-cast\nscreenshot moving\n"
           "move 100 70\nkey c\nwait 1\nwait-cast\nscreenshot cut\npick 100 70\npick 60 50\n"
           "hold-buffer off\nwait-cast\nscreenshot rest\npick 100 70\npick 60 50\nquit\n";
    const Session s =
        runViewer({"--size", "200x160", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("moving.png (image pass)"), std::string::npos) << s.out;
    EXPECT_EQ(s.out.find("rest.png (image pass)"), std::string::npos) << s.out;
    // Each pick is printed twice, during the image pass and from the buffer: the same lines.
    for (const std::string at : {"pick 100 70:", "pick 60 50:"}) {
        const std::size_t first = s.out.find(at), second = s.out.find(at, first + 1);
        ASSERT_NE(second, std::string::npos) << s.out;
        const std::string a = s.out.substr(first, s.out.find('\n', first) - first),
                          b = s.out.substr(second, s.out.find('\n', second) - second);
        EXPECT_EQ(a, b);
        EXPECT_EQ(a.find("nothing"), std::string::npos) << a;
    }
    EXPECT_NE(s.out.find("pick 60 50: cap of shell on cut 3"), std::string::npos)
        << s.out;  // the new cut's face
    EXPECT_NE(s.out.find("cut.png (image pass)"), std::string::npos) << s.out;
    const Rgb8Image moving = readRgb8(dir / "moving.png"), cut = readRgb8(dir / "cut.png"),
                    rest = readRgb8(dir / "rest.png");
    EXPECT_NE(readRgb8(dir / "before.png"), moving);
    EXPECT_NE(moving, cut);  // the new cut shows before the buffer comes
    const ImageDifference d = compareImages(cut, rest);
    EXPECT_TRUE(d.identical()) << d.pixelsOverTolerance << " pixels differ";
}

// While the view is dragged its hit buffer is not cast (the next move would
// supersede it; casting it would only slow the next image pass): a wait in
// the middle of a drag gets the image pass, and the release brings the buffer.
TEST(ViewSession, ADragOfTheViewHoldsTheBufferUntilTheRelease)
{
    const fs::path dir = scratchDir();
    const fs::path script = dir / "held.txt";
    std::ofstream(script) << "wait-cast\nmove 80 80\npress left\nmove 95 72\nmove 110 60\nwait-cast\n"
                             "screenshot held\nrelease left\nwait-cast\nscreenshot released\nquit\n";
    const Session s = runViewer(
        {"-g", "torus:res=48", "--size", "200x160", "--script", script.string(), "--out", dir.string()}, dir);
    ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_NE(s.out.find("held.png (image pass)"), std::string::npos) << s.out;
    EXPECT_EQ(s.out.find("released.png (image pass)"), std::string::npos) << s.out;
    EXPECT_NE(s.out.find("released.png"), std::string::npos) << s.out;
    // The same view, from the image pass and from the buffer: the same picture.
    const ImageDifference d = compareImages(readRgb8(dir / "held.png"), readRgb8(dir / "released.png"));
    EXPECT_TRUE(d.identical()) << d.pixelsOverTolerance << " pixels differ";
}

// The reader flags on isocut-view as on the other apps: a DICOM series
// opened with --format, --series and --keep-tilt. The scenes the session
// saves carry them, so isocut-render of each gives the shot.
TEST(ViewSession, OpensADicomSeriesWithTheReaderFlags)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    const fs::path dir = scratchDir();
    const fs::path script = dir / "dicom.txt";
    std::ofstream(script) << "wait-cast\nscreenshot first\ndrag left 80 60 110 50 3\nwait-cast\n"
                             "screenshot turned\nquit\n";
    const Session s =
        runViewer({(vols / "dicom_ct").string(), "--format", "dicom", "--series", "0", "--keep-tilt", "-T",
                   "300", "--size", "160x120", "--script", script.string(), "--out", dir.string()},
                  dir);
    checkSession(dir, script, s);
    const std::string saved = readAll(dir / "first.json");
    EXPECT_NE(saved.find("\"keep_tilt\": true"), std::string::npos) << saved;
    EXPECT_NE(saved.find("\"series\": \"0\""), std::string::npos) << saved;
    EXPECT_NE(saved.find("\"format\": \"dicom\""), std::string::npos) << saved;
}
