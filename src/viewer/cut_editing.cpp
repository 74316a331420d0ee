#include "viewer/cut_editing.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace isocut {

namespace {

int nextRegion(const std::vector<CutPlaneSpec>& cuts)
{
    int r = 0;
    for (const CutPlaneSpec& c : cuts)
        if (c.mode == CutPlaneSpec::Mode::Carve) r = std::max(r, c.region + 1);
    return r;
}

glm::dvec3 unit(const glm::dvec3& v)
{
    return v / glm::length(v);
}

// World units covered by one pixel at distance depth along the view direction.
double pixelSize(const Camera& camera, double depth)
{
    if (camera.projection == Projection::Orthographic) return camera.viewWidth / camera.width;
    return 2.0 * depth * std::tan(glm::radians(camera.fovYDegrees) * 0.5) / camera.height;
}

glm::dvec3 rotateAbout(const glm::dvec3& v, const glm::dvec3& axis, double degrees)
{
    return glm::angleAxis(glm::radians(degrees), unit(axis)) * v;
}

}  // namespace

glm::dvec3 pointOnRay(const Camera& camera, glm::dvec2 p, double t)
{
    const Ray r = RayGenerator(camera).imageRay(p.x, p.y);
    return r.at(t);
}

CutPlaneSpec planeFacingViewer(const Camera& camera, const glm::dvec3& point)
{
    CutPlaneSpec c;
    c.point = point;
    c.normal = basisOf(camera).forward;
    return c;
}

CutPlaneSpec axisPlane(const Camera& camera, const WorldBox& box, int axis)
{
    CutPlaneSpec c;
    c.point = box.centre();
    c.normal = glm::dvec3(0.0);
    // Normal away from the eye, so the eye's half is the one cut away; an eye
    // level with the centre goes by the view direction.
    double away = c.point[axis] - camera.eye[axis];
    if (away == 0) away = basisOf(camera).forward[axis];
    c.normal[axis] = away >= 0 ? 1.0 : -1.0;
    return c;
}

double dragAlongNormal(const Camera& camera, const CutPlaneSpec& plane, glm::dvec2 a, glm::dvec2 b)
{
    const RayGenerator rays(camera);
    const glm::dvec3 n = unit(plane.normal);
    const glm::dvec3 toPoint = plane.point - camera.eye;
    const double depth = std::max(glm::dot(toPoint, rays.basis().forward), 1e-9);
    const double px = pixelSize(camera, depth);
    // Step along the normal by about a hundred pixels' worth so the image of
    // the step is well conditioned.
    const double step = 100.0 * px;
    const auto p0 = rays.project(plane.point);
    const auto p1 = rays.project(plane.point + step * n);
    const glm::dvec2 mouse = b - a;
    if (p0 && p1) {
        const glm::dvec2 d = *p1 - *p0;
        const double len2 = glm::dot(d, d);
        if (len2 >= 1.0) return glm::dot(mouse, d) / len2 * step;
    }
    const double away = glm::dot(n, rays.basis().forward) >= 0 ? 1.0 : -1.0;
    return -mouse.y * px * away;
}

CutPlaneSpec moved(CutPlaneSpec plane, double distance)
{
    plane.point += distance * unit(plane.normal);
    return plane;
}

CutPlaneSpec arcballRotate(const Camera& camera, CutPlaneSpec plane, glm::dvec2 a, glm::dvec2 b)
{
    const RayGenerator rays(camera);
    const CameraBasis& f = rays.basis();
    glm::dvec2 c(camera.width * 0.5, camera.height * 0.5);
    if (const auto p = rays.project(plane.point)) c = *p;
    const double radius = std::min(camera.width, camera.height) / 3.0;
    // Image position -> unit vector on the ball, in (right, up, towards the eye).
    auto onBall = [&](glm::dvec2 q) {
        glm::dvec3 v((q.x - c.x) / radius, -(q.y - c.y) / radius, 0.0);
        const double r2 = v.x * v.x + v.y * v.y;
        if (r2 <= 1.0)
            v.z = std::sqrt(1.0 - r2);
        else
            v /= std::sqrt(r2);
        return v;
    };
    const glm::dvec3 va = onBall(a), vb = onBall(b);
    const glm::dvec3 axis = glm::cross(va, vb);
    const double s = glm::length(axis);
    const glm::dvec3 n = unit(plane.normal);
    if (s < 1e-12) {
        plane.normal = n;
        return plane;
    }
    const double angle = std::atan2(s, glm::dot(va, vb));
    const glm::dvec3 worldAxis = axis.x * f.right + axis.y * f.up - axis.z * f.forward;
    plane.normal = unit(glm::angleAxis(angle, worldAxis / s) * n);
    return plane;
}

std::vector<CutPlaneSpec> carvedCorner(const Camera& camera, const glm::dvec3& corner,
                                       const std::vector<CutPlaneSpec>& cuts)
{
    std::vector<CutPlaneSpec> planes;
    const int region = nextRegion(cuts);
    for (int axis = 0; axis < 3; ++axis) {
        CutPlaneSpec c;
        c.point = corner;
        c.mode = CutPlaneSpec::Mode::Carve;
        c.region = region;
        c.normal = glm::dvec3(0.0);
        // Removed: (X - P).N < 0 on every plane, i.e. the side of the eye.
        c.normal[axis] = camera.eye[axis] >= corner[axis] ? -1.0 : 1.0;
        planes.push_back(c);
    }
    return planes;
}

std::vector<CutPlaneSpec> carvedWedge(const Camera& camera, const glm::dvec3& corner,
                                      const std::vector<CutPlaneSpec>& cuts)
{
    std::vector<CutPlaneSpec> planes = carvedCorner(camera, corner, cuts);
    const glm::dvec3 e = glm::abs(camera.eye - corner);
    const int least = e.x <= e.y && e.x <= e.z ? 0 : (e.y <= e.z ? 1 : 2);
    planes.erase(planes.begin() + least);
    return planes;
}

CutPlaneSpec toggledMode(CutPlaneSpec plane, const std::vector<CutPlaneSpec>& cuts)
{
    if (plane.mode == CutPlaneSpec::Mode::Keep) {
        plane.mode = CutPlaneSpec::Mode::Carve;
        plane.region = nextRegion(cuts);
    } else {
        plane.mode = CutPlaneSpec::Mode::Keep;
        plane.region = 0;
    }
    return plane;
}

LightSpec draggedLight(const Camera& camera, LightSpec light, double dxPixels, double dyPixels,
                       double degreesPerPixel)
{
    const CameraBasis f = basisOf(camera);
    auto turn = [&](glm::dvec3 v) {
        v = rotateAbout(v, f.up, dxPixels * degreesPerPixel);
        return rotateAbout(v, f.right, dyPixels * degreesPerPixel);
    };
    if (light.type == LightSpec::Type::Directional) {
        light.direction = unit(turn(light.direction.value_or(f.forward)));
    } else {
        const glm::dvec3 p = light.position.value_or(camera.eye);
        light.position = camera.target + turn(p - camera.target);
    }
    return light;
}

}  // namespace isocut
