#include "viewer/script.h"

#include "util/error.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>

namespace isocut {

namespace {

std::string lower(std::string_view s)
{
    std::string r(s);
    std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return r;
}

struct Named {
    const char* name;
    int code;
};

// GLFW 3.3's key codes (include/GLFW/glfw3.h); apps/view static_asserts them.
constexpr Named kKeys[] = {
    {"space", 32},   {"comma", 44},     {"minus", 45}, {"period", 46},     {"equal", 61},
    {"escape", 256}, {"enter", 257},    {"tab", 258},  {"backspace", 259}, {"insert", 260},
    {"delete", 261}, {"right", 262},    {"left", 263}, {"down", 264},      {"up", 265},
    {"pageup", 266}, {"pagedown", 267}, {"home", 268}, {"end", 269},
};

class Line {
  public:
    Line(const std::string& where, std::vector<std::string> words) : where_(where), words_(std::move(words))
    {
    }

    std::size_t size() const { return words_.size(); }
    const std::string& word(std::size_t i) const { return words_[i]; }

    void expectCount(std::size_t lo, std::size_t hi, const char* usage) const
    {
        if (words_.size() < lo || words_.size() > hi) fail(std::string("expected '") + usage + "'");
    }
    double number(std::size_t i) const
    {
        const std::string& w = words_[i];
        double v = 0;
        const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
        if (ec != std::errc() || p != w.data() + w.size() || !(v == v) || v > 1e9 || v < -1e9)
            fail("'" + w + "' is not a number");
        return v;
    }
    int count(std::size_t i) const
    {
        const double v = number(i);
        if (v < 0 || v != double(int(v))) fail("'" + words_[i] + "' is not a count (a whole number >= 0)");
        return int(v);
    }
    MouseButton button(std::size_t i) const
    {
        const std::string b = lower(words_[i]);
        if (b == "left") return MouseButton::Left;
        if (b == "right") return MouseButton::Right;
        if (b == "middle") return MouseButton::Middle;
        fail("unknown mouse button '" + words_[i] + "' (left, right, middle)");
    }
    int mods(std::size_t from) const
    {
        int m = 0;
        for (std::size_t i = from; i < words_.size(); ++i) {
            const std::string w = lower(words_[i]);
            if (w == "shift")
                m |= kModShift;
            else if (w == "ctrl")
                m |= kModCtrl;
            else if (w == "alt")
                m |= kModAlt;
            else
                fail("unknown modifier '" + words_[i] + "' (shift, ctrl, alt)");
        }
        return m;
    }
    [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ": " + what); }

  private:
    std::string where_;
    std::vector<std::string> words_;
};

}  // namespace

const std::vector<std::string>& uiWidgets()
{
    static const std::vector<std::string> ids = {
        "big-shot", "turntable", "caps",  "facing",     "x",
        "y",        "z",         "box",   "wedge",      "keep-carve",
        "delete",   "slice-on",  "slice", "slice-auto", "clear-measurements"};
    return ids;
}

int keyCode(std::string_view name)
{
    const std::string n = lower(name);
    if (n.size() == 1 && n[0] >= 'a' && n[0] <= 'z') return 'A' + (n[0] - 'a');
    if (n.size() == 1 && n[0] >= '0' && n[0] <= '9') return n[0];
    if (n.size() >= 2 && n[0] == 'f') {
        int f = 0;
        const auto [p, ec] = std::from_chars(n.data() + 1, n.data() + n.size(), f);
        if (ec == std::errc() && p == n.data() + n.size() && f >= 1 && f <= 12) return 289 + f;  // F1 = 290
    }
    for (const Named& k : kKeys)
        if (n == k.name) return k.code;
    return -1;
}

