// What the apps' command lines may change in a scene: the volume, the
// thresholds, the hit finder, traversal and normals, the image size, shading.
// One function so isocut-render and isocut-view read the same flags the same
// way.
#pragma once

#include "scene/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace isocut {

struct SceneOverrides {
    std::string volume;              // a volume file instead of the scene's
    std::string generate;            // a generator spec instead
    std::string grid;                // the VDB grid to read ("" = the scene's, else density or the first)
    std::string format;              // force the volume format ("" = the scene's, else inferred)
    std::string series;              // DICOM series (UID or index; "" = the scene's)
    std::optional<long long> frame;  // NIfTI 4-D frame (nothing = the scene's)
    bool keepTilt = false;           // DICOM: keep a gantry tilt (false = the scene's)
    std::vector<double> thresholds;  // replace the surfaces' thresholds (keeping their looks)
    std::string finder;              // linear | exact | sampled:N
    std::string traversal;           // flat | hdda | auto
    std::string normals;             // paper | analytic
    std::string size;                // WxH
    bool noShading = false;
};

// Surfaces the flags add get the palette's colours (scene/palette.h), so
// several -T surfaces can be told apart. Throws isocut::Error naming the flag
// and the accepted forms, or the limit (kMaxSurfaces) when -T is given more often.
void applyOverrides(Scene& scene, const SceneOverrides& o);

// "300x200" → {300, 200}; throws isocut::Error unless 1 <= W, H <= 16384.
std::array<int, 2> parseImageSize(const std::string& text);

}  // namespace isocut
