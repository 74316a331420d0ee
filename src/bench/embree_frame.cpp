#include "bench/embree_frame.h"

#include "bench/embree_scene.h"
#include "shade/blinn_phong.h"
#include "shade/pixel.h"

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace isocut {

namespace {

constexpr int kBlockW = 4, kBlockH = 2;  // one rtcIntersect8 packet
constexpr int kTile = 16;                // pixels, as castImage's tiles

}  // namespace

void renderMeshFrame(const EmbreeScene& scene, const Camera& camera, const MeshFrameOptions& o,
                     MeshFrame& out)
{
    const int width = camera.width, height = camera.height;
    if (out.colour.width != width || out.colour.height != height) out.colour = Rgb8Image(width, height);
    if (o.depth && (out.depth.width != width || out.depth.height != height))
        out.depth = FloatImage::depth(width, height);
    if (!o.depth) out.depth = FloatImage();

    const RayGenerator rays(camera);
    const BlinnPhong phong(o.lighting, o.material);
    const Rgb8 surface = toRgb8(o.colour);
    const Rgb8 flat = shadePixel(surface, 255);  // unshaded hits: as isocut's shading = false
    RTCScene rtc = static_cast<RTCScene>(scene.handle());
    constexpr float kInf = std::numeric_limits<float>::infinity();

    const int blocksX = (width + kBlockW - 1) / kBlockW, blocksY = (height + kBlockH - 1) / kBlockH;
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, blocksY, kTile / kBlockH, 0, blocksX, kTile / kBlockW),
        [&](const auto& r) {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            alignas(32) int valid[8];
            alignas(32) RTCRayHit8 packet;
            glm::dvec3 dirs[8];
            for (int by = r.rows().begin(); by != r.rows().end(); ++by)
                for (int bx = r.cols().begin(); bx != r.cols().end(); ++bx) {
                    for (int i = 0; i < 8; ++i) {
                        const int x = bx * kBlockW + (i & 3), y = by * kBlockH + (i >> 2);
                        valid[i] = x < width && y < height ? -1 : 0;
                        const Ray ray = rays.pixelRay(x < width ? x : width - 1, y < height ? y : height - 1);
                        dirs[i] = ray.dir;
                        packet.ray.org_x[i] = float(ray.origin.x);
                        packet.ray.org_y[i] = float(ray.origin.y);
                        packet.ray.org_z[i] = float(ray.origin.z);
                        packet.ray.dir_x[i] = float(ray.dir.x);
                        packet.ray.dir_y[i] = float(ray.dir.y);
                        packet.ray.dir_z[i] = float(ray.dir.z);
                        packet.ray.tnear[i] = 0.0f;
                        packet.ray.tfar[i] = kInf;
                        packet.ray.time[i] = 0.0f;
                        packet.ray.mask[i] = ~0u;
                        packet.ray.id[i] = unsigned(i);
                        packet.ray.flags[i] = 0;
                        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                    }
                    rtcIntersect8(valid, rtc, &context, &packet);
                    for (int i = 0; i < 8; ++i) {
                        if (!valid[i]) continue;
                        const int x = bx * kBlockW + (i & 3), y = by * kBlockH + (i >> 2);
                        const bool hit = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
                        Rgb8 c = o.background;
                        if (hit && !o.shading) c = flat;
                        if (hit && o.shading) {
                            const glm::vec3 v = -glm::vec3(dirs[i]);
                            const glm::vec3 ng(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]);
                            const float len = glm::length(ng);
                            const glm::vec3 n = len > 0.0f ? ng / len : v;
                            const glm::vec3 p =
                                glm::vec3(packet.ray.org_x[i], packet.ray.org_y[i], packet.ray.org_z[i]) -
                                packet.ray.tfar[i] * v;
                            c = shadePixel(surface, quantizeIntensity(phong.intensity(p, n, v)));
                        }
                        std::uint8_t* px = out.colour.pixel(x, y);
                        px[0] = c.r;
                        px[1] = c.g;
                        px[2] = c.b;
                        if (o.depth) out.depth.at(x, y) = hit ? packet.ray.tfar[i] : kInf;
                    }
                }
        });
}

}  // namespace isocut
