#include "viewer.h"

#include "help.h"
#include "image_quad.h"

#include "camera/camera_path.h"
#include "camera/framing.h"
#include "image/image_file.h"
#include "measure/measurement.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"
#include "util/error.h"
#include "util/memory_reserve.h"
#include "viewer/cast_worker.h"
#include "viewer/cut_editing.h"
#include "viewer/layout.h"
#include "viewer/pick.h"
#include "viewer/slice.h"

#define GLFW_INCLUDE_GLEXT
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <limits>
#include <map>
#include <thread>
#include <unistd.h>

namespace isocut::view {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The worker's passes for each view. While the view moves, the person sees
// images cast directly with the current cut (cheap: each ray stops once its
// pixel is decided); once it rests, the hit buffer every later cut is
// extracted from. The image and the buffer's extraction are the same pixels
// (render/cast_image.h), so the change from one to the other does not show.
enum Pass { kPreviewPass = 0, kImagePass = 1, kBufferPass = 2 };

// What the worker hands back: the buffer (or an image pass's image) and the
// prepared scene it was cast from (a new threshold re-prepares the volume in
// the worker too).
struct Cast {
    std::shared_ptr<const PreparedScene> prepared;
    HitBuffer buffer;
    BufferStats stats;
    std::optional<CastImage> image;  // the image passes
};

// The cast options for the scene as it is now, over a prepared scene: the
// looks, lights, cuts and effects the person edited, with point lights "at
// the eye" at this camera's eye (as prepareScene resolves them).
CastOptions optionsFor(const Scene& scene, const PreparedScene& prepared, const Camera& camera, bool packets)
{
    CastOptions o = prepared.cast;
    applySceneOptions(o, scene, camera);
    o.packets = packets;
    return o;
}

enum class Drag { None, Orbit, Pan, Zoom, MoveCut, TurnCut, Light };

class Viewer {
  public:
    explicit Viewer(ViewerOptions o) : opt_(std::move(o)), scene_(opt_.scene)
    {
        worker_.setPreviewBudget(opt_.previewBudget);
    }
    int run();

    // Input, from GLFW callbacks or the script alike.
    void mouseMove(double x, double y);
    void mouseButton(MouseButton b, bool press, int mods);
    void scroll(double dy);
    void key(int key, int mods);

  private:
    void openWindow();
    void closeWindow();
    void relayout();                  // the render area after a window or panel change
    bool resizeWindow(int w, int h);  // script: false when the window did not take the size
    void drawHint();
    void updatePick();  // what is under the mouse, from the shown buffer
    void drawPickOverlay();
    void drawPickPanel();
    void drawMeasurePanel();
    void drawMeasureOverlay();
    void placeMeasurePoint();  // a click while measuring: the pick under the mouse
    void updateSlice();        // the linked slice of the selected cut, when shown and changed
    void drawSlicePanel();
    void slicePick(double px, double py);  // a click in the slice: that point of the plane
    void writeSlice(const std::string& stem);
    // The scene shown, rendered offline by isocut-render at K x the image size
    // into outDir/stem.png (its scene beside it); in the background unless wait.
    void bigShot(const std::string& stem, int scale, bool wait);
    void takeBigShot();  // reports a finished background one
    // N frames about the view's up, rendered offline by isocut-render --turntable.
    void turntable(const std::string& stem, int frames, bool wait);
    int turntableFrames_ = 72;
    std::vector<std::string> surfaceNames() const;
    void frame();
    void drawPanel();
    bool stepScript();  // false once the script has ended
    void takeCast();
    void extractNow();
    void recast(bool reprepare = false);
    CastOptions options() const;  // the scene's current looks, lights and cuts over the prepared cast
    Scene sceneShown() const;     // the scene with the camera as shown: what is saved
    void screenshot(const std::string& stem);
    void saveSceneAs(const std::filesystem::path& file);
    void benchDrag(int count);
    void benchOrbit(int count);
    void benchSlice(int count, int size);
    glm::dvec3 pointUnderMouse() const;
    glm::dvec3 pointAtTargetDepth() const;
    bool overImage(double x, double y) const
    {
        return x >= 0 && y >= 0 && x < camera_.width && y < camera_.height;
    }
    void selectNewCut() { selected_ = int(scene_.cuts.size()) - 1; }
    void cutsChanged() { dirty_ = true; }

    ViewerOptions opt_;
    Scene scene_;
    std::shared_ptr<const PreparedScene> prepared_;
    Camera camera_, home_;
    Camera submitted_;                                    // the view of the newest cast asked for
    Scene submittedScene_;                                // and the scene it casts (cuts, looks, effects)
    CastWorker<Cast> worker_{std::vector<int>{4, 1, 1}};  // Pass: preview, image, buffer
    std::optional<Cast> cast_;                            // the newest buffer: what cuts are extracted from
    Camera castCamera_;                                   // its camera (a preview's is smaller)
    bool preview_ = false;
    // An image pass's image, shown while the view moves (until its buffer comes).
    // A changed cut is cast into a new image (frame()), a pick traces its one
    // ray (updatePick); the slice's 3D pick waits for the buffer.
    std::optional<CastImage> viewImage_;
    Camera viewImageCamera_;
    bool showingImage() const { return viewImage_.has_value(); }
    // While any of these holds, the buffer pass waits (cancellable) instead of
    // casting: script "hold-buffer on", and a drag of the view. Each move of a
    // drag supersedes the view before it, so a buffer started between moves
    // is cancelled by the next; casting it meanwhile only takes the cores the
    // next preview and image pass and the frame's draw need.
    enum Hold : int { kScriptHold = 1, kDragHold = 2 };
    std::shared_ptr<std::atomic<int>> holdBuffer_ = std::make_shared<std::atomic<int>>(0);
    void setHold(Hold h, bool on) { on ? holdBuffer_->fetch_or(h) : holdBuffer_->fetch_and(~h); }
    void waitShown();   // until the current view's frame is done (the script's waits)
    void waitBuffer();  // until the current view's buffer is done, holding it no longer
    CutImage image_;
    // The extraction settings of the last frame and what they were built from:
    // rebuilt when looks, lights, effects or the cast change, not per frame.
    std::optional<ExtractSettings> settings_;
    Scene settingsScene_;
    glm::dvec3 settingsEye_{0.0};
    const ExtractSettings& settingsFor(const CastOptions& o);
    bool dirty_ = false;
    std::string status_;

    GLFWwindow* window_ = nullptr;
    std::unique_ptr<ImageQuad> quad_;
    int winW_ = 0, winH_ = 0;
    ViewLayout layout_;
    bool help_ = false, panel_ = true, quit_ = false;
    bool hint_ = true;  // the one-line hint over the image, until the first interaction
    Pick pick_;         // under the mouse
    bool pickDirty_ = true;
    double pickMs_ = 0;
    bool measuring_ = false;                  // clicks place measurement points
    std::optional<glm::dvec3> measureFirst_;  // the first point of the next measurement

    // The linked slice ('l'): the selected cut's plane sampled (viewer/slice.h).
    bool sliceShown_ = false;
    int sliceSize_ = 300;
    const RenderVolume* sliceVolume_ = nullptr;
    std::unique_ptr<SliceSampler> sliceSampler_;
    std::optional<CutPlaneSpec> sliceCut_;  // what the slice shows now
    Camera sliceCamera_;                    // the view it is oriented by
    SliceFrame sliceFrame_;
    std::vector<float> sliceDensity_;
    Rgb8Image sliceImage_;
    SliceLook sliceLook_;
    float sliceLevel_ = 0.5f, sliceWindow_ = 1.0f;  // window/level over the density
    float sliceLo_ = 0.0f, sliceHi_ = 1.0f;         // the sliders' range
    bool sliceDirty_ = true, sliceAutoWindow_ = true;
    double sliceMs_ = 0;
    std::unique_ptr<ImageQuad> sliceQuad_;  // its texture
    struct SlicePoint {
        glm::dvec3 world{0.0};
        float density = 0.0f;
        Pick seen;  // what the 3D view shows on the ray through the point
    };
    std::optional<SlicePoint> slicePick_;

    int bigScale_ = 4;
    bool recording_ = false;  // 'v': the camera path, one entry per changed view
    std::vector<PathCamera> path_;
    int pathCount_ = 0;
    void toggleRecording();
    std::future<std::string> bigShot_;  // the message when done
    // Where the panel drew the widgets a script's ui-click names (ImGui
    // units, the last frame's), and the mouse states a ui-click gives ImGui,
    // one a frame (a press and its release must be frames apart).
    struct UiRect {
        ImVec2 min, max;
    };
    std::map<std::string, UiRect> widgets_;
    // HiDPI (viewer/layout.h): pixels per window unit, the content scale, and
    // a point in framebuffer pixels as ImGui's window units.
    PixelScale px_;
    double uiScale_ = 1.0;
    int panelPx() const { return panelPixels(opt_.panelWidth, uiScale_); }
    ImVec2 ui(double x, double y) const { return ImVec2(float(x / px_.x), float(y / px_.y)); }
    void updatePixelScale();
    struct UiEvent {
        ImVec2 pos;
        int button = -1;  // 1 the left button down, else up
    };
    std::deque<UiEvent> uiEvents_;
    bool uiLaidOut_ = false;  // a ui-click's frame of layout has been drawn
    void noteWidget(const char* id)
    {
        if (ImGui::IsItemVisible()) widgets_[id] = UiRect{ImGui::GetItemRectMin(), ImGui::GetItemRectMax()};
    }
    void uiClick(const ScriptEvent& e);
    void printSlicePick(double x, double y) const;
    int glErrors_ = 0;
    int scriptFailures_ = 0;

    Drag drag_ = Drag::None;
    glm::dvec2 mouse_{0, 0}, dragStart_{0, 0};
    Camera dragCamera_;
    int selected_ = -1;

    std::size_t scriptPos_ = 0;
    int scriptWait_ = 0;
    std::string pendingShot_;
    bool windowShot_ = false;  // the pending shot is of the whole window
    int shotCount_ = 0;

