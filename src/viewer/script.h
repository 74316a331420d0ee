// A recorded viewer session: the input events `isocut-view --script FILE`
// replays, one per line, so that a session runs the same way on any machine.
// Nothing here depends on time: waits are counted in frames, and "wait-cast"
// blocks until the background cast of the current view is complete, so a
// screenshot always shows the same image however fast the machine is.
//
//   # comment                     blank lines and comments are skipped
//   move X Y                      mouse to window pixel (X, Y), y = 0 the top
//   press left|right|middle [MOD...]    MOD: shift ctrl alt
//   release left|right|middle
//   drag BUTTON X0 Y0 X1 Y1 STEPS [MOD...]  press at 0, STEPS moves, release at 1
//   scroll DY                     wheel (positive = away from the user)
//   key NAME [MOD...]             press and release: a..z 0..9 f1..f12 escape
//                                 enter tab backspace delete insert left right
//                                 up down pageup pagedown home end space
//                                 minus equal comma period
//   wait N                        render N frames
//   wait-cast                     until the cast of the current view is done (its hit
//                                 buffer; with hold-buffer on, or while a button drags
//                                 the view, its full image)
//   hold-buffer on|off            on: the view's hit buffer is not cast (a moving view's
//                                 image pass stays shown, as when the next event comes first)
//   preview-budget MS             as isocut-view --preview-budget: skip a view's preview when
//                                 the view before reached its full image within MS (0: never)
//   screenshot NAME               NAME.png (the image region) + NAME.json (the scene shown)
//   save-scene NAME               NAME.json only
//   window-shot NAME              NAME.png of the whole window, panel included
//   bench-drag N                  N cut drags, each timed from event to frame on screen
//   bench-orbit N                 N rounds of orbit steps of 2 degrees, each timed from the
//                                 event to the full-resolution frame on screen (preview and
//                                 full image, the buffer held as during a drag): a step with
//                                 a preview, one under the preview budget, one via the buffer
//   bench-slice N S               N linked slices of S x S along a dragged cut, each timed
//   pick X Y                      mouse to (X, Y) and print what is picked there (viewer/pick.h)
//   slice-pick X Y                click pixel (X, Y) of the linked slice ('l') and print its point
//   slice-shot NAME               NAME.png of the linked slice image
//   ui-click WIDGET [X Y]         a left click given to the panel (ImGui) on one of its
//                                 widgets (uiWidgets()), at its centre or at (X, Y) from its
//                                 top-left corner in panel units: the path a person's click takes
//   wait-jobs                     until the background big screenshot or turntable is written
//   big-shot NAME K               NAME.png: isocut-render of the scene shown at K x the image
//                                 size (1..16), NAME.json its scene; waits for it
//   turntable NAME N              NAME-0000.png ...: isocut-render --turntable N of the scene shown
//   resize W H                    the window to W x H pixels (the render area follows;
//                                 the viewer waits until the window has that size)
//   quit
//
// Key codes are GLFW's (printable keys are their upper-case ASCII), so the
// library stays free of GLFW and the viewer checks the table at compile time.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace isocut {

enum class MouseButton { Left = 0, Right = 1, Middle = 2 };

// Bits as GLFW's GLFW_MOD_* values.
inline constexpr int kModShift = 0x1;
inline constexpr int kModCtrl = 0x2;
inline constexpr int kModAlt = 0x4;

struct ScriptEvent {
    enum class Kind {
        Move,
        Press,
        Release,
        Scroll,
        Key,
        Wait,
        WaitCast,
        HoldBuffer,
        PreviewBudget,
        Screenshot,
        WindowShot,
        SaveScene,
        BenchDrag,
        BenchOrbit,
        Resize,
        Pick,
        SlicePick,
        SliceShot,
        BigShot,
        Turntable,
        BenchSlice,
        UiClick,
        WaitJobs,
        Quit
    };
    Kind kind = Kind::Wait;
    double
        x = 0,
        y = 0;  // Move, Pick: window pixels; SlicePick: slice pixels; Scroll: y = wheel steps; Resize: W, H
    MouseButton button = MouseButton::Left;
    int mods = 0;
    int key = 0;       // GLFW key code; BenchSlice: the slice size
    int count = 0;     // Wait: frames; BenchDrag/BenchOrbit: steps; BigShot: scale; Turntable: frames;
                       // PreviewBudget: milliseconds
    std::string name;  // Screenshot / WindowShot / SaveScene / SliceShot / BigShot / Turntable: file stem;
                       // UiClick: the widget (count 1: at x, y in it)
    int line = 0;      // 1-based line in the script, for messages
};

// Parses script text; name starts every message ("session.txt:3: ..."). Throws
// isocut::Error for an unknown command, key, button or modifier, a wrong
// number of arguments, a non-number, a negative count or a file name with a
// directory in it. drag expands into press, moves and release.
std::vector<ScriptEvent> parseScript(std::string_view text, const std::string& name);
std::vector<ScriptEvent> loadScript(const std::filesystem::path& file);

// The panel widgets ui-click names: the buttons and checkboxes whose only way
// in is a click (big-shot, turntable, caps, facing, x, y, z, box, wedge,
// keep-carve, delete, slice-on, slice-auto, clear-measurements) and the
// linked slice's image ("slice").
const std::vector<std::string>& uiWidgets();

// The GLFW key code of a script key name (case-insensitive), or -1.
int keyCode(std::string_view name);

}  // namespace isocut
