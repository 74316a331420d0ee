#include "camera/framing.h"

#include "util/error.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace isocut {

namespace {

// Rodrigues' rotation of v about the unit axis k.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double radians)
{
    const double c = std::cos(radians), s = std::sin(radians);
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

}  // namespace

Camera frameBox(Camera camera, const WorldBox& box, const glm::dvec3& fromDirection, double margin)
{
    const double dirLen = glm::length(fromDirection);
    if (!(dirLen > 0.0)) throw Error("camera framing: view direction has zero length");
    if (!(margin >= 1.0)) throw Error("camera framing: margin " + std::to_string(margin) + " must be ≥ 1");
    const glm::dvec3 from = fromDirection / dirLen;

    // A degenerate box (a point) still needs a finite distance.
    const double radius = std::max(0.5 * glm::length(box.hi - box.lo), 1e-9) * margin;

    const double upLen = glm::length(camera.up);
    if (!(upLen > 0.0) || glm::length(glm::cross(from, camera.up / upLen)) < 1e-3) {
        // Pick the world axis least aligned with the view.
        const glm::dvec3 a = glm::abs(from);
        camera.up = a.y <= a.x && a.y <= a.z ? glm::dvec3(0, 1, 0)
                    : a.z <= a.x             ? glm::dvec3(0, 0, 1)
                                             : glm::dvec3(1, 0, 0);
    }

    camera.target = box.centre();
    double distance;
    if (camera.projection == Projection::Perspective) {
        if (!(camera.fovYDegrees > 0.0 && camera.fovYDegrees < 180.0)) validate(camera);
        // The sphere fits when its angular radius is within the narrower half
        // field of view.
        const double halfY = glm::radians(camera.fovYDegrees) * 0.5;
        const double halfX = std::atan(std::tan(halfY) * camera.aspect());
        distance = radius / std::sin(std::min(halfX, halfY));
    } else {
        camera.viewWidth = 2.0 * radius * std::max(1.0, camera.aspect());
        distance = 2.0 * radius;  // the image plane lies outside the sphere
    }
    camera.eye = camera.target + distance * from;
    validate(camera);
    return camera;
}

Camera orbit(Camera camera, double yawDegrees, double pitchDegrees)
{
    validate(camera);
    const glm::dvec3 up = glm::normalize(camera.up);
    glm::dvec3 offset = camera.eye - camera.target;
    const double distance = glm::length(offset);

    offset = rotate(offset, up, glm::radians(yawDegrees));

    const double limit = glm::radians(89.0);
    const double elevation = std::asin(std::clamp(glm::dot(offset / distance, up), -1.0, 1.0));
    const double wanted = std::clamp(elevation + glm::radians(pitchDegrees), -limit, limit);
    // Rotating about (offset x up) raises the eye towards up.
    const glm::dvec3 axis = glm::normalize(glm::cross(offset, up));
    offset = rotate(offset, axis, wanted - elevation);

    // Rotations keep length up to rounding; restore it exactly.
    camera.eye = camera.target + offset * (distance / glm::length(offset));
    return camera;
}

Camera zoom(Camera camera, double factor)
{
    if (!(factor > 0.0 && std::isfinite(factor)))
        throw Error("camera zoom: factor " + std::to_string(factor) + " must be positive");
    validate(camera);
    if (camera.projection == Projection::Perspective)
        camera.eye = camera.target + (camera.eye - camera.target) * factor;
    else
        camera.viewWidth *= factor;
    return camera;
}

Camera pan(Camera camera, double dxPixels, double dyPixels)
{
    const CameraBasis b = basisOf(camera);
    const double worldPerPixel =
        camera.projection == Projection::Perspective
            ? 2.0 * camera.distance() * std::tan(glm::radians(camera.fovYDegrees) * 0.5) / camera.height
            : camera.viewWidth / camera.width;
    // The scene follows the mouse, so the camera moves the opposite way.
    const glm::dvec3 move = worldPerPixel * (-dxPixels * b.right + dyPixels * b.up);
    camera.eye += move;
    camera.target += move;
    return camera;
}

}  // namespace isocut
