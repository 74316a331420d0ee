// isocut-view: open a volume, turn it, cut into it with the mouse. Every cut,
// colour, opacity and light change is an extraction from the intersection
// buffer (the paper's §4), shown the same frame; a new view recasts in the
// background. `--script FILE` replays a recorded session for the tests.
#include "help.h"
#include "viewer.h"

#include "render/scene_overrides.h"
#include "scene/scene_file.h"
#include "util/error.h"
#include "util/failure.h"
#include "util/memory_reserve.h"
#include "viewer/default_scene.h"
#include "viewer/script.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

namespace fs = std::filesystem;
using namespace isocut;

// The script's key table is GLFW's.
static_assert(GLFW_KEY_F1 == 290 && GLFW_KEY_DELETE == 261 && GLFW_KEY_ESCAPE == 256 && GLFW_KEY_A == 'A' &&
              GLFW_KEY_SPACE == 32 && GLFW_KEY_PAGE_DOWN == 267 && GLFW_KEY_END == 269 &&
              GLFW_KEY_EQUAL == 61);
static_assert(GLFW_MOD_SHIFT == kModShift && GLFW_MOD_CONTROL == kModCtrl && GLFW_MOD_ALT == kModAlt);

int main(int argc, char** argv)
{
    holdMemoryReserve();  // so that running out of memory ends with a message, not SIGABRT
    CLI::App app{
        std::string(
            "isocut-view: render isosurfaces and cut into them in real time.\n\n"
            "Give a scene file (docs/SCENE.md), a volume file with thresholds, or nothing\n"
            "(the embedded nested spheres, two surfaces, a corner carved away, caps on).\n\n"
            "Examples:\n"
            "  isocut-view volumes/scenes/cthead.json\n"
            "  isocut-view cthead.vdb -T 600 -T 1250\n"
            "  xvfb-run -a isocut-view scene.json --script volumes/scripts/session.txt --out shots\n\n") +
        view::kHelp + "\n"};
    app.get_formatter()->column_width(30);
    std::string input, generateSpec, grid, size, scriptFile, outDir = ".",
                                                             saveFile = "isocut-view-scene.json";
    std::vector<double> thresholds;
    app.add_option("input", input, "Scene file (.json) or volume file");
    app.add_option("-g,--generate", generateSpec, "Generated volume instead, e.g. torus:res=128");
    app.add_option("--grid", grid, "VDB: the float grid to read (default 'density', else the first)");
    std::string format, series;
    std::optional<long long> frame;
    bool keepTilt = false;
    app.add_option("--format", format,
                   "Force the input format: raw, stanford, nrrd, tiff, vdb, dicom, nifti, mha, vti, vtk");
    app.add_option("--series", series,
                   "DICOM: the series to read, by SeriesInstanceUID or index (default: the named file's, "
                   "else the largest; the list is printed when there are several)");
    app.add_flag(
        "--keep-tilt", keepTilt,
        "DICOM: keep a gantry tilt as a sheared grid, every voxel where it was scanned (no resampling; "
        "without it a tilted series is refused)");
    app.add_option("--frame", frame,
                   "NIfTI 4-D: the volume to read (0-based; required when there are several)");
    app.add_option("-T,--threshold", thresholds, "Surface threshold(s); replace the scene's surfaces");
    app.add_option("--size", size, "Image size WxH (the window adds the panel)");
    app.add_option("--script", scriptFile, "Replay input events from FILE, write its screenshots, exit");
    app.add_option("--out", outDir, "Directory for screenshots and script scenes (default .)");
    app.add_option("--save", saveFile, "Scene file ctrl+s writes");
    double uiScale = 0.0;
    app.add_option("--ui-scale", uiScale,
                   "Text and panel size, 1 to 4 (default: the monitor's content scale; the image stays 1:1)")
        ->check(CLI::Range(1.0, 4.0));
    double previewBudgetMs = 100.0;
    app.add_option("--preview-budget", previewBudgetMs,
                   "Skip a view's quarter-size preview when the view before reached its full image "
                   "within this many ms (0: always preview; default 100)")
        ->check(CLI::Range(0.0, 60000.0));
    bool noPackets = false;
    app.add_flag("--no-packets", noPackets,
                 "For measurement: trace one ray at a time instead of 4x4 packets (the same images)");
    CLI11_PARSE(app, argc, argv);

    try {
        view::ViewerOptions o;
        Scene& scene = o.scene;
        if (input.empty() && generateSpec.empty()) {
            scene = defaultViewerScene();
        } else if (!input.empty()) {
            if (fs::path(input).extension() == ".json") {
                scene = loadScene(input, fs::current_path());
            } else {
                scene.volume.path = fs::absolute(input);
            }
        }
        SceneOverrides overrides;
        overrides.generate = generateSpec;
        overrides.grid = grid;
        overrides.format = format;
        overrides.series = series;
        overrides.frame = frame;
        overrides.keepTilt = keepTilt;
        overrides.thresholds = thresholds;
        if (!size.empty()) {
            const auto [w, h] = parseImageSize(size);
            if (w < 16 || h < 16 || w > 4096 || h > 4096)
                throw Error("--size '" + size + "': the viewer needs 16 <= W, H <= 4096, e.g. 512x512");
            overrides.size = size;
        }
        applyOverrides(scene, overrides);
        o.outDir = outDir;
        o.saveFile = saveFile;
        o.uiScale = uiScale;
        o.previewBudget = previewBudgetMs / 1000.0;
        o.packets = !noPackets;
        if (!scriptFile.empty()) {
            o.script = loadScript(scriptFile);
            o.scripted = true;
            fs::create_directories(o.outDir);
        }
        return view::runViewer(std::move(o));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isocut-view: error: %s\n", failureMessage(e).c_str());
    }
    return 1;
}