std::vector<ScriptEvent> parseScript(std::string_view text, const std::string& name)
{
    std::vector<ScriptEvent> events;
    std::istringstream in{std::string(text)};
    std::string raw;
    int lineNo = 0;
    while (std::getline(in, raw)) {
        ++lineNo;
        if (const auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
        std::istringstream ws(raw);
        std::vector<std::string> words;
        for (std::string w; ws >> w;) words.push_back(w);
        if (words.empty()) continue;
        const Line line(name + ":" + std::to_string(lineNo), words);
        const std::string cmd = lower(words[0]);
        ScriptEvent e;
        e.line = lineNo;
        auto push = [&](ScriptEvent::Kind k) {
            e.kind = k;
            events.push_back(e);
        };
        if (cmd == "move") {
            line.expectCount(3, 3, "move X Y");
            e.x = line.number(1);
            e.y = line.number(2);
            push(ScriptEvent::Kind::Move);
        } else if (cmd == "press" || cmd == "release") {
            line.expectCount(2, 5, "press|release BUTTON [shift] [ctrl] [alt]");
            e.button = line.button(1);
            e.mods = line.mods(2);
            push(cmd == "press" ? ScriptEvent::Kind::Press : ScriptEvent::Kind::Release);
        } else if (cmd == "drag") {
            line.expectCount(7, 10, "drag BUTTON X0 Y0 X1 Y1 STEPS [MOD...]");
            const MouseButton b = line.button(1);
            const double x0 = line.number(2), y0 = line.number(3), x1 = line.number(4), y1 = line.number(5);
            const int steps = line.count(6);
            if (steps < 1) line.fail("a drag needs at least 1 step");
            e.mods = line.mods(7);
            e.button = b;
            e.x = x0;
            e.y = y0;
            push(ScriptEvent::Kind::Move);
            push(ScriptEvent::Kind::Press);
            for (int s = 1; s <= steps; ++s) {
                const double f = double(s) / steps;
                e.x = x0 + (x1 - x0) * f;
                e.y = y0 + (y1 - y0) * f;
                push(ScriptEvent::Kind::Move);
                // One frame per step, as a person's drag spans frames.
                ScriptEvent w;
                w.kind = ScriptEvent::Kind::Wait;
                w.count = 1;
                w.line = lineNo;
                events.push_back(w);
            }
            push(ScriptEvent::Kind::Release);
        } else if (cmd == "scroll") {
            line.expectCount(2, 2, "scroll DY");
            e.y = line.number(1);
            push(ScriptEvent::Kind::Scroll);
        } else if (cmd == "key") {
            line.expectCount(2, 5, "key NAME [MOD...]");
            e.key = keyCode(words[1]);
            if (e.key < 0) line.fail("unknown key '" + words[1] + "'");
            e.mods = line.mods(2);
            push(ScriptEvent::Kind::Key);
        } else if (cmd == "wait") {
            line.expectCount(2, 2, "wait N");
            e.count = line.count(1);
            push(ScriptEvent::Kind::Wait);
        } else if (cmd == "wait-cast") {
            line.expectCount(1, 1, "wait-cast");
            push(ScriptEvent::Kind::WaitCast);
        } else if (cmd == "hold-buffer") {
            line.expectCount(2, 2, "hold-buffer on|off");
            if (words[1] != "on" && words[1] != "off") line.fail("hold-buffer takes on or off");
            e.count = words[1] == "on" ? 1 : 0;
            push(ScriptEvent::Kind::HoldBuffer);
        } else if (cmd == "preview-budget") {
            line.expectCount(2, 2, "preview-budget MS");
            e.count = line.count(1);
            push(ScriptEvent::Kind::PreviewBudget);
        } else if (cmd == "ui-click") {
            line.expectCount(2, 4, "ui-click WIDGET [X Y]");
            e.name = lower(words[1]);
            const auto& ids = uiWidgets();
            if (std::find(ids.begin(), ids.end(), e.name) == ids.end()) {
                std::string known;
                for (const std::string& id : ids) known += (known.empty() ? "" : ", ") + id;
                line.fail("unknown widget '" + words[1] + "' (known: " + known + ")");
            }
            if (words.size() == 3) line.fail("ui-click " + words[1] + " takes both X and Y or neither");
            if (words.size() == 4) {
                e.x = line.number(2);
                e.y = line.number(3);
                e.count = 1;  // at (X, Y) from the widget's top-left corner, else its centre
            }
            push(ScriptEvent::Kind::UiClick);
        } else if (cmd == "wait-jobs") {
            line.expectCount(1, 1, "wait-jobs");
            push(ScriptEvent::Kind::WaitJobs);
        } else if (cmd == "slice-pick") {
            line.expectCount(3, 3, "slice-pick X Y");
            e.x = line.number(1);
            e.y = line.number(2);
            push(ScriptEvent::Kind::SlicePick);
        } else if (cmd == "screenshot" || cmd == "window-shot" || cmd == "save-scene" ||
                   cmd == "slice-shot") {
            line.expectCount(2, 2, (cmd + " NAME").c_str());
            e.name = words[1];
            if (e.name.find('/') != std::string::npos || e.name == "." || e.name == "..")
                line.fail("'" + e.name + "': a file name without directories is expected");
            push(cmd == "screenshot"    ? ScriptEvent::Kind::Screenshot
                 : cmd == "window-shot" ? ScriptEvent::Kind::WindowShot
                 : cmd == "slice-shot"  ? ScriptEvent::Kind::SliceShot
                                        : ScriptEvent::Kind::SaveScene);
        } else if (cmd == "bench-drag") {
            line.expectCount(2, 2, "bench-drag N");
            e.count = line.count(1);
            if (e.count < 1) line.fail("bench-drag needs at least 1 drag");
            push(ScriptEvent::Kind::BenchDrag);
        } else if (cmd == "bench-orbit") {
            line.expectCount(2, 2, "bench-orbit N");
            e.count = line.count(1);
            if (e.count < 1) line.fail("bench-orbit needs at least 1 step");
            push(ScriptEvent::Kind::BenchOrbit);
        } else if (cmd == "pick") {
            line.expectCount(3, 3, "pick X Y");
            e.x = line.number(1);
            e.y = line.number(2);
            push(ScriptEvent::Kind::Pick);
        } else if (cmd == "big-shot") {
            line.expectCount(3, 3, "big-shot NAME K");
            e.name = words[1];
            if (e.name.find('/') != std::string::npos || e.name == "." || e.name == "..")
                line.fail("'" + e.name + "': a file name without directories is expected");
            e.count = line.count(2);
            if (e.count < 1 || e.count > 16) line.fail("big-shot scale " + words[2] + ": expected 1..16");
            push(ScriptEvent::Kind::BigShot);
        } else if (cmd == "turntable") {
            line.expectCount(3, 3, "turntable NAME N");
            e.name = words[1];
            if (e.name.find('/') != std::string::npos || e.name == "." || e.name == "..")
                line.fail("'" + e.name + "': a file name without directories is expected");
            e.count = line.count(2);
            if (e.count < 1 || e.count > 100000)
                line.fail("turntable of " + words[2] + " frames: expected 1..100000");
            push(ScriptEvent::Kind::Turntable);
        } else if (cmd == "resize") {
            line.expectCount(3, 3, "resize W H");
            e.x = line.count(1);
            e.y = line.count(2);
            if (e.x < 1 || e.y < 1 || e.x > 8192 || e.y > 8192)
                line.fail("a window of " + words[1] + "x" + words[2] + " pixels (1..8192 each)");
            push(ScriptEvent::Kind::Resize);
        } else if (cmd == "bench-slice") {
            line.expectCount(3, 3, "bench-slice N SIZE");
            e.count = line.count(1);
            e.key = line.count(2);
            if (e.count < 1) line.fail("bench-slice needs at least 1 slice");
            if (e.key < 16 || e.key > 4096) line.fail("bench-slice size " + words[2] + ": expected 16..4096");
            push(ScriptEvent::Kind::BenchSlice);
        } else if (cmd == "quit") {
            line.expectCount(1, 1, "quit");
            push(ScriptEvent::Kind::Quit);
        } else {
            line.fail("unknown command '" + words[0] + "'");
        }
    }
    return events;
}

std::vector<ScriptEvent> loadScript(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string() + ": cannot open the script");
    std::ostringstream s;
    s << in.rdbuf();
    return parseScript(s.str(), file.filename().string());
}

}  // namespace isocut
