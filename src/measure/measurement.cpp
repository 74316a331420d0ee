#include "measure/measurement.h"

#include "util/error.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace isocut {

namespace {

void put(Rgb8Image& im, long x, long y, const std::uint8_t* c)
{
    if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
    std::copy_n(c, 3, im.pixel(int(x), int(y)));
}

void square(Rgb8Image& im, glm::dvec2 p, int half, const std::uint8_t* c)
{
    const long cx = long(std::floor(p.x)), cy = long(std::floor(p.y));
    for (long y = cy - half; y <= cy + half; ++y)
        for (long x = cx - half; x <= cx + half; ++x) put(im, x, y, c);
}

// Far-off projections (a point just in front of the eye) are clamped so the
// step count stays bounded; such a segment is not meaningful on screen anyway.
bool drawable(glm::dvec2 p, const Rgb8Image& im)
{
    const double lim = 4.0 * double(std::max(im.width, im.height)) + 64.0;
    return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) < lim && std::abs(p.y) < lim;
}

}  // namespace

double measuredLength(const MeasurementSpec& m)
{
    return glm::length(m.b - m.a);
}

void drawMeasurements(Rgb8Image& image, const Camera& camera,
                      const std::vector<MeasurementSpec>& measurements)
{
    if (measurements.empty()) return;
    if (image.width != camera.width || image.height != camera.height)
        throw Error("drawMeasurements: a " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image for a " + std::to_string(camera.width) + "x" +
                    std::to_string(camera.height) + " camera");
    const RayGenerator rays(camera);
    static constexpr std::uint8_t kBorder[3] = {20, 20, 20};
    for (const MeasurementSpec& m : measurements) {
        std::optional<glm::dvec2> a = rays.project(m.a), b = rays.project(m.b);
        if (a && !drawable(*a, image)) a.reset();
        if (b && !drawable(*b, image)) b.reset();
        if (a && b) {
            const glm::dvec2 d = *b - *a;
            const int n = std::max(1, int(std::ceil(std::max(std::abs(d.x), std::abs(d.y)))));
            for (int i = 0; i <= n; ++i) {
                const glm::dvec2 q = *a + d * (double(i) / double(n));
                put(image, long(std::floor(q.x)), long(std::floor(q.y)), kMeasureColour);
            }
        }
        for (const auto& p : {a, b})
            if (p) {
                square(image, *p, 3, kBorder);
                square(image, *p, 2, kMeasureColour);
            }
    }
}

}  // namespace isocut