    double castSeconds_ = 0, extractMs_ = 0, uploadMs_ = 0, fps_ = 0;
    Clock::time_point lastFrame_ = Clock::now();
};

CastOptions Viewer::options() const
{
    CastOptions o = optionsFor(scene_, *prepared_, camera_, opt_.packets);
    // Effects the buffer cannot give yet (a recast with their channels is on
    // its way) are left out rather than failing the extraction.
    if (cast_) {
        const HitLayout l = cast_->buffer.layout();
        o.relight = o.relight && l.has(Channel::Normal);
        o.caps = o.caps && l.has(Channel::SurfaceKind);
    }
    return o;
}

Scene Viewer::sceneShown() const
{
    Scene s = scene_;
    CameraSpec& c = s.camera;
    c.type = camera_.projection == Projection::Perspective ? CameraSpec::Type::Perspective
                                                           : CameraSpec::Type::Orthographic;
    c.eye = camera_.eye;
    c.target = camera_.target;
    c.up = camera_.up;
    c.fov = camera_.fovYDegrees;
    if (camera_.projection == Projection::Orthographic) c.viewWidth = camera_.viewWidth;
    c.width = camera_.width;
    c.height = camera_.height;
    // The viewer shows the main cut only; a saved scene renders just that image.
    s.cutSets.clear();
    s.output.depth.clear();
    s.output.hits.clear();
    s.output.buffer.clear();
    return s;
}

void Viewer::recast(bool reprepare)
{
    // Shared by the view's passes (run one after the other on the worker), so
    // a new threshold prepares the volume once.
    auto prepared = std::make_shared<std::shared_ptr<const PreparedScene>>(reprepare ? nullptr : prepared_);
    const Scene scene = sceneShown();
    submitted_ = camera_;
    submittedScene_ = scene;
    worker_.submit(camera_, [prepared, scene, hold = holdBuffer_, packets = opt_.packets](
                                const Camera& camera, int pass, const CastControl& control) {
        Cast c;
        if (!*prepared) *prepared = std::make_shared<const PreparedScene>(prepareScene(scene));
        c.prepared = *prepared;
        CastOptions o = optionsFor(scene, *c.prepared, camera, packets);
        if (pass == kBufferPass) {
            while (hold->load() != 0 && !control.cancel->load())
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            if (control.cancel->load()) return c;  // an empty buffer: cancelled
            c.buffer = castBuffer(*c.prepared->volume, camera, o, &c.stats, control);
        } else {
            o.depth = true;  // a pick's depth while the image is shown
            c.image = castImage(*c.prepared->volume, camera, o, control);
            c.stats.cast = c.image->stats;
        }
        return c;
    });
}

void Viewer::waitShown()
{
    if (holdBuffer_->load() != 0)
        worker_.waitPass(kImagePass);
    else
        worker_.waitIdle();
    takeCast();
}

void Viewer::waitBuffer()
{
    holdBuffer_->store(0);
    worker_.waitIdle();
    takeCast();
}

void Viewer::takeCast()
{
    auto f = worker_.take();
    if (!f) return;
    if (!f->error.empty()) {
        // A cast that ran out of memory used up the reserve (util/memory_reserve.h);
        // what it was building is freed now, so the next failure is reported too.
        holdMemoryReserve();
        status_ = "cast failed: " + f->error;
        std::fprintf(stderr, "isocut-view: %s\n", status_.c_str());
        if (opt_.scripted) ++scriptFailures_;
        return;
    }
    Cast& c = *f->result;
    if (c.image) {
        if (c.image->colour.width == 0) return;  // cancelled
        if (c.prepared != prepared_) settings_.reset();
        prepared_ = c.prepared;
        viewImage_ = std::move(*c.image);
        viewImageCamera_ = f->camera;
    } else {
        if (c.buffer.width() == 0) return;  // cancelled
        settings_.reset();                  // they point into the old cast's volume
        cast_ = std::move(c);
        prepared_ = cast_->prepared;
        castCamera_ = f->camera;
        viewImage_.reset();
    }
    preview_ = f->preview;
    castSeconds_ = f->seconds;
    status_.clear();
    dirty_ = true;
    pickDirty_ = true;
}

const ExtractSettings& Viewer::settingsFor(const CastOptions& o)
{
    // Everything options() reads but the cuts: the scene and the eye (point
    // lights at the eye); a new cast resets them (takeCast).
    Scene key = scene_;
    key.cuts.clear();
    if (!settings_ || key != settingsScene_ || camera_.eye != settingsEye_ ||
        o.depth != settings_->style().depth) {
        settings_.emplace(*cast_->prepared->volume, o);
        settingsScene_ = std::move(key);
        settingsEye_ = camera_.eye;
    }
    return *settings_;
}

void Viewer::extractNow()
{
    if (showingImage()) {
        // Cast with the scene as it was at the view's submit (frame() casts
        // a new one when the cut or a look has changed since).
        dirty_ = false;
        const auto t0 = Clock::now();
        image_.colour = viewImage_->colour;
        drawMeasurements(image_.colour, viewImageCamera_, scene_.measurements);
        extractMs_ = msSince(t0);
        const auto t1 = Clock::now();
        quad_->upload(image_.colour);
        uploadMs_ = msSince(t1);
        return;
    }
    if (!cast_) return;
    dirty_ = false;
    const auto t0 = Clock::now();
    try {
        CastOptions o = options();
        extractImage(cast_->buffer, castCamera_, o.cuts, settingsFor(o), image_);
        drawMeasurements(image_.colour, castCamera_, scene_.measurements);  // as isocut-render draws them
    } catch (const Error& e) {
        status_ = e.what();
        return;
    }
    extractMs_ = msSince(t0);
    pickDirty_ = true;
    const auto t1 = Clock::now();
    quad_->upload(image_.colour);
    uploadMs_ = msSince(t1);
}

glm::dvec3 Viewer::pointUnderMouse() const
{
    const glm::dvec2 p = glm::clamp(mouse_, glm::dvec2(0), glm::dvec2(camera_.width - 1, camera_.height - 1));
    double t = camera_.distance();
    if (showingImage()) {
        const Camera& c = viewImageCamera_;
        const int x = std::clamp(int(p.x * c.width / camera_.width), 0, c.width - 1);
        const int y = std::clamp(int(p.y * c.height / camera_.height), 0, c.height - 1);
        const float d = viewImage_->depth.at(x, y, 0);
        if (std::isfinite(d)) t = d;
    } else if (cast_) {
        // Frames skip the depth image (4 bytes a pixel written every frame for a
        // rare pick): a pick extracts it once.
        CastOptions o = options();
        o.depth = true;
        const CutImage shown = extractImage(*cast_->prepared->volume, cast_->buffer, castCamera_, o.cuts, o);
        const int x = std::clamp(int(p.x * castCamera_.width / camera_.width), 0, castCamera_.width - 1);
        const int y = std::clamp(int(p.y * castCamera_.height / camera_.height), 0, castCamera_.height - 1);
        const float d = shown.depth.at(x, y, 0);
        if (std::isfinite(d)) t = d;
    }
    return pointOnRay(camera_, p, t);
}

// Under the mouse, in the plane through the target facing the viewer: a
// carved corner there cuts into the middle of the volume, not its skin.
glm::dvec3 Viewer::pointAtTargetDepth() const
{
    const RayGenerator rays(camera_);
    const Ray r = rays.imageRay(mouse_.x, mouse_.y);
    const glm::dvec3 f = rays.basis().forward;
    return r.at(glm::dot(camera_.target - r.origin, f) / glm::dot(r.dir, f));
}

void Viewer::mouseMove(double x, double y)
{
    const glm::dvec2 m(x, y), d = m - mouse_;
    mouse_ = m;
    pickDirty_ = true;
    if (drag_ == Drag::None) return;
    const glm::dvec2 total = m - dragStart_;
    switch (drag_) {
    // Each move of the view supersedes the cast before it (its preview comes
    // back in a few ms), so the image follows the drag.
    case Drag::Orbit:
        camera_ = orbit(dragCamera_, -total.x * 0.4, total.y * 0.4);
        recast();
        break;
    case Drag::Pan:
        camera_ = pan(dragCamera_, total.x, total.y);
        recast();
        break;
    case Drag::Zoom:
        camera_ = zoom(dragCamera_, std::exp(total.y * 0.005));
        recast();
        break;
    case Drag::MoveCut:
        if (selected_ >= 0) {
            auto& c = scene_.cuts[std::size_t(selected_)];
            c = moved(c, dragAlongNormal(camera_, c, m - d, m));
            cutsChanged();
        }
        break;
    case Drag::TurnCut:
        if (selected_ >= 0) {
            auto& c = scene_.cuts[std::size_t(selected_)];
            c = arcballRotate(camera_, c, m - d, m);
            cutsChanged();
        }
        break;
    case Drag::Light:
        if (!scene_.lights.empty()) {
            scene_.lights[0] = draggedLight(camera_, scene_.lights[0], d.x, d.y);
            dirty_ = true;
        }
        break;
    case Drag::None:
        break;
    }
}

void Viewer::mouseButton(MouseButton b, bool press, int mods)
{
    if (press && overImage(mouse_.x, mouse_.y)) hint_ = false;
    if (!press) {
        const Drag was = drag_;
        drag_ = Drag::None;
        setHold(kDragHold, false);  // the view rests: its buffer may be cast
        // A click (no drag) while measuring places a point; the view stays.
        if (measuring_ && was == Drag::Orbit && glm::length(mouse_ - dragStart_) < 3.0) {
            camera_ = dragCamera_;
            placeMeasurePoint();
        }
        if ((was == Drag::Orbit || was == Drag::Pan || was == Drag::Zoom) && !(camera_ == submitted_))
            recast();
        return;
    }
    if (!overImage(mouse_.x, mouse_.y) || drag_ != Drag::None) return;
    const bool ctrl = mods & kModCtrl, shift = mods & kModShift, alt = mods & kModAlt;
    if (b == MouseButton::Left)
        drag_ = ctrl ? Drag::MoveCut : alt ? Drag::Light : shift ? Drag::Pan : Drag::Orbit;
    else if (b == MouseButton::Middle)
        drag_ = Drag::Pan;
    else
        drag_ = ctrl ? Drag::TurnCut : Drag::Zoom;
    if ((drag_ == Drag::MoveCut || drag_ == Drag::TurnCut) && selected_ < 0) drag_ = Drag::None;
    setHold(kDragHold, drag_ == Drag::Orbit || drag_ == Drag::Pan || drag_ == Drag::Zoom);
    if (drag_ == Drag::Light && !scene_.effects.relight) {
        // Relighting needs normals in the buffer: one recast, then lights are free.
        scene_.effects.relight = true;
        recast();
    }
    dragStart_ = mouse_;
    dragCamera_ = camera_;
}

void Viewer::scroll(double dy)
{
    hint_ = false;
    camera_ = zoom(camera_, std::pow(0.9, dy));
    recast();
}

void Viewer::key(int key, int mods)
{
    const auto addCuts = [&](std::vector<CutPlaneSpec> planes) {
        for (auto& p : planes) scene_.cuts.push_back(p);
        selectNewCut();
        cutsChanged();
    };
    const bool haveSel = selected_ >= 0 && selected_ < int(scene_.cuts.size());
    hint_ = false;
    switch (key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q:
        quit_ = true;
        break;
    case GLFW_KEY_F1:
    case GLFW_KEY_H:
        help_ = !help_;
        break;
    case GLFW_KEY_F2:
    case GLFW_KEY_P:
        panel_ = !panel_;
        relayout();
        break;
    case GLFW_KEY_C:
        addCuts({planeFacingViewer(camera_, pointUnderMouse())});
        break;
    case GLFW_KEY_X:
    case GLFW_KEY_Y:
    case GLFW_KEY_Z: {
        WorldBox box;
        box.lo = box.hi = prepared_ ? home_.target : camera_.target;
        addCuts({axisPlane(camera_, box, key - GLFW_KEY_X)});
        break;
    }
    case GLFW_KEY_B:
        addCuts(carvedCorner(camera_, pointAtTargetDepth(), scene_.cuts));
        break;
    case GLFW_KEY_W:
        addCuts(carvedWedge(camera_, pointAtTargetDepth(), scene_.cuts));
        break;
    case GLFW_KEY_TAB:
        if (!scene_.cuts.empty()) selected_ = (selected_ + 1) % int(scene_.cuts.size());
        break;
    case GLFW_KEY_DELETE:
    case GLFW_KEY_BACKSPACE:
        if (haveSel) {
            scene_.cuts.erase(scene_.cuts.begin() + selected_);
            selected_ = std::min(selected_, int(scene_.cuts.size()) - 1);
            cutsChanged();
        }
        break;
    case GLFW_KEY_M:
        if (haveSel) {
            scene_.cuts[std::size_t(selected_)] =
                toggledMode(scene_.cuts[std::size_t(selected_)], scene_.cuts);
            cutsChanged();
        }
        break;
    case GLFW_KEY_K:
        if (mods & kModShift) {
            // Cap colour: the surface's, or the density at the face.
            auto& c = scene_.effects.capColor;
            c = c == EffectsSpec::CapColor::Density ? EffectsSpec::CapColor::Surface
                                                    : EffectsSpec::CapColor::Density;
            scene_.effects.caps = true;
        } else {
            scene_.effects.caps = !scene_.effects.caps;
        }
        // Caps need each hit's surface and crossing: recast when the buffer lacks them.
        if (cast_ && !cast_->buffer.layout().has(Channel::SurfaceKind)) recast();
        dirty_ = true;
        break;
    case GLFW_KEY_V:
        toggleRecording();
        break;
    case GLFW_KEY_L:
        sliceShown_ = !sliceShown_;
        if (sliceShown_ && !haveSel && !scene_.cuts.empty()) selected_ = 0;
        sliceDirty_ = true;
        break;
    case GLFW_KEY_D:
        measuring_ = !measuring_;
        measureFirst_.reset();
        break;
    case GLFW_KEY_T:
        scene_.effects.translucency = !scene_.effects.translucency;
        dirty_ = true;
        break;
    case GLFW_KEY_R:
        camera_ = home_;
        recast();
        break;
    case GLFW_KEY_S:
        if (mods & kModCtrl)
            saveSceneAs(opt_.saveFile);
        else if (mods & kModShift)
            bigShot("isocut-view-" + std::to_string(++shotCount_) + "-x" + std::to_string(bigScale_),
                    bigScale_, false);
        else
            pendingShot_ = "isocut-view-" + std::to_string(++shotCount_);
        break;
    default:
        if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && haveSel) {
            const int s = key - GLFW_KEY_1;
            if (s >= int(scene_.surfaces.size())) break;
            auto& c = scene_.cuts[std::size_t(selected_)];
            std::vector<int> list;
            if (c.surfaces)
                list = *c.surfaces;
            else
                for (int i = 0; i < int(scene_.surfaces.size()); ++i) list.push_back(i);
            const auto it = std::find(list.begin(), list.end(), s);
            if (it != list.end())
                list.erase(it);
            else
                list.insert(std::upper_bound(list.begin(), list.end(), s), s);
            if (list.empty()) break;  // a cut applies to some surface
            // A carved region is one cut: its planes change together.
            const CutPlaneSpec sel = c;
            for (auto& other : scene_.cuts) {
                const bool same =
                    &other == &c || (sel.mode == CutPlaneSpec::Mode::Carve &&
                                     other.mode == CutPlaneSpec::Mode::Carve && other.region == sel.region);
                if (!same) continue;
                if (int(list.size()) == int(scene_.surfaces.size()))
                    other.surfaces.reset();
                else
                    other.surfaces = list;
            }
            cutsChanged();
        }
    }
}

