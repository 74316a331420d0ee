#include "viewer/script.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <string>

using namespace isocut;
using Kind = ScriptEvent::Kind;

namespace {

std::string errorOf(const std::string& text)
{
    try {
        parseScript(text, "s.txt");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Script, ParsesEveryCommand)
{
    const auto ev = parseScript("# a session\n"
                                "move 10 20.5\n"
                                "\n"
                                "press right shift ctrl  # trailing comment\n"
                                "release right\n"
                                "scroll -2\n"
                                "key F1\n"
                                "key delete alt\n"
                                "wait 3\n"
                                "wait-cast\n"
                                "screenshot orbit\n"
                                "save-scene cut\n"
                                "window-shot panel\n"
                                "bench-drag 50\n"
                                "resize 800 600\n"
                                "pick 12 34.5\n"
                                "slice-pick 5 6\n"
                                "slice-shot sl\n"
                                "big-shot big 3\n"
                                "turntable spin 24\n"
                                "bench-slice 40 512\n"
                                "preview-budget 100\n"
                                "quit\n",
                                "s.txt");
    ASSERT_EQ(ev.size(), 21u);
    EXPECT_EQ(ev[0].kind, Kind::Move);
    EXPECT_EQ(ev[0].x, 10);
    EXPECT_EQ(ev[0].y, 20.5);
    EXPECT_EQ(ev[0].line, 2);
    EXPECT_EQ(ev[1].kind, Kind::Press);
    EXPECT_EQ(ev[1].button, MouseButton::Right);
    EXPECT_EQ(ev[1].mods, kModShift | kModCtrl);
    EXPECT_EQ(ev[1].line, 4);
    EXPECT_EQ(ev[2].kind, Kind::Release);
    EXPECT_EQ(ev[2].mods, 0);
    EXPECT_EQ(ev[3].kind, Kind::Scroll);
    EXPECT_EQ(ev[3].y, -2);
    EXPECT_EQ(ev[4].kind, Kind::Key);
    EXPECT_EQ(ev[4].key, 290);
    EXPECT_EQ(ev[5].key, 261);
    EXPECT_EQ(ev[5].mods, kModAlt);
    EXPECT_EQ(ev[6].kind, Kind::Wait);
    EXPECT_EQ(ev[6].count, 3);
    EXPECT_EQ(ev[7].kind, Kind::WaitCast);
    EXPECT_EQ(ev[8].kind, Kind::Screenshot);
    EXPECT_EQ(ev[8].name, "orbit");
    EXPECT_EQ(ev[9].kind, Kind::SaveScene);
    EXPECT_EQ(ev[9].name, "cut");
    EXPECT_EQ(ev[10].kind, Kind::WindowShot);
    EXPECT_EQ(ev[10].name, "panel");
    EXPECT_EQ(ev[11].kind, Kind::BenchDrag);
    EXPECT_EQ(ev[11].count, 50);
    EXPECT_EQ(ev[12].kind, Kind::Resize);
    EXPECT_EQ(ev[12].x, 800);
    EXPECT_EQ(ev[12].y, 600);
    EXPECT_EQ(ev[13].kind, Kind::Pick);
    EXPECT_EQ(ev[13].x, 12);
    EXPECT_EQ(ev[13].y, 34.5);
    EXPECT_EQ(ev[14].kind, Kind::SlicePick);
    EXPECT_EQ(ev[14].y, 6);
    EXPECT_EQ(ev[15].kind, Kind::SliceShot);
    EXPECT_EQ(ev[15].name, "sl");
    EXPECT_EQ(ev[16].kind, Kind::BigShot);
    EXPECT_EQ(ev[16].name, "big");
    EXPECT_EQ(ev[16].count, 3);
    EXPECT_EQ(ev[17].kind, Kind::Turntable);
    EXPECT_EQ(ev[17].name, "spin");
    EXPECT_EQ(ev[17].count, 24);
    EXPECT_EQ(ev[18].kind, Kind::BenchSlice);
    EXPECT_EQ(ev[18].count, 40);
    EXPECT_EQ(ev[18].key, 512);
    EXPECT_EQ(ev[19].kind, Kind::PreviewBudget);
    EXPECT_EQ(ev[19].count, 100);
    EXPECT_EQ(ev[20].kind, Kind::Quit);
}

TEST(Script, DragExpandsIntoPressMovesAndRelease)
{
    const auto ev = parseScript("drag middle 0 0 30 -60 3 shift", "s.txt");
    // move, press, 3 x (move, wait 1), release
    ASSERT_EQ(ev.size(), 9u);
    EXPECT_EQ(ev[0].kind, Kind::Move);
    EXPECT_EQ(ev[1].kind, Kind::Press);
    EXPECT_EQ(ev[1].button, MouseButton::Middle);
    EXPECT_EQ(ev[1].mods, kModShift);
    for (int s = 1; s <= 3; ++s) {
        const ScriptEvent& m = ev[std::size_t(2 * s)];
        EXPECT_EQ(m.kind, Kind::Move);
        EXPECT_DOUBLE_EQ(m.x, 10.0 * s);
        EXPECT_DOUBLE_EQ(m.y, -20.0 * s);
        EXPECT_EQ(ev[std::size_t(2 * s + 1)].kind, Kind::Wait);
        EXPECT_EQ(ev[std::size_t(2 * s + 1)].count, 1);
    }
    EXPECT_EQ(ev[8].kind, Kind::Release);
    EXPECT_EQ(ev[8].button, MouseButton::Middle);
}

TEST(Script, KeyCodesAreGlfws)
{
    EXPECT_EQ(keyCode("a"), 'A');
    EXPECT_EQ(keyCode("Z"), 'Z');
    EXPECT_EQ(keyCode("7"), '7');
    EXPECT_EQ(keyCode("f12"), 301);
    EXPECT_EQ(keyCode("escape"), 256);
    EXPECT_EQ(keyCode("space"), 32);
    EXPECT_EQ(keyCode("f13"), -1);
    EXPECT_EQ(keyCode("f"), 'F');
    EXPECT_EQ(keyCode("ff"), -1);
    EXPECT_EQ(keyCode("shift"), -1);
}

TEST(Script, PanelClicksNameAKnownWidget)
{
    const auto ev = parseScript("ui-click big-shot\nui-click Slice 12 30.5\nwait-jobs\n", "s.txt");
    ASSERT_EQ(ev.size(), 3u);
    EXPECT_EQ(ev[0].kind, Kind::UiClick);
    EXPECT_EQ(ev[0].name, "big-shot");
    EXPECT_EQ(ev[0].count, 0);  // its centre
    EXPECT_EQ(ev[1].name, "slice");
    EXPECT_EQ(ev[1].count, 1);
    EXPECT_EQ(ev[1].x, 12);
    EXPECT_EQ(ev[1].y, 30.5);
    EXPECT_EQ(ev[2].kind, Kind::WaitJobs);
    for (const std::string& id : uiWidgets()) EXPECT_NO_THROW(parseScript("ui-click " + id + "\n", "s.txt"));
    EXPECT_EQ(errorOf("ui-click"), "s.txt:1: expected 'ui-click WIDGET [X Y]'");
    EXPECT_EQ(errorOf("ui-click slice 3"), "s.txt:1: ui-click slice takes both X and Y or neither");
    EXPECT_EQ(errorOf("ui-click slice 3 y"), "s.txt:1: 'y' is not a number");
    const std::string unknown = errorOf("ui-click launch");
    EXPECT_EQ(unknown.rfind("s.txt:1: unknown widget 'launch' (known: big-shot, turntable, caps,", 0), 0u)
        << unknown;
    EXPECT_EQ(errorOf("wait-jobs 2"), "s.txt:1: expected 'wait-jobs'");
}

TEST(Script, ErrorsNameTheLineAndTheProblem)
{
    EXPECT_EQ(errorOf("wait 1\njump 3"), "s.txt:2: unknown command 'jump'");
    EXPECT_EQ(errorOf("move 1"), "s.txt:1: expected 'move X Y'");
    EXPECT_EQ(errorOf("move 1 x"), "s.txt:1: 'x' is not a number");
    EXPECT_EQ(errorOf("move 1 2e99"), "s.txt:1: '2e99' is not a number");
    EXPECT_EQ(errorOf("wait -1"), "s.txt:1: '-1' is not a count (a whole number >= 0)");
    EXPECT_EQ(errorOf("wait 1.5"), "s.txt:1: '1.5' is not a count (a whole number >= 0)");
    EXPECT_EQ(errorOf("press thumb"), "s.txt:1: unknown mouse button 'thumb' (left, right, middle)");
    EXPECT_EQ(errorOf("press left meta"), "s.txt:1: unknown modifier 'meta' (shift, ctrl, alt)");
    EXPECT_EQ(errorOf("key hyper"), "s.txt:1: unknown key 'hyper'");
    EXPECT_EQ(errorOf("drag left 0 0 1 1 0"), "s.txt:1: a drag needs at least 1 step");
    EXPECT_EQ(errorOf("screenshot ../x"), "s.txt:1: '../x': a file name without directories is expected");
    EXPECT_EQ(errorOf("bench-drag 0"), "s.txt:1: bench-drag needs at least 1 drag");
    EXPECT_EQ(errorOf("bench-orbit 0"), "s.txt:1: bench-orbit needs at least 1 step");
    const std::vector<ScriptEvent> orbit = parseScript("bench-orbit 30\n", "s.txt");
    ASSERT_EQ(orbit.size(), 1u);
    EXPECT_EQ(orbit[0].kind, ScriptEvent::Kind::BenchOrbit);
    EXPECT_EQ(orbit[0].count, 30);
    EXPECT_EQ(errorOf("wait-cast now"), "s.txt:1: expected 'wait-cast'");
    EXPECT_EQ(errorOf("resize 800"), "s.txt:1: expected 'resize W H'");
    EXPECT_EQ(errorOf("pick 1"), "s.txt:1: expected 'pick X Y'");
    EXPECT_EQ(errorOf("big-shot b 17"), "s.txt:1: big-shot scale 17: expected 1..16");
    EXPECT_EQ(errorOf("turntable t 0"), "s.txt:1: turntable of 0 frames: expected 1..100000");
    EXPECT_EQ(errorOf("bench-slice 3 8"), "s.txt:1: bench-slice size 8: expected 16..4096");
    EXPECT_EQ(errorOf("big-shot a/b 2"), "s.txt:1: 'a/b': a file name without directories is expected");
    EXPECT_EQ(errorOf("resize 0 600"), "s.txt:1: a window of 0x600 pixels (1..8192 each)");
    EXPECT_EQ(errorOf("resize 80.5 600"), "s.txt:1: '80.5' is not a count (a whole number >= 0)");
    EXPECT_THROW(loadScript("/nonexistent/session.txt"), Error);
}
