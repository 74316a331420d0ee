#include "viewer/slice.h"

#include "render/render_volume.h"
#include "util/error.h"
#include "viewer/pick.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <openvdb/tools/Interpolation.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace isocut {

glm::dvec3 SliceFrame::world(double px, double py) const
{
    const double s = double(size);
    return centre + u * (half * (2.0 * px / s - 1.0)) + v * (half * (1.0 - 2.0 * py / s));
}

glm::dvec2 SliceFrame::pixel(const glm::dvec3& w) const
{
    const glm::dvec3 d = w - centre;
    const double s = double(size);
    return {(glm::dot(d, u) / half + 1.0) * 0.5 * s, (1.0 - glm::dot(d, v) / half) * 0.5 * s};
}

double SliceFrame::distance(const glm::dvec3& w) const
{
    return glm::dot(w - centre, normal);
}

SliceFrame sliceFrame(const CutPlaneSpec& plane, const WorldBox& box, int size, const Camera* view)
{
    if (size < 1) throw Error("a slice needs at least 1 pixel a side");
    const double len = glm::length(plane.normal);
    if (!(len > 0.0) || !std::isfinite(len)) throw Error("a slice needs a plane with a non-zero normal");
    SliceFrame f;
    f.size = size;
    f.normal = plane.normal / len;
    const glm::dvec3 h =
        std::abs(f.normal.x) > std::cos(glm::radians(25.0)) ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    f.v = glm::normalize(glm::cross(f.normal, h));
    f.u = glm::cross(f.v, f.normal);
    if (view) {
        const CameraBasis b = basisOf(*view);
        const glm::dvec3 up = b.up - f.normal * glm::dot(b.up, f.normal);
        if (glm::length(up) > 1e-3) {
            const glm::dvec3 v = glm::normalize(up);
            const glm::dvec3 r = b.right - f.normal * glm::dot(b.right, f.normal) - v * glm::dot(b.right, v);
            f.v = v;
            f.u = glm::length(r) > 1e-3 ? glm::normalize(r) : glm::cross(v, f.normal);
        }
    }
    const glm::dvec3 c = box.centre();
    f.centre = c - f.normal * glm::dot(c - plane.point, f.normal);
    // The box's projection onto the plane, as a square about the centre: the
    // cross-section lies inside it whatever the tilt.
    double half = 0.0;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner((k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y,
                                (k & 4) ? box.hi.z : box.lo.z);
        const glm::dvec3 d = corner - f.centre;
        half = std::max({half, std::abs(glm::dot(d, f.u)), std::abs(glm::dot(d, f.v))});
    }
    f.half = std::max(1e-9, half);
    return f;
}

SliceSampler::SliceSampler(const RenderVolume& volume) : volume_(volume)
{
    const openvdb::CoordBBox b = volume.density().evalActiveVoxelBoundingBox();
    lo_ = glm::dvec3(b.min().x(), b.min().y(), b.min().z());
    hi_ = glm::dvec3(b.max().x(), b.max().y(), b.max().z());
}

float SliceSampler::at(const glm::dvec3& world) const
{
    const glm::dvec3 p = glm::dvec3(volume_.worldToIndex() * glm::dvec4(world, 1.0));
    if (!(p.x >= lo_.x && p.y >= lo_.y && p.z >= lo_.z && p.x <= hi_.x && p.y <= hi_.y && p.z <= hi_.z))
        return std::numeric_limits<float>::quiet_NaN();
    return float(densityAt(volume_, p));
}

void SliceSampler::sample(const SliceFrame& f, std::vector<float>& out) const
{
    const int n = f.size;
    out.resize(std::size_t(n) * std::size_t(n));
    const glm::dmat4& m = volume_.worldToIndex();
    tbb::parallel_for(0, n, [&](int y) {
        // One accessor per row: its cache follows the row through the tree.
        const auto acc = volume_.density().getConstAccessor();
        for (int x = 0; x < n; ++x) {
            const glm::dvec3 p = glm::dvec3(m * glm::dvec4(f.world(x + 0.5, y + 0.5), 1.0));
            float v = std::numeric_limits<float>::quiet_NaN();
            if (p.x >= lo_.x && p.y >= lo_.y && p.z >= lo_.z && p.x <= hi_.x && p.y <= hi_.y && p.z <= hi_.z)
                v = float(openvdb::tools::BoxSampler::sample(acc, openvdb::Vec3R(p.x, p.y, p.z)));
            out[std::size_t(y) * std::size_t(n) + std::size_t(x)] = v;
        }
    });
}

void colourSlice(const std::vector<float>& d, int n, const SliceLook& look, Rgb8Image& out)
{
    if (d.size() != std::size_t(n) * std::size_t(n)) throw Error("colourSlice: density and size differ");
    if (out.width != n || out.height != n) out = Rgb8Image(n, n);
    const ColourTable& table = colourTable(look.map);
    // Rows in parallel; each writes its own pixels only.
    tbb::parallel_for(0, n, [&](int y) {
        for (int x = 0; x < n; ++x) {
            const float v = d[std::size_t(y) * std::size_t(n) + std::size_t(x)];
            Rgb8 c = look.background;
            if (v == v) {
                const float t = look.window.toUnit(v);
                c = toRgb8(table[std::size_t(std::lround(t * 255.0f))]);
            }
            std::uint8_t* p = out.pixel(x, y);
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
        }
    });
    for (std::size_t s = 0; s < look.thresholds.size(); ++s) {
        const float T = look.thresholds[s];
        const Rgb8 c = s < look.contourColours.size() ? look.contourColours[s] : Rgb8{255, 255, 255};
        auto in = [&](int x, int y, bool& valid) {
            const float v = d[std::size_t(y) * std::size_t(n) + std::size_t(x)];
            valid = v == v;
            return v > T;
        };
        tbb::parallel_for(0, n, [&](int y) {
            for (int x = 0; x < n; ++x) {
                bool ok = false, okR = false, okD = false;
                const bool here = in(x, y, ok);
                if (!ok) continue;
                const bool right = x + 1 < n && in(x + 1, y, okR) != here && okR;
                const bool down = y + 1 < n && in(x, y + 1, okD) != here && okD;
                if (!right && !down) continue;
                std::uint8_t* p = out.pixel(x, y);
                p[0] = c.r;
                p[1] = c.g;
                p[2] = c.b;
            }
        });
    }
}

}  // namespace isocut