void Viewer::saveSceneAs(const std::filesystem::path& file)
{
    Scene s = sceneShown();
    saveScene(s, file);
    status_ = "saved " + file.string();
}

void Viewer::screenshot(const std::string& stem)
{
    // What is on screen: the image region of the back buffer just drawn.
    const bool window = windowShot_;
    windowShot_ = false;
    const int w = window ? winW_ : camera_.width, h = window ? winH_ : camera_.height;
    Rgb8Image shot(w, h);
    std::vector<std::uint8_t> rows(std::size_t(w) * std::size_t(h) * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, winH_ - h, w, h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
    for (int y = 0; y < h; ++y)  // GL's rows go bottom up
        std::copy_n(rows.data() + std::size_t(h - 1 - y) * std::size_t(w) * 3, std::size_t(w) * 3,
                    shot.pixel(0, y));
    const auto png = opt_.outDir / (stem + ".png");
    writePng(png, shot);
    if (!window) saveSceneAs(opt_.outDir / (stem + ".json"));
    status_ = "wrote " + png.string();
    std::printf("screenshot %s%s\n", png.string().c_str(),
                preview_         ? " (preview)"
                : showingImage() ? " (image pass)"
                                 : "");
}

void Viewer::benchDrag(int count)
{
    waitBuffer();
    if (!cast_) return;
    if (selected_ < 0) {
        scene_.cuts.push_back(planeFacingViewer(camera_, camera_.target));
        selectNewCut();
    }
    std::vector<double> total, extract, upload, draw;
    const double step = camera_.distance() * 0.002;
    for (int i = 0; i < count; ++i) {
        const auto t0 = Clock::now();
        auto& c = scene_.cuts[std::size_t(selected_)];
        c = moved(c, (i / 20) % 2 ? -step : step);  // back and forth through the volume
        dirty_ = true;
        extractNow();
        extract.push_back(extractMs_);
        upload.push_back(uploadMs_);
        const auto t1 = Clock::now();
        quad_->draw(0, winH_ - camera_.height, camera_.width, camera_.height);
        glfwSwapBuffers(window_);
        glFinish();
        draw.push_back(msSince(t1));
        total.push_back(msSince(t0));
    }
    auto stats = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return std::array<double, 3>{v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 95 / 100)],
                                     v.back()};
    };
    const auto t = stats(total), e = stats(extract), u = stats(upload), d = stats(draw);
    std::printf("bench-drag %dx%d, %d drags, %s, %zu hits (%.2f/pixel), caps %s\n"
                "  drag-to-frame  median %7.2f ms  p95 %7.2f  max %7.2f\n"
                "  extraction     median %7.2f ms  p95 %7.2f\n"
                "  upload         median %7.2f ms  p95 %7.2f\n"
                "  draw+swap      median %7.2f ms  p95 %7.2f\n",
                camera_.width, camera_.height, count, (const char*)glGetString(GL_RENDERER),
                cast_->buffer.hitCount(),
                double(cast_->buffer.hitCount()) / double(cast_->buffer.pixelCount()),
                !scene_.effects.caps                                        ? "off"
                : scene_.effects.capColor == EffectsSpec::CapColor::Density ? "on (density colour)"
                                                                            : "on (surface colour)",
                t[0], t[1], t[2], e[0], e[1], u[0], u[1], d[0], d[1]);
}

