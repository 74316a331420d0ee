// The linked slice: the density on a cut plane, as a square 2D image with the
// surfaces' contours, for the viewer's slice panel. GL-free.
//
// The plane's own sampling: a SliceFrame puts pixel (i, j) of a size x size
// image (j = 0 the top row) at
//   world = centre + u * half * ((2 (i + 0.5) / size) - 1) + v * half * (1 - 2 (j + 0.5) / size),
// centre the volume box's centre projected onto the plane, half the largest
// |(corner - centre) . u| or |. v| over the box's corners (the box's projection
// onto the plane fits, so its cross-section does whatever the plane's tilt),
// u and v unit and orthogonal to n (the plane's unit normal). Without a view,
// u x v = n: for n along z, u is +x and v +y; generally v = normalize(n x h),
// u = v x n with h = +x unless n is within 25 degrees of x, then +y. With a
// view camera the slice is oriented as that camera sees the plane: v is the
// camera's up and u its right, each made orthogonal to n (and u to v), so the
// slice and the 3D image agree left to right (then u x v = +-n); a plane seen
// edge-on keeps the up and takes u = v x n, and the axis rule above is the
// fallback when the camera's up is along the normal.
//
// Each pixel's density is trilinear in the grid at the world point's index
// coordinates (viewer/pick.h densityAt); pixels whose index point lies outside
// the grid's active box are NaN (drawn as the background). Sampling runs over
// rows in parallel (TBB).
#pragma once

#include "camera/camera.h"
#include "camera/framing.h"
#include "image/rgb8_image.h"
#include "scene/scene.h"
#include "shade/colour_map.h"
#include "shade/rgb.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace isocut {

class RenderVolume;

struct SliceFrame {
    glm::dvec3 centre{0.0}, u{1, 0, 0}, v{0, 1, 0}, normal{0, 0, 1};
    double half = 1.0;  // world units from the centre to an edge
    int size = 256;     // pixels a side

    // The world point at continuous pixel position (px, py) (pixel centres at +0.5).
    glm::dvec3 world(double px, double py) const;
    // The continuous pixel position of a world point's projection onto the
    // plane, and its signed distance from the plane along the normal.
    glm::dvec2 pixel(const glm::dvec3& world) const;
    double distance(const glm::dvec3& world) const;

    bool operator==(const SliceFrame&) const = default;
};

SliceFrame sliceFrame(const CutPlaneSpec& plane, const WorldBox& box, int size, const Camera* view = nullptr);

// Samples the density on a frame. Construct once per volume (it finds the
// grid's active box once); sample() is thread-safe.
class SliceSampler {
  public:
    explicit SliceSampler(const RenderVolume& volume);
    // size x size densities, row-major, y = 0 the top row; NaN outside the domain.
    void sample(const SliceFrame& frame, std::vector<float>& out) const;
    // One point (world), NaN outside the domain.
    float at(const glm::dvec3& world) const;

  private:
    const RenderVolume& volume_;
    glm::dvec3 lo_{0.0}, hi_{0.0};  // the active index box
};

struct SliceLook {
    ColourMapId map = ColourMapId::Gray;
    ValueRange window;  // densities to the map's ends (window/level)
    Rgb8 background{40, 40, 46};
    std::vector<float> thresholds;  // a contour per surface where the density crosses it
    std::vector<Rgb8> contourColours;
};

// The slice as an image: the colour map through the window, the background
// outside the domain, and a surface's colour on every pixel whose value and
// its right or lower neighbour's lie on different sides of that surface's
// threshold (value > T is inside, docs/ARCHITECTURE.md), later surfaces over
// earlier ones.
void colourSlice(const std::vector<float>& density, int size, const SliceLook& look, Rgb8Image& out);

}  // namespace isocut
