#include "camera/turntable.h"

#include "util/error.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace isocut {

namespace {

// Rodrigues' rotation of v about the unit axis k by angle a.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double a)
{
    const double c = std::cos(a), s = std::sin(a);
    return v * c + glm::cross(k, v) * s + k * (glm::dot(k, v) * (1.0 - c));
}

}  // namespace

Camera turntableFrame(const Camera& camera, const glm::dvec3& axis, int frame, int frames)
{
    if (frames < 1) throw Error("a turntable needs at least 1 frame, got " + std::to_string(frames));
    if (frame < 0 || frame >= frames)
        throw Error("turntable frame " + std::to_string(frame) + " outside 0.." + std::to_string(frames - 1));
    const double len = glm::length(axis);
    if (!(len > 0.0) || !std::isfinite(len)) throw Error("a turntable needs a non-zero, finite axis");
    if (frame == 0) return camera;
    const glm::dvec3 k = axis / len;
    const double a = 2.0 * std::numbers::pi * double(frame) / double(frames);
    Camera c = camera;
    c.eye = camera.target + rotate(camera.eye - camera.target, k, a);
    c.up = rotate(camera.up, k, a);
    return c;
}

glm::dvec3 turntableAxis(const Camera& camera, const std::string& name)
{
    if (name == "x") return {1, 0, 0};
    if (name == "y") return {0, 1, 0};
    if (name == "z") return {0, 0, 1};
    if (name == "up") return camera.up;
    throw Error("turntable axis '" + name + "': expected x, y, z or up");
}

}  // namespace isocut