// Issue 15's orbit target: the view turned 2 degrees a step, each step timed
// from the event to its full-resolution frame on screen (the viewer's own
// path during a drag of the view: the background worker's preview, then the
// full image cast with the cut, its upload, draw and swap, the buffer pass
// held as a drag holds it), so the median is the orbit's frame time at full
// resolution. Each round has three steps: one with a preview whatever the
// budget (as a drag faster than the full cast gets), one under the viewer's
// preview budget (the step before reached its full image, so it skips its
// preview when that image came within the budget), and, as the baseline of
// the same run, one that waits for the full hit buffer and extracts the frame
// from it (what every view change cost before the image pass).
void Viewer::benchOrbit(int count)
{
    waitBuffer();
    if (!cast_) return;
    // The image-pass steps of one mode: with a preview at every step (as a
    // drag faster than the full cast gets them), or under the viewer's budget.
    struct Steps {
        std::vector<double> total, preview, image, cast, shown;
        int previewed = 0;
    };
    Steps always, budgeted;
    std::vector<double> viaBuffer, bufferCast;
    auto show = [&] {
        extractNow();
        quad_->draw(0, winH_ - camera_.height, camera_.width, camera_.height);
        glfwSwapBuffers(window_);
        glFinish();
    };
    const double budget = opt_.previewBudget;
    auto imageStep = [&](Steps& st, double previewBudget) {
        worker_.setPreviewBudget(previewBudget);
        const auto t0 = Clock::now();
        setHold(kDragHold, true);
        camera_ = orbit(camera_, 2.0, 0.0);
        const std::uint64_t skipped = worker_.previewsSkipped();
        recast(false);
        if (worker_.previewsSkipped() == skipped) {
            worker_.waitPass(kPreviewPass);
            st.preview.push_back(msSince(t0));
            ++st.previewed;
        }
        worker_.waitPass(kImagePass);
        st.image.push_back(msSince(t0));
        takeCast();
        show();
        st.total.push_back(msSince(t0));
        st.shown.push_back(st.total.back() - st.image.back());
        st.cast.push_back(castSeconds_ * 1e3);
        setHold(kDragHold, false);
    };
    for (int i = 0; i < count; ++i) {
        imageStep(always, 0.0);
        imageStep(budgeted, budget);
        const auto t0 = Clock::now();
        camera_ = orbit(camera_, 2.0, 0.0);
        recast(false);
        worker_.waitIdle();
        takeCast();
        show();
        viaBuffer.push_back(msSince(t0));
        bufferCast.push_back(castSeconds_ * 1e3);
    }
    worker_.setPreviewBudget(budget);
    auto median = [](std::vector<double> v) {
        if (v.empty()) return std::nan("");
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    auto line = [&](const char* what, const Steps& st) {
        std::vector<double> sorted = st.total;
        std::sort(sorted.begin(), sorted.end());
        const double m = median(st.total);
        char preview[32] = "   none";
        if (!st.preview.empty()) std::snprintf(preview, sizeof preview, "%7.1f ms", median(st.preview));
        std::printf("  event-to-full-frame, %s  median %7.1f ms  p95 %7.1f  max %7.1f  (%.2f frames/s)\n"
                    "    of it: preview done  median %s (%d of %d steps previewed), image pass done %7.1f, "
                    "then shown in %.1f; full image cast median %.1f ms\n",
                    what, m, sorted[std::min(sorted.size() - 1, sorted.size() * 95 / 100)], sorted.back(),
                    1e3 / m, preview, st.previewed, count, median(st.image), median(st.shown),
                    median(st.cast));
        return m;
    };
    std::printf("bench-orbit %dx%d, %d steps a mode, %s\n", camera_.width, camera_.height, count,
                (const char*)glGetString(GL_RENDERER));
    const double ma = line("a preview every step", always);
    char what[64];
    std::snprintf(what, sizeof what, "preview budget %.0f ms", budget * 1e3);
    const double mp = line(what, budgeted);
    const double mb = median(viaBuffer);
    std::printf("  budget / every step   %.3f\n"
                "  baseline, interleaved: each step waits for the hit buffer and extracts\n"
                "  event-to-buffer-frame median %7.1f ms  (%.2f frames/s; buffer cast %.1f ms)\n"
                "  image pass / buffer   %.3f\n",
                mp / ma, mb, 1e3 / mb, median(bufferCast), mp / mb);
}

// Issue 17's budget for a linked slice: the selected cut (a facing one through
// the target if none) dragged back and forth, each step's slice sampled,
// coloured and uploaded at size x size, as a frame of a drag would.
void Viewer::benchSlice(int count, int size)
{
    if (!cast_) return;
    if (selected_ < 0) {
        scene_.cuts.push_back(planeFacingViewer(camera_, camera_.target));
        selectNewCut();
    }
    sliceShown_ = true;
    updateSlice();  // the sampler and the window, once
    const int keep = sliceSize_;
    std::vector<double> ms, sampleMs, colourMs;
    const double step = camera_.distance() * 0.002;
    for (int i = 0; i < count; ++i) {
        auto& c = scene_.cuts[std::size_t(selected_)];
        c = moved(c, (i / 20) % 2 ? -step : step);
        const auto t0 = Clock::now();
        sliceFrame_ = sliceFrame(c, cast_->prepared->volume->worldBox(), size, &sliceCamera_);
        sliceSampler_->sample(sliceFrame_, sliceDensity_);
        sampleMs.push_back(msSince(t0));
        const auto t1 = Clock::now();
        colourSlice(sliceDensity_, size, sliceLook_, sliceImage_);
        colourMs.push_back(msSince(t1));
        sliceQuad_->upload(sliceImage_);
        glFinish();
        ms.push_back(msSince(t0));
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    std::sort(ms.begin(), ms.end());
    std::printf(
        "bench-slice %dx%d, %d slices: median %.2f ms  p95 %.2f  max %.2f  (sample %.2f, colour %.2f)\n",
        size, size, count, ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], ms.back(),
        median(sampleMs), median(colourMs));
    sliceSize_ = keep;
    sliceDirty_ = true;
}

void Viewer::printSlicePick(double x, double y) const
{
    if (slicePick_)
        std::printf("slice-pick %g %g: world %.6g %.6g %.6g  density %.6g  | in 3D: %s\n", x, y,
                    slicePick_->world.x, slicePick_->world.y, slicePick_->world.z,
                    double(slicePick_->density), describe(slicePick_->seen, surfaceNames()).c_str());
    else
        std::printf("slice-pick %g %g: nothing (no slice shown)\n", x, y);
}

// The click goes to ImGui as a person's would: the mouse onto the widget in
// one frame, the button down the next, up the one after, then away (so the
// widget does not stay hovered). What it does is then the widget's own code.
void Viewer::uiClick(const ScriptEvent& e)
{
    const auto w = widgets_.find(e.name);
    if (w == widgets_.end()) {
        std::fprintf(stderr,
                     "isocut-view: script line %d: ui-click %s: that widget is not on the panel now%s\n",
                     e.line, e.name.c_str(),
                     panel_ ? " (not shown, or scrolled out of the window)" : " (the panel is hidden)");
        ++scriptFailures_;
        return;
    }
    const UiRect r = w->second;
    const ImVec2 at = e.count ? ImVec2(r.min.x + float(e.x), r.min.y + float(e.y))
                              : ImVec2(0.5f * (r.min.x + r.max.x), 0.5f * (r.min.y + r.max.y));
    uiEvents_ = {{at, -1}, {at, 1}, {at, 0}, {ImVec2(-1e5f, -1e5f), -1}};
}

bool Viewer::stepScript()
{
    if (!uiEvents_.empty()) return true;  // a ui-click still on its way in
    if (scriptWait_ > 0) {
        --scriptWait_;
        return true;
    }
    while (scriptPos_ < opt_.script.size()) {
        const ScriptEvent& e = opt_.script[scriptPos_++];
        using K = ScriptEvent::Kind;
        switch (e.kind) {
        case K::Move:
            mouseMove(e.x, e.y);
            break;
        case K::Press:
            mouseButton(e.button, true, e.mods);
            break;
        case K::Release:
            mouseButton(e.button, false, e.mods);
            break;
        case K::Scroll:
            scroll(e.y);
            break;
        case K::Key:
            key(e.key, e.mods);
            break;
        case K::Wait:
            scriptWait_ = std::max(0, e.count - 1);
            return true;
        case K::WaitCast:
            waitShown();
            break;
        case K::HoldBuffer:
            setHold(kScriptHold, e.count != 0);  // off: a held buffer pass goes on (unless dragging)
            break;
        case K::PreviewBudget:
            opt_.previewBudget = e.count / 1000.0;
            worker_.setPreviewBudget(opt_.previewBudget);
            break;
        case K::Screenshot:
            // The image the scene gives, at full resolution: wait for it.
            waitShown();
            pendingShot_ = e.name;
            return true;
        case K::WindowShot:
            waitShown();
            pendingShot_ = e.name;
            windowShot_ = true;
            return true;
        case K::SaveScene:
            saveSceneAs(opt_.outDir / (e.name + ".json"));
            break;
        case K::BenchDrag:
            benchDrag(e.count);
            break;
        case K::BenchOrbit:
            benchOrbit(e.count);
            break;
        case K::Pick:
            mouseMove(e.x, e.y);
            updatePick();
            std::printf("pick %g %g: %s\n", e.x, e.y, describe(pick_, surfaceNames()).c_str());
            break;
        case K::SlicePick:
            updateSlice();
            slicePick(e.x, e.y);
            printSlicePick(e.x, e.y);
            break;
        case K::UiClick:
            // One frame first, so the panel is laid out as the events before
            // left it (its widgets are where that frame drew them).
            if (!uiLaidOut_) {
                uiLaidOut_ = true;
                --scriptPos_;
                return true;
            }
            uiLaidOut_ = false;
            uiClick(e);
            return true;
        case K::WaitJobs:
            if (bigShot_.valid()) bigShot_.wait();
            takeBigShot();
            break;
        case K::SliceShot:
            updateSlice();
            writeSlice(e.name);
            break;
        case K::BigShot:
            waitBuffer();
            bigShot(e.name, e.count, true);
            break;
        case K::BenchSlice:
            waitBuffer();
            benchSlice(e.count, e.key);
            break;
        case K::Turntable:
            waitBuffer();
            turntable(e.name, e.count, true);
            break;
        case K::Resize:
            if (!resizeWindow(int(e.x), int(e.y))) {
                std::fprintf(stderr, "isocut-view: script line %d: the window did not become %dx%d\n", e.line,
                             int(e.x), int(e.y));
                ++scriptFailures_;
            }
            break;
        case K::Quit:
            return false;
        }
    }
    return false;
}

void Viewer::drawPanel()
{
    if (panel_) {
        ImGui::SetNextWindowPos(ui(layout_.panelX, 0));
        ImGui::SetNextWindowSize(ui(layout_.panelWidth, winH_));
        ImGui::Begin("isocut", nullptr,
                     ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
        const auto st = worker_.status();
        if (st.busy)
            ImGui::ProgressBar(float(st.progress), ImVec2(-1, 0),
                               st.pass == kPreviewPass ? "preview"
                               : st.pass == kImagePass ? "image"
                                                       : "hit buffer (cuts wait for it)");
        else
            ImGui::Text(preview_ ? "preview" : "full resolution");
        ImGui::Text("cast %.3f s  extract %.2f ms  upload %.2f ms  %.0f fps", castSeconds_, extractMs_,
                    uploadMs_, fps_);
        if (cast_) {
            const HitBuffer& b = cast_->buffer;
            ImGui::Text("%dx%d, %.2f hits/pixel\nbuffer %.1f MB, %d B/hit", b.width(), b.height(),
                        double(b.hitCount()) / double(b.pixelCount()), double(b.size()) / 1e6,
                        b.bytesPerHit());
        }
        if (prepared_) {
            // What the volume holds: the tree's memory, not its bounding box's.
            const RenderMemory m = prepared_->volume->memory();
            ImGui::Text("volume %.1f MB: grid %.1f, masks %.1f, flat bits %.1f", double(m.total()) / 1e6,
                        double(m.grid) / 1e6, double(m.masks) / 1e6, double(m.flatBits) / 1e6);
        }
        {
            // Hit finder and traversal change the hits: a recast.
            const std::string finder = toString(scene_.hitFinder);
            int f = finder == "linear" ? 0 : finder == "exact" ? 1 : 2;
            const char* finders[] = {"linear (paper)", "exact (cubic)", finder.c_str()};
            if (ImGui::Combo("hit finder", &f, finders, f == 2 ? 3 : 2) && f < 2) {
                scene_.hitFinder = parseHitFinderSpec(f == 0 ? "linear" : "exact");
                recast();
            }
            int t = int(scene_.traversal);
            const char* traversals[] = {"flat DDA", "hierarchical DDA", "auto"};
            if (ImGui::Combo("traversal", &t, traversals, 3)) {
                scene_.traversal = Scene::Traversal(t);
                recast();
            }
            if (cast_)
                ImGui::Text("traversal used: %s", traversalName(cast_->stats.cast.traversalUsed).c_str());
        }
        const bool bigShotClicked = ImGui::Button("big screenshot (shift+s)");
        noteWidget("big-shot");
        if (bigShotClicked)
            bigShot("isocut-view-" + std::to_string(++shotCount_) + "-x" + std::to_string(bigScale_),
                    bigScale_, false);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        ImGui::SliderInt("x window", &bigScale_, 1, 16);
        const bool turntableClicked = ImGui::Button("turntable");
        noteWidget("turntable");
        if (turntableClicked)
            turntable("isocut-view-turntable-" + std::to_string(++shotCount_), turntableFrames_, false);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        ImGui::SliderInt("frames", &turntableFrames_, 2, 720);
        if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());

        drawPickPanel();
        drawMeasurePanel();
        drawSlicePanel();
        if (ImGui::CollapsingHeader("Surfaces", ImGuiTreeNodeFlags_DefaultOpen)) {
            for (std::size_t s = 0; s < scene_.surfaces.size(); ++s) {
                SurfaceSpec& sp = scene_.surfaces[s];
                ImGui::PushID(int(s));
                float T = float(sp.threshold.value_or(
                    prepared_ && s < prepared_->thresholds.size() ? prepared_->thresholds[s] : 0.0));
                if (ImGui::InputFloat("threshold", &T, 0, 0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue)) {
                    sp.threshold = T;
                    recast(true);
                }
                float col[3] = {float(sp.color.x), float(sp.color.y), float(sp.color.z)};
                if (ImGui::ColorEdit3("colour", col)) {
                    sp.color = glm::dvec3(col[0], col[1], col[2]);
                    dirty_ = true;
                }
                float op = float(sp.opacity);
                if (ImGui::SliderFloat("opacity", &op, 0, 1)) {
                    sp.opacity = op;
                    dirty_ = true;
                }
                ImGui::PopID();
            }
            bool tr = scene_.effects.translucency;
            if (ImGui::Checkbox("translucency", &tr)) {
                scene_.effects.translucency = tr;
                dirty_ = true;
            }
        }
        if (ImGui::CollapsingHeader("Cuts", ImGuiTreeNodeFlags_DefaultOpen)) {
            bool caps = scene_.effects.caps;
            if (ImGui::Checkbox("caps", &caps)) key(GLFW_KEY_K, 0);
            noteWidget("caps");
            for (int i = 0; i < int(scene_.cuts.size()); ++i) {
                const CutPlaneSpec& c = scene_.cuts[std::size_t(i)];
                char label[160];
                std::snprintf(label, sizeof label, "%d %s%s n=(%.2f %.2f %.2f)", i,
                              c.mode == CutPlaneSpec::Mode::Keep ? "keep" : "carve",
                              c.surfaces ? " (some)" : "", c.normal.x, c.normal.y, c.normal.z);
                if (ImGui::Selectable(label, i == selected_)) selected_ = i;
            }
            if (ImGui::Button("facing")) key(GLFW_KEY_C, 0);
            noteWidget("facing");
            ImGui::SameLine();
            if (ImGui::Button("x")) key(GLFW_KEY_X, 0);
            noteWidget("x");
            ImGui::SameLine();
            if (ImGui::Button("y")) key(GLFW_KEY_Y, 0);
            noteWidget("y");
            ImGui::SameLine();
            if (ImGui::Button("z")) key(GLFW_KEY_Z, 0);
            noteWidget("z");
            ImGui::SameLine();
            if (ImGui::Button("box")) key(GLFW_KEY_B, 0);
            noteWidget("box");
            ImGui::SameLine();
            if (ImGui::Button("wedge")) key(GLFW_KEY_W, 0);
            noteWidget("wedge");
            if (selected_ >= 0) {
                const CutPlaneSpec& c = scene_.cuts[std::size_t(selected_)];
                ImGui::Text("applies to:");
                for (int sf = 0; sf < int(scene_.surfaces.size()) && sf < 9; ++sf) {
                    bool on = !c.surfaces ||
                              std::find(c.surfaces->begin(), c.surfaces->end(), sf) != c.surfaces->end();
                    const std::string label = scene_.surfaces[std::size_t(sf)].name.empty()
                                                  ? "surface " + std::to_string(sf + 1)
                                                  : scene_.surfaces[std::size_t(sf)].name;
                    ImGui::SameLine();
                    if (ImGui::Checkbox(label.c_str(), &on)) key(GLFW_KEY_1 + sf, 0);
                }
                if (ImGui::Button("keep/carve")) key(GLFW_KEY_M, 0);
                noteWidget("keep-carve");
                ImGui::SameLine();
                if (ImGui::Button("delete")) key(GLFW_KEY_DELETE, 0);
                noteWidget("delete");
            }
        }
        if (ImGui::CollapsingHeader("Lights", ImGuiTreeNodeFlags_DefaultOpen)) {
            float amb = float(scene_.ambient);
            if (ImGui::SliderFloat("ambient", &amb, 0, 1)) {
                scene_.ambient = amb;
                dirty_ = true;
            }
            for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
                ImGui::PushID(int(100 + i));
                float in = float(scene_.lights[i].intensity);
                if (ImGui::SliderFloat("intensity", &in, 0, 2)) {
                    scene_.lights[i].intensity = in;
                    dirty_ = true;
                }
                ImGui::PopID();
            }
            ImGui::TextWrapped("alt+drag moves light 0%s",
                               scene_.effects.relight ? "" : " (first drag recasts with normals)");
        }
        ImGui::End();
    }
    if (help_) {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::Begin("help", &help_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
        ImGui::TextUnformatted(kHelp);
        ImGui::End();
    }
}

void Viewer::frame()
{
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw > 0 && fh > 0 && (fw != winW_ || fh != winH_)) {
        winW_ = fw;
        winH_ = fh;
        updatePixelScale();
        relayout();
    }
    takeCast();
    takeBigShot();
    if (recording_ && (path_.empty() || !(pathCamera(camera_) == path_.back())))
        path_.push_back(pathCamera(camera_));
    // A cut, look or effect changed while the view's image is shown and its
    // buffer is still far off: the image is cast again with the change (the
    // buffer starts over after it). Near its end the buffer is waited for.
    if (dirty_ && showingImage() && !(sceneShown() == submittedScene_)) {
        const auto st = worker_.status();
        if (!(st.busy && st.pass == kBufferPass && st.progress >= 0.5)) recast();
    }
    if (dirty_) extractNow();
    if (pickDirty_) updatePick();
    updateSlice();
    glViewport(0, 0, winW_, winH_);
    glClearColor(0.12f, 0.12f, 0.14f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    // Until the cast at a new size arrives, the last one is stretched over the area.
    quad_->draw(0, winH_ - camera_.height, camera_.width, camera_.height);
    const auto shoot = [&] {
        try {
            screenshot(pendingShot_);
        } catch (const Error& e) {
            std::fprintf(stderr, "isocut-view: %s\n", e.what());
            ++scriptFailures_;
        }
        pendingShot_.clear();
    };
    // An image shot is the rendered image alone, before any overlay: what
    // isocut-render gives for the saved scene. A window shot has everything.
    if (!pendingShot_.empty() && !windowShot_) shoot();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (!uiEvents_.empty()) {
        // After the backend's own mouse update, so that this one counts.
        const UiEvent ev = uiEvents_.front();
        uiEvents_.pop_front();
        ImGuiIO& io = ImGui::GetIO();  // ImGui 1.86 (Debian 12): state, not an event queue
        io.MousePos = ev.pos;
        io.MouseDown[ImGuiMouseButton_Left] = ev.button == 1;
    }
    ImGui::NewFrame();
    widgets_.clear();
    drawPanel();
    drawHint();
    drawPickOverlay();
    drawMeasureOverlay();
    ImGui::Render();
    glViewport(0, 0, winW_, winH_);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!pendingShot_.empty()) shoot();
    glfwSwapBuffers(window_);
    for (GLenum err; (err = glGetError()) != GL_NO_ERROR;) {
        std::fprintf(stderr, "isocut-view: GL error 0x%x\n", err);
        ++glErrors_;
    }
    const double ms = msSince(lastFrame_);
    lastFrame_ = Clock::now();
    fps_ = fps_ * 0.9 + 0.1 * (ms > 0 ? 1000.0 / ms : 0.0);
}

