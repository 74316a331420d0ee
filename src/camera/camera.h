// The camera: where the eye is, what it looks at, how it projects, and the
// image it makes. Perspective cameras are given a vertical field of view;
// orthographic ones a view width in world units. Both look from eye towards
// target with up fixing the roll (up need not be perpendicular to the view).
//
// Pixel (x, y) has y = 0 at the TOP row (image files store rows top first) and
// its ray passes through the pixel centre (x + 0.5, y + 0.5). World ray
// directions are unit length, so t along a ray is the distance from the eye
// (perspective) or from the image plane through the eye (orthographic, whose
// rays are parallel and start on that plane). Kept free of grids: the renderer
// carries each ray to index space with toIndexSpace (camera/ray.h).
#pragma once

#include "camera/ray.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>

namespace isocut {

enum class Projection { Perspective, Orthographic };

struct Camera {
    Projection projection = Projection::Perspective;
    glm::dvec3 eye{0.0, 0.0, 5.0};
    glm::dvec3 target{0.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDegrees = 30.0;  // perspective: full vertical angle
    double viewWidth = 2.0;     // orthographic: world units across the image
    int width = 512;            // pixels
    int height = 512;

    double aspect() const { return double(width) / double(height); }
    double distance() const;  // |target - eye|

    bool operator==(const Camera&) const = default;
};

// Throws isocut::Error naming the problem when the camera cannot make rays: eye
// at the target, up parallel to the view direction, a field of view outside
// (0, 180), a non-positive view width or image size, non-finite values.
void validate(const Camera& camera);

// The camera's orthonormal frame: forward points from eye to target, right and
// up span the image plane (right = x grows, up = y shrinks in pixel terms).
struct CameraBasis {
    glm::dvec3 forward;
    glm::dvec3 right;
    glm::dvec3 up;
};
CameraBasis basisOf(const Camera& camera);  // validates

// Precomputes the frame once so that per-pixel ray generation is a few
// multiply-adds; construct one per image (it is cheap to copy to threads).
class RayGenerator {
  public:
    explicit RayGenerator(const Camera& camera);  // validates

    // The ray through the centre of pixel (x, y), y = 0 the top row.
    Ray pixelRay(int x, int y) const { return imageRay(x + 0.5, y + 0.5); }

    // The ray through a continuous image position in pixels: (0, 0) is the
    // top-left corner of the image, (width, height) the bottom-right one.
    Ray imageRay(double px, double py) const;

    // Where a world point lands in continuous pixel coordinates (the inverse of
    // imageRay), or nothing when it is not in front of the eye / image plane.
    std::optional<glm::dvec2> project(const glm::dvec3& world) const;

    const Camera& camera() const { return camera_; }
    const CameraBasis& basis() const { return basis_; }

  private:
    Camera camera_;
    CameraBasis basis_;
    double halfWidth_;   // perspective: tan of half the horizontal fov; ortho: world units
    double halfHeight_;  // likewise, vertical
};

}  // namespace isocut
