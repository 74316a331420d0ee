#include "camera/camera.h"

#include "util/error.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <string>

namespace isocut {

namespace {

bool finite(const glm::dvec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

double Camera::distance() const
{
    return glm::length(target - eye);
}

void validate(const Camera& c)
{
    if (!finite(c.eye) || !finite(c.target) || !finite(c.up))
        throw Error("camera: eye, target and up must be finite");
    if (c.width < 1 || c.height < 1)
        throw Error("camera: image size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                    " must be at least 1x1");
    const glm::dvec3 view = c.target - c.eye;
    const double len = glm::length(view);
    if (!(len > 0.0)) throw Error("camera: eye and target are the same point");
    const double upLen = glm::length(c.up);
    if (!(upLen > 0.0)) throw Error("camera: up vector has zero length");
    // sin of the angle between up and the view direction; below ~1e-6 rad the
    // right vector is numerically meaningless.
    if (glm::length(glm::cross(view / len, c.up / upLen)) < 1e-6)
        throw Error("camera: up vector is parallel to the view direction");
    if (c.projection == Projection::Perspective) {
        if (!(c.fovYDegrees > 0.0 && c.fovYDegrees < 180.0))
            throw Error("camera: field of view " + std::to_string(c.fovYDegrees) +
                        " degrees must lie strictly between 0 and 180");
    } else if (!(c.viewWidth > 0.0 && std::isfinite(c.viewWidth))) {
        throw Error("camera: orthographic view width " + std::to_string(c.viewWidth) + " must be positive");
    }
}

CameraBasis basisOf(const Camera& c)
{
    validate(c);
    CameraBasis b;
    b.forward = glm::normalize(c.target - c.eye);
    b.right = glm::normalize(glm::cross(b.forward, c.up));
    b.up = glm::cross(b.right, b.forward);
    return b;
}

RayGenerator::RayGenerator(const Camera& camera) : camera_(camera), basis_(basisOf(camera))
{
    if (camera.projection == Projection::Perspective) {
        halfHeight_ = std::tan(glm::radians(camera.fovYDegrees) * 0.5);
        halfWidth_ = halfHeight_ * camera.aspect();
    } else {
        halfWidth_ = camera.viewWidth * 0.5;
        halfHeight_ = halfWidth_ / camera.aspect();
    }
}

Ray RayGenerator::imageRay(double px, double py) const
{
    // Normalised image-plane coordinates in [-1, 1], +v towards the top.
    const double u = 2.0 * px / camera_.width - 1.0;
    const double v = 1.0 - 2.0 * py / camera_.height;
    const glm::dvec3 offset = (u * halfWidth_) * basis_.right + (v * halfHeight_) * basis_.up;
    if (camera_.projection == Projection::Perspective)
        return Ray{camera_.eye, glm::normalize(basis_.forward + offset)};
    return Ray{camera_.eye + offset, basis_.forward};
}

std::optional<glm::dvec2> RayGenerator::project(const glm::dvec3& world) const
{
    const glm::dvec3 d = world - camera_.eye;
    const double depth = glm::dot(d, basis_.forward);
    double u = glm::dot(d, basis_.right);
    double v = glm::dot(d, basis_.up);
    if (camera_.projection == Projection::Perspective) {
        if (!(depth > 0.0)) return std::nullopt;
        u /= depth;
        v /= depth;
    } else if (depth < 0.0) {
        return std::nullopt;
    }
    u /= halfWidth_;
    v /= halfHeight_;
    return glm::dvec2((u + 1.0) * 0.5 * camera_.width, (1.0 - v) * 0.5 * camera_.height);
}

}  // namespace isocut