Viewer* g_viewer = nullptr;

MouseButton toButton(int b)
{
    return b == GLFW_MOUSE_BUTTON_RIGHT    ? MouseButton::Right
           : b == GLFW_MOUSE_BUTTON_MIDDLE ? MouseButton::Middle
                                           : MouseButton::Left;
}

void openGlfw()
{
    glfwSetErrorCallback(
        [](int code, const char* what) { std::fprintf(stderr, "isocut-view: GLFW %d: %s\n", code, what); });
    if (!glfwInit()) throw Error("cannot initialise GLFW (no display? under CI run it with xvfb-run -a)");
}

void Viewer::openWindow()
{
    openGlfw();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);  // the render area follows (relayout)
    uiScale_ = opt_.uiScale;
    if (!(uiScale_ > 0))
        if (GLFWmonitor* m = glfwGetPrimaryMonitor()) {
            float sx = 1, sy = 1;
            glfwGetMonitorContentScale(m, &sx, &sy);
            uiScale_ = std::max(sx, sy);
        }
    uiScale_ = std::isfinite(uiScale_) && uiScale_ >= 1.0 ? uiScale_ : 1.0;
    const WindowSize size = windowFor(camera_.width, camera_.height, panel_, panelPx());
    winW_ = size.width;
    winH_ = size.height;
    window_ = glfwCreateWindow(winW_, winH_, "isocut-view", nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw Error("cannot open a " + std::to_string(winW_) + "x" + std::to_string(winH_) +
                    " OpenGL 3.3 window");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(opt_.scripted ? 0 : 1);
    glfwGetFramebufferSize(window_, &winW_, &winH_);
    updatePixelScale();
    if (px_.x != 1.0 || px_.y != 1.0) {
        // Window units of several pixels: ask again in units, so that the
        // image keeps the size asked for in pixels.
        glfwSetWindowSize(window_, int(std::lround(size.width / px_.x)),
                          int(std::lround(size.height / px_.y)));
        glfwGetFramebufferSize(window_, &winW_, &winH_);
        updatePixelScale();
    }
    layout_ = layoutFor(winW_, winH_, panel_, panelPx());
    quad_ = std::make_unique<ImageQuad>();
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left behind
    // ImGui draws in window units: text and controls at the content scale
    // come out uiScale_ / px_ times larger in those units.
    const float fontScale = float(uiScale_ / px_.x);
    ImGui::GetIO().FontGlobalScale = fontScale;
    if (fontScale != 1.0f) ImGui::GetStyle().ScaleAllSizes(fontScale);
    g_viewer = this;
    if (!opt_.scripted) {
        // Ours first: ImGui's backend chains to them after its own handling.
        // GLFW gives the cursor in window units; the viewer works in pixels.
        glfwSetCursorPosCallback(window_, [](GLFWwindow*, double x, double y) {
            g_viewer->mouseMove(x * g_viewer->px_.x, y * g_viewer->px_.y);
        });
        glfwSetMouseButtonCallback(window_, [](GLFWwindow*, int b, int action, int mods) {
            if (ImGui::GetIO().WantCaptureMouse && action == GLFW_PRESS) return;
            g_viewer->mouseButton(toButton(b), action == GLFW_PRESS, mods);
        });
        glfwSetScrollCallback(window_, [](GLFWwindow*, double, double dy) {
            if (!ImGui::GetIO().WantCaptureMouse) g_viewer->scroll(dy);
        });
        glfwSetKeyCallback(window_, [](GLFWwindow*, int k, int, int action, int mods) {
            if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureKeyboard) g_viewer->key(k, mods);
        });
    }
    ImGui_ImplGlfw_InitForOpenGL(window_, !opt_.scripted);
    ImGui_ImplOpenGL3_Init("#version 330");
}

