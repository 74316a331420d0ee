// isocut-view's window: the scene shown through the library's cast buffer and
// extraction, mouse and keys mapped to camera moves (camera/framing.h) and cut
// edits (viewer/cut_editing.h), a Dear ImGui panel beside the image, and the
// script replay that drives all of it deterministically for the tests.
#pragma once

#include "scene/scene.h"
#include "viewer/script.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace isocut::view {

struct ViewerOptions {
    Scene scene;
    std::filesystem::path outDir = ".";                         // screenshots
    std::filesystem::path saveFile = "isocut-view-scene.json";  // ctrl+s
    std::vector<ScriptEvent> script;                            // replayed when scripted
    bool scripted = false;
    int panelWidth = 340;  // at content scale 1
    // Text and panel size (viewer/layout.h, HiDPI): 0 = the monitor's content
    // scale as GLFW reports it (X11: Xft.dpi / 96).
    double uiScale = 0.0;
    // A view's preview is skipped when the view before it reached its full
    // image within this many seconds (viewer/cast_worker.h); 0: always preview.
    double previewBudget = 0.1;
    // Cast in packets of 4x4 rays where they apply (CastOptions::packets);
    // false (--no-packets) one ray at a time, the same images, for measurement.
    bool packets = true;
};

// Opens the window, runs until closed (or the script ends) and returns the
// exit status: non-zero when a GL error was seen or the script failed.
int runViewer(ViewerOptions options);

}  // namespace isocut::view
