// A recorded camera path: the views a person went through in isocut-view
// ('v' starts and stops recording), one camera a line, for isocut-render
// --camera-path to render as numbered frames (a movie of the session).
//
//   # isocut camera path: eye target up fov    (comments and blank lines skipped)
//   2.2 -2.6 1.8   0 0 0   0 0 1   32
//
// Ten numbers a line: eye x y z, target x y z, up x y z, the vertical field of
// view in degrees. The projection, view width and image size are the scene's.
// Written with 17 significant digits, so a path reads back bit for bit.
#pragma once

#include "camera/camera.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace isocut {

struct PathCamera {
    glm::dvec3 eye{0.0}, target{0.0}, up{0.0, 1.0, 0.0};
    double fov = 30.0;

    bool operator==(const PathCamera&) const = default;
};

PathCamera pathCamera(const Camera& camera);
// base with the path camera's eye, target, up and field of view.
Camera withPath(Camera base, const PathCamera& p);

std::string cameraPathText(const std::vector<PathCamera>& path);
// Throws isocut::Error naming the source and line for a line that is not ten
// finite numbers, or a camera validate() refuses (eye at the target, up along
// the view, fov outside (0, 180)); an empty path is an error too.
std::vector<PathCamera> parseCameraPath(std::string_view text, const std::string& name);
std::vector<PathCamera> loadCameraPath(const std::filesystem::path& file);
void saveCameraPath(const std::vector<PathCamera>& path, const std::filesystem::path& file);

}  // namespace isocut