void Viewer::updatePixelScale()
{
    int ww = 0, wh = 0, fw = 0, fh = 0;
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (ww > 0 && fw > 0) px_ = pixelScale(ww, wh, fw, fh);
}

void Viewer::relayout()
{
    layout_ = layoutFor(winW_, winH_, panel_, panelPx());
    if (layout_.imageWidth == camera_.width && layout_.imageHeight == camera_.height) return;
    for (Camera* c : {&camera_, &home_, &dragCamera_}) {
        c->width = layout_.imageWidth;
        c->height = layout_.imageHeight;
    }
    recast();  // the worker's preview at the new size comes first
}

bool Viewer::resizeWindow(int w, int h)
{
    glfwSetWindowSize(window_, w, h);
    for (int i = 0; i < 300; ++i) {
        glfwWaitEventsTimeout(0.01);
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        if (fw == w && fh == h) {
            winW_ = fw;
            winH_ = fh;
            relayout();
            return true;
        }
    }
    return false;
}

std::vector<std::string> Viewer::surfaceNames() const
{
    std::vector<std::string> names;
    for (std::size_t s = 0; s < scene_.surfaces.size(); ++s)
        names.push_back(scene_.surfaces[s].name.empty() ? "surface " + std::to_string(s + 1)
                                                        : scene_.surfaces[s].name);
    // A buffer cast for more surfaces than the scene has now names them too.
    for (std::size_t s = names.size(); s < std::size_t(kMaxSurfaces); ++s)
        names.push_back("surface " + std::to_string(s + 1));
    return names;
}

void Viewer::updatePick()
{
    pickDirty_ = false;
    pick_ = Pick{};
    if (showingImage()) {
        // The view's buffer is not cast yet: the pixel's hits from one ray
        // (castPixel), the very hits the buffer will hold, and the same pick.
        const Camera& c = viewImageCamera_;
        const auto px = bufferPixel(mouse_, camera_.width, camera_.height, c.width, c.height);
        if (!px || !prepared_) return;
        const auto t0 = Clock::now();
        try {
            const CastOptions o = optionsFor(submittedScene_, *prepared_, c, opt_.packets);
            const ExtractSettings settings(*prepared_->volume, o);
            const CutView view(c, o.cuts);
            const CutShader shader(view, settings.style(), settings.layout());
            const std::vector<HitSample> hits = castPixel(*prepared_->volume, c, o, px->x, px->y);
            pick_ = pickHits(hits, settings.layout().has(Channel::SurfaceKind), shader, c, *prepared_->volume,
                             px->x, px->y);
        } catch (const Error& e) {
            status_ = std::string("pick: ") + e.what();
        }
        pickMs_ = msSince(t0);
        return;
    }
    if (!cast_) return;
    const HitBuffer& b = cast_->buffer;
    const auto px = bufferPixel(mouse_, camera_.width, camera_.height, b.width(), b.height());
    if (!px) return;
    const auto t0 = Clock::now();
    try {
        const CastOptions o = options();
        const ExtractSettings& settings = settingsFor(o);
        const CutView view(castCamera_, o.cuts);
        const CutShader shader(view, settings.style(), b.layout());
        pick_ = pickPixel(b, shader, castCamera_, *cast_->prepared->volume, px->x, px->y);
    } catch (const Error& e) {
        status_ = std::string("pick: ") + e.what();
    }
    pickMs_ = msSince(t0);
}

void Viewer::drawPickOverlay()
{
    if (pick_.what == Pick::What::Nothing || drag_ != Drag::None || !overImage(mouse_.x, mouse_.y)) return;
    const auto names = surfaceNames();
    const std::string who = pick_.what == Pick::What::Surface ? names[std::size_t(pick_.surface)]
                                                              : "cap: " + names[std::size_t(pick_.surface)] +
                                                                    ", cut " + std::to_string(pick_.plane);
    char line[200];
    std::snprintf(line, sizeof line, "%s\n(%.4g, %.4g, %.4g)\ndensity %.4g  depth %.4g", who.c_str(),
                  pick_.world.x, pick_.world.y, pick_.world.z, pick_.density, double(pick_.depth));
    const ImVec2 size = ImGui::CalcTextSize(line);
    const float pad = 4.0f;
    // Beside the cursor, kept inside the image (in ImGui's units).
    const ImVec2 m = ui(mouse_.x, mouse_.y), image = ui(camera_.width, camera_.height);
    float x = m.x + 14.0f, y = m.y + 14.0f;
    if (x + size.x + 2 * pad > image.x) x = m.x - 14.0f - size.x - 2 * pad;
    if (y + size.y + 2 * pad > image.y) y = m.y - 14.0f - size.y - 2 * pad;
    x = std::max(0.0f, x);
    y = std::max(0.0f, y);
    ImDrawList* d = ImGui::GetForegroundDrawList();
    // m is the picked point (screenshots show no cursor).
    d->AddCircle(m, 4.0f, IM_COL32(0, 0, 0, 220), 12, 3.0f);
    d->AddCircle(m, 4.0f, IM_COL32(255, 230, 80, 255), 12, 1.5f);
    d->AddRectFilled(ImVec2(x, y), ImVec2(x + size.x + 2 * pad, y + size.y + 2 * pad), IM_COL32(0, 0, 0, 190),
                     3.0f);
    d->AddText(ImVec2(x + pad, y + pad), IM_COL32(240, 240, 240, 255), line);
}

