// Camera moves the viewer calls: a default view that frames a bounding box,
// orbit around the target, zoom (dolly towards the target) and pan. Each takes
// a camera by value and returns the moved one; all keep image size, projection
// and field of view, and throw isocut::Error (via validate) on a camera that
// cannot make rays.
#pragma once

#include "camera/camera.h"

#include <glm/vec3.hpp>

namespace isocut {

// An axis-aligned world box, lo ≤ hi per axis (a point is a valid, empty box).
struct WorldBox {
    glm::dvec3 lo{0.0};
    glm::dvec3 hi{0.0};

    glm::dvec3 centre() const { return 0.5 * (lo + hi); }
};

// Looks at the box centre from the side `fromDirection` points to (the eye is
// at centre + d * normalize(fromDirection)), with d chosen so that the box's
// bounding sphere, and so all eight corners, fits inside the image with the
// given margin (1.1 = 10% to spare) in both directions. Orthographic cameras
// get a view width that fits the sphere and an eye outside it, so the box lies
// wholly in front of the image plane. If camera.up is parallel to
// fromDirection another axis is used for up.
Camera frameBox(Camera camera, const WorldBox& box, const glm::dvec3& fromDirection, double margin = 1.1);

// Turntable orbit about the target: yaw turns the eye about camera.up (positive
// = counter-clockwise seen from above, i.e. along +up); pitch raises the eye
// towards up (positive) or lowers it, stopping 1 degree short of the poles so
// that the view never flips. The distance to the target is unchanged.
Camera orbit(Camera camera, double yawDegrees, double pitchDegrees);

// Dolly: the eye moves along the view line so its distance to the target is
// multiplied by factor (< 1 comes closer). Orthographic cameras, whose image
// does not change with distance, scale their view width by factor instead so
// that zooming looks the same. factor must be positive.
Camera zoom(Camera camera, double factor);

// Moves eye and target together in the image plane so that what lies at the
// target's depth follows the mouse: it moves dx pixels right and dy pixels
// down (pixel y grows downwards).
Camera pan(Camera camera, double dxPixels, double dyPixels);

}  // namespace isocut