void Viewer::drawPickPanel()
{
    if (!ImGui::CollapsingHeader("Pick (under the mouse)", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (pick_.what == Pick::What::Nothing) {
        ImGui::TextUnformatted("nothing under the mouse");
        return;
    }
    const auto names = surfaceNames();
    if (pick_.what == Pick::What::Surface)
        ImGui::Text("%s%s", names[std::size_t(pick_.surface)].c_str(),
                    !pick_.crossingKnown               ? ""
                    : pick_.crossing == Crossing::Exit ? ", leaving (inside face)"
                                                       : ", entering");
    else
        ImGui::Text("cap of %s on cut %d", names[std::size_t(pick_.surface)].c_str(), pick_.plane);
    ImGui::Text("world (%.5g, %.5g, %.5g)", pick_.world.x, pick_.world.y, pick_.world.z);
    ImGui::Text("index (%.2f, %.2f, %.2f)", pick_.index.x, pick_.index.y, pick_.index.z);
    ImGui::Text("density %.5g   depth %.5g", pick_.density, double(pick_.depth));
    ImGui::Text("pixel %d,%d of the buffer, %.3f ms", pick_.x, pick_.y, pickMs_);
}

void Viewer::placeMeasurePoint()
{
    updatePick();
    if (pick_.what == Pick::What::Nothing) {
        status_ = "measure: nothing under the mouse";
        return;
    }
    if (!measureFirst_) {
        measureFirst_ = pick_.world;
        return;
    }
    MeasurementSpec m;
    m.a = *measureFirst_;
    m.b = pick_.world;
    scene_.measurements.push_back(m);
    measureFirst_.reset();
    std::printf("measurement %zu: %.9g\n", scene_.measurements.size(), measuredLength(m));
    dirty_ = true;
}

void Viewer::drawMeasurePanel()
{
    if (!ImGui::CollapsingHeader("Measure", ImGuiTreeNodeFlags_DefaultOpen)) return;
    bool on = measuring_;
    if (ImGui::Checkbox("measure (d): click two points", &on)) key(GLFW_KEY_D, 0);
    if (measureFirst_)
        ImGui::Text("first point (%.4g, %.4g, %.4g)", measureFirst_->x, measureFirst_->y, measureFirst_->z);
    for (std::size_t i = 0; i < scene_.measurements.size(); ++i) {
        const MeasurementSpec& m = scene_.measurements[i];
        ImGui::PushID(int(1000 + i));
        if (ImGui::SmallButton("x")) {
            scene_.measurements.erase(scene_.measurements.begin() + std::ptrdiff_t(i));
            dirty_ = true;
            ImGui::PopID();
            break;
        }
        ImGui::SameLine();
        ImGui::Text("%zu  %.5g  (%.4g, %.4g, %.4g) - (%.4g, %.4g, %.4g)", i + 1, measuredLength(m), m.a.x,
                    m.a.y, m.a.z, m.b.x, m.b.y, m.b.z);
        ImGui::PopID();
    }
    if (scene_.measurements.empty()) return;
    const bool clear = ImGui::Button("clear measurements");
    noteWidget("clear-measurements");
    if (clear) {
        scene_.measurements.clear();
        dirty_ = true;
    }
}

// The lengths beside their segments (the segments themselves are in the image).
void Viewer::drawMeasureOverlay()
{
    const RayGenerator rays(camera_);
    ImDrawList* d = ImGui::GetForegroundDrawList();
    for (std::size_t i = 0; i < scene_.measurements.size(); ++i) {
        const MeasurementSpec& m = scene_.measurements[i];
        const auto a = rays.project(m.a), b = rays.project(m.b);
        if (!a || !b) continue;
        const glm::dvec2 mid = 0.5 * (*a + *b);
        char text[64];
        std::snprintf(text, sizeof text, "%zu: %.4g", i + 1, measuredLength(m));
        const ImVec2 size = ImGui::CalcTextSize(text);
        const ImVec2 at = ui(mid.x, mid.y);
        const ImVec2 p(at.x + 6.0f, at.y - size.y - 6.0f);
        d->AddRectFilled(ImVec2(p.x - 3, p.y - 2), ImVec2(p.x + size.x + 3, p.y + size.y + 2),
                         IM_COL32(0, 0, 0, 180), 3.0f);
        d->AddText(p, IM_COL32(kMeasureColour[0], kMeasureColour[1], kMeasureColour[2], 255), text);
    }
    if (measureFirst_)
        if (const auto a = rays.project(*measureFirst_)) {
            const ImVec2 p = ui(a->x, a->y);
            d->AddCircleFilled(p, 4.0f,
                               IM_COL32(kMeasureColour[0], kMeasureColour[1], kMeasureColour[2], 255));
            d->AddCircle(p, 5.0f, IM_COL32(0, 0, 0, 255), 12, 1.5f);
        }
    if (slicePick_)
        if (const auto a = rays.project(slicePick_->world)) {  // the slice's click, seen in 3D
            const ImVec2 p = ui(a->x, a->y);
            d->AddCircle(p, 5.0f, IM_COL32(0, 0, 0, 255), 12, 3.0f);
            d->AddCircle(p, 5.0f, IM_COL32(80, 230, 255, 255), 12, 1.5f);
        }
    if (recording_) {
        char rec[64];
        std::snprintf(rec, sizeof rec, "REC  %zu views", path_.size());
        d->AddText(ImVec2(ui(camera_.width, 0).x - 110.0f, 8.0f), IM_COL32(255, 70, 60, 255), rec);
    }
    if (measuring_) {
        const char* text =
            measureFirst_ ? "measuring: click the second point" : "measuring: click the first point";
        d->AddText(ImVec2(8.0f, ui(0, camera_.height).y - 22.0f),
                   IM_COL32(kMeasureColour[0], kMeasureColour[1], kMeasureColour[2], 255), text);
    }
}

void Viewer::updateSlice()
{
    if (!sliceShown_ || !panel_ || !cast_ || selected_ < 0 || selected_ >= int(scene_.cuts.size())) return;
    const RenderVolume& vol = *cast_->prepared->volume;
    if (&vol != sliceVolume_) {
        sliceVolume_ = &vol;
        sliceSampler_ = std::make_unique<SliceSampler>(vol);
        sliceAutoWindow_ = true;  // the first slice sets the window to its own range
        sliceDirty_ = true;
    }
    const CutPlaneSpec& cut = scene_.cuts[std::size_t(selected_)];
    const int size = std::max(64, layout_.panelWidth - int(std::lround(40 * uiScale_)));
    // Oriented as the view sees the plane; a turn of the view re-orients it
    // once the drag is over (not every frame of an orbit).
    const bool viewTurned = drag_ == Drag::None && !(camera_ == sliceCamera_);
    if (!sliceDirty_ && sliceCut_ && *sliceCut_ == cut && size == sliceSize_ && !viewTurned) return;
    const auto t0 = Clock::now();
    sliceSize_ = size;
    sliceCut_ = cut;
    if (drag_ == Drag::None) sliceCamera_ = camera_;
    sliceFrame_ = sliceFrame(cut, vol.worldBox(), size, &sliceCamera_);
    sliceSampler_->sample(sliceFrame_, sliceDensity_);
    if (sliceAutoWindow_) {
        // Window/level over this slice's values; the sliders reach one window beyond.
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (float v : sliceDensity_)
            if (v == v) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        if (lo <= hi) {
            const float span = std::max(1e-6f, hi - lo);
            sliceLo_ = lo - span;
            sliceHi_ = hi + span;
            sliceLevel_ = 0.5f * (lo + hi);
            sliceWindow_ = span;
        }
        sliceAutoWindow_ = false;
    }
    sliceLook_.window = {sliceLevel_ - 0.5f * sliceWindow_, sliceLevel_ + 0.5f * sliceWindow_};
    sliceLook_.thresholds.assign(cast_->prepared->thresholds.begin(), cast_->prepared->thresholds.end());
    sliceLook_.contourColours.clear();
    for (const SurfaceSpec& sp : scene_.surfaces)
        sliceLook_.contourColours.push_back(
            toRgb8(Rgb{float(sp.color.x), float(sp.color.y), float(sp.color.z)}));
    colourSlice(sliceDensity_, size, sliceLook_, sliceImage_);
    if (!sliceQuad_) sliceQuad_ = std::make_unique<ImageQuad>();
    sliceQuad_->upload(sliceImage_);
    sliceDirty_ = false;
    sliceMs_ = msSince(t0);
}

void Viewer::slicePick(double px, double py)
{
    if (!sliceSampler_ || !sliceCut_ || px < 0 || py < 0 || px >= sliceSize_ || py >= sliceSize_) return;
    SlicePoint sp;
    sp.world = sliceFrame_.world(px, py);
    sp.density = sliceSampler_->at(sp.world);
    // In 3D: the pick at the point's pixel, from the buffer like a mouse pick.
    if (cast_ && !showingImage())  // else the buffer is of the view before
        if (const auto q = RayGenerator(castCamera_).project(sp.world))
            if (q->x >= 0 && q->y >= 0 && q->x < castCamera_.width && q->y < castCamera_.height) try {
                    const CastOptions o = options();
                    const CutView view(castCamera_, o.cuts);
                    const CutShader shader(view, settingsFor(o).style(), cast_->buffer.layout());
                    sp.seen = pickPixel(cast_->buffer, shader, castCamera_, *cast_->prepared->volume,
                                        int(q->x), int(q->y));
                } catch (const Error& e) {
                    status_ = std::string("slice pick: ") + e.what();
                }
    slicePick_ = sp;
}

void Viewer::writeSlice(const std::string& stem)
{
    if (sliceImage_.width == 0) {
        std::fprintf(stderr, "isocut-view: slice-shot %s: no slice shown (select a cut, press l)\n",
                     stem.c_str());
        ++scriptFailures_;
        return;
    }
    const auto png = opt_.outDir / (stem + ".png");
    writePng(png, sliceImage_);
    std::printf("slice %s %dx%d, %.2f ms\n", png.string().c_str(), sliceImage_.width, sliceImage_.height,
                sliceMs_);
}

void Viewer::drawSlicePanel()
{
    if (!ImGui::CollapsingHeader("Slice (l: on the selected cut)", ImGuiTreeNodeFlags_DefaultOpen)) return;
    bool on = sliceShown_;
    if (ImGui::Checkbox("show the selected cut's slice", &on)) key(GLFW_KEY_L, 0);
    noteWidget("slice-on");
    if (!sliceShown_) return;
    if (selected_ < 0 || !sliceQuad_ || !sliceCut_) {
        ImGui::TextUnformatted("select a cut (tab, or add one: c x y z)");
        return;
    }
    const char* maps[] = {"viridis", "gray", "hot", "coolwarm"};
    int m = int(sliceLook_.map);
    if (ImGui::Combo("colour map", &m, maps, 4)) {
        sliceLook_.map = ColourMapId(m);
        sliceDirty_ = true;
    }
    if (ImGui::SliderFloat("level", &sliceLevel_, sliceLo_, sliceHi_)) sliceDirty_ = true;
    if (ImGui::SliderFloat("window", &sliceWindow_, 1e-6f * (sliceHi_ - sliceLo_), sliceHi_ - sliceLo_))
        sliceDirty_ = true;
    ImGui::SameLine();
    if (ImGui::SmallButton("auto")) {
        sliceAutoWindow_ = true;
        sliceDirty_ = true;
    }
    noteWidget("slice-auto");
    // Shown 1:1 in pixels; o, s and the mouse below are ImGui's units.
    const ImVec2 units = ui(sliceSize_, sliceSize_);
    const float s = units.x;
    ImGui::Image(ImTextureID(std::intptr_t(sliceQuad_->texture())), units);
    noteWidget("slice");
    const ImVec2 o = ImGui::GetItemRectMin();
    if (ImGui::IsItemHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        const ImVec2 mp = ImGui::GetMousePos();
        const double sx = (mp.x - o.x) * px_.x, sy = (mp.y - o.y) * px_.y;  // slice pixels
        slicePick(sx, sy);
        if (opt_.scripted) printSlicePick(sx, sy);
    }
    ImDrawList* d = ImGui::GetWindowDrawList();
    // The crosshair follows the 3D pick: its point projected onto the plane.
    if (pick_.what != Pick::What::Nothing) {
        const glm::dvec2 qp = sliceFrame_.pixel(pick_.world);
        const ImVec2 q = ui(qp.x, qp.y);
        if (q.x >= 0 && q.y >= 0 && q.x < s && q.y < s) {
            const ImU32 c = IM_COL32(255, 230, 80, 230);
            d->AddLine(ImVec2(o.x + float(q.x), o.y), ImVec2(o.x + float(q.x), o.y + s), c);
            d->AddLine(ImVec2(o.x, o.y + float(q.y)), ImVec2(o.x + s, o.y + float(q.y)), c);
        }
        ImGui::Text("3D pick %.3g from the plane", sliceFrame_.distance(pick_.world));
    }
    if (slicePick_) {
        const glm::dvec2 qp = sliceFrame_.pixel(slicePick_->world);
        const ImVec2 q = ui(qp.x, qp.y);
        d->AddCircle(ImVec2(o.x + q.x, o.y + q.y), 4.0f, IM_COL32(80, 230, 255, 255), 12, 2.0f);
        ImGui::Text("slice pick (%.4g, %.4g, %.4g)\ndensity %.5g", slicePick_->world.x, slicePick_->world.y,
                    slicePick_->world.z, double(slicePick_->density));
        const Pick& seen = slicePick_->seen;
        if (seen.what == Pick::What::Nothing) {
            ImGui::TextUnformatted("in 3D: nothing shown there");
        } else {
            const auto names = surfaceNames();
            const bool here =
                glm::length(seen.world - slicePick_->world) <= 1e-4 * (1.0 + double(seen.depth));
            ImGui::Text("in 3D: %s%s, %s", seen.what == Pick::What::Cap ? "cap of " : "",
                        names[std::size_t(seen.surface)].c_str(),
                        here ? "this point" : "in front of it or behind a cut");
        }
    }
    ImGui::Text("%dx%d, %.2f ms a slice", sliceSize_, sliceSize_, sliceMs_);
}

namespace {

// isocut-render beside this executable (the build and an install put them together).
std::filesystem::path renderApp()
{
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return "isocut-render";
    buf[n] = 0;
    return std::filesystem::path(buf).parent_path() / "isocut-render";
}

std::string quoted(const std::string& s)
{
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

}  // namespace

void Viewer::bigShot(const std::string& stem, int scale, bool wait)
{
    if (bigShot_.valid()) {
        status_ = "a big screenshot is still being rendered";
        return;
    }
    const std::filesystem::path json = opt_.outDir / (stem + ".json"), png = opt_.outDir / (stem + ".png");
    saveSceneAs(json);
    const std::filesystem::path app = renderApp();
    const std::string cmd = quoted(app.string()) + " " + quoted(json.string()) + " --scale " +
                            std::to_string(scale) + " -o " + quoted(png.string()) + " -q";
    const int w = camera_.width * scale, h = camera_.height * scale;
    status_ = "rendering " + png.string() + " (" + std::to_string(w) + "x" + std::to_string(h) + ")";
    bigShot_ = std::async(std::launch::async, [cmd, png, app, w, h] {
        if (std::system(cmd.c_str()) != 0)
            return "big screenshot failed: " + cmd +
                   (std::filesystem::exists(app) ? "" : " (no isocut-render there)");
        return "wrote " + png.string() + " (" + std::to_string(w) + "x" + std::to_string(h) +
               ", isocut-render)";
    });
    if (wait) {
        bigShot_.wait();
        takeBigShot();
    }
}

void Viewer::turntable(const std::string& stem, int frames, bool wait)
{
    if (bigShot_.valid()) {
        status_ = "an offline render is still running";
        return;
    }
    const std::filesystem::path json = opt_.outDir / (stem + ".json"), png = opt_.outDir / (stem + ".png");
    saveSceneAs(json);
    const std::filesystem::path app = renderApp();
    // About the view's up: the volume spins as it stands on screen.
    const std::string cmd = quoted(app.string()) + " " + quoted(json.string()) + " --turntable " +
                            std::to_string(frames) + " -o " + quoted(png.string()) + " -q";
    status_ = "rendering a turntable of " + std::to_string(frames) + " frames";
    bigShot_ = std::async(std::launch::async, [cmd, stem, app, frames, dir = opt_.outDir] {
        if (std::system(cmd.c_str()) != 0)
            return "turntable failed: " + cmd +
                   (std::filesystem::exists(app) ? "" : " (no isocut-render there)");
        return "wrote " + (dir / (stem + "-0000.png")).string() + " ... (" + std::to_string(frames) +
               " frames, isocut-render" +
               (std::filesystem::exists(dir / (stem + ".mp4")) ? ", and " + stem + ".mp4)" : ")");
    });
    if (wait) {
        bigShot_.wait();
        takeBigShot();
    }
}

void Viewer::toggleRecording()
{
    if (!recording_) {
        recording_ = true;
        path_.clear();
        path_.push_back(pathCamera(camera_));
        status_ = "recording the camera path (v stops)";
        return;
    }
    recording_ = false;
    const std::string stem = "isocut-view-path-" + std::to_string(++pathCount_);
    const auto txt = opt_.outDir / (stem + ".txt"), json = opt_.outDir / (stem + ".json");
    try {
        saveCameraPath(path_, txt);
        saveSceneAs(json);
        status_ = "path of " + std::to_string(path_.size()) + " views: isocut-render " + json.string() +
                  " --camera-path " + txt.string() + " -o frames.png";
        std::printf("%s\n", status_.c_str());
    } catch (const Error& e) {
        status_ = e.what();
        if (opt_.scripted) ++scriptFailures_;
    }
}

void Viewer::takeBigShot()
{
    if (!bigShot_.valid() || bigShot_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    status_ = bigShot_.get();
    std::printf("%s\n", status_.c_str());
    if (opt_.scripted && status_.rfind("wrote ", 0) != 0) ++scriptFailures_;
}

void Viewer::drawHint()
{
    if (!hint_) return;
    // The widest that fits over the image; a narrow one gets it one key a line.
    const float pad = 6.0f;
    const char* text = nullptr;
    ImVec2 size;
    for (const char* t : {"c  cut      b  box corner      h  help      drag  turn", "c cut   b box   h help",
                          "c  cut\nb  box\nh  help"}) {
        text = t;
        size = ImGui::CalcTextSize(t);
        if (size.x + 2 * pad <= ui(camera_.width, 0).x) break;
    }
    const float x = std::max(0.0f, 0.5f * (ui(camera_.width, 0).x - size.x) - pad), y = 8.0f;
    ImDrawList* d = ImGui::GetForegroundDrawList();
    d->AddRectFilled(ImVec2(x, y), ImVec2(x + size.x + 2 * pad, y + size.y + 2 * pad), IM_COL32(0, 0, 0, 170),
                     4.0f);
    d->AddText(ImVec2(x + pad, y + pad), IM_COL32(235, 235, 235, 255), text);
}

void Viewer::closeWindow()
{
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    quad_.reset();
    sliceQuad_.reset();
    for (GLenum err; (err = glGetError()) != GL_NO_ERROR;) {
        std::fprintf(stderr, "isocut-view: GL error 0x%x at shutdown\n", err);
        ++glErrors_;
    }
    glfwDestroyWindow(window_);
    glfwTerminate();
}

int Viewer::run()
{
    // The volume first (errors before any window), framed as the scene says.
    prepared_ = std::make_shared<const PreparedScene>(prepareScene(scene_));
    camera_ = home_ = prepared_->camera;
    openWindow();
    recast();
    const double frameMs = 1000.0 / 60.0;  // no vsync under Xvfb: cap the loop
    while (!quit_ && !glfwWindowShouldClose(window_)) {
        const auto t0 = Clock::now();
        glfwPollEvents();
        if (opt_.scripted && !stepScript()) quit_ = true;
        frame();
        if (!opt_.scripted) {
            const double left = frameMs - msSince(t0);
            if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(left));
        }
    }
    if (bigShot_.valid()) {
        bigShot_.wait();
        takeBigShot();
    }
    closeWindow();
    if (glErrors_) std::fprintf(stderr, "isocut-view: %d GL error(s)\n", glErrors_);
    if (opt_.scripted)
        std::printf("script done: %d GL error(s), %d failure(s)\n", glErrors_, scriptFailures_);
    return glErrors_ || scriptFailures_ ? 1 : 0;
}

}  // namespace

int runViewer(ViewerOptions options)
{
    Viewer v(std::move(options));
    return v.run();
}

}  // namespace isocut::view
