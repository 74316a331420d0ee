#include "render/cast_image.h"

#include "camera/framing.h"
#include "cut/cut_view.h"
#include "render/hit_samples.h"
#include "render/ray_loop.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <vector>

namespace isocut {

bool castsInPackets(const RenderVolume& volume, const CastOptions& o)
{
    // The linear finder's packets test their spans in the lanes spanLanes names.
    return o.packets && (o.spanLanes || o.finder.method != HitMethod::Linear) && !volume.isBrick();
}

double pixelFootprint(const RenderVolume& volume, const Camera& camera)
{
    const RayGenerator gen(camera);
    const WorldBox box = volume.worldBox();
    const glm::dvec3 middle = 0.5 * (box.lo + box.hi);
    const int x = camera.width / 2, y = camera.height / 2;
    const Ray r0 = gen.pixelRay(x, y);
    const double t = std::max(0.0, glm::dot(middle - r0.origin, r0.dir));
    const auto indexAt = [&](const Ray& r) {
        return glm::dvec3(volume.worldToIndex() * glm::dvec4(r.origin + t * r.dir, 1.0));
    };
    const glm::dvec3 p0 = indexAt(r0);
    return std::max(glm::length(indexAt(gen.pixelRay(x + 1, y)) - p0),
                    glm::length(indexAt(gen.pixelRay(x, y + 1)) - p0));
}

bool castsImageInPackets(const RenderVolume& volume, const Camera& camera, const CastOptions& o)
{
    return castsInPackets(volume, o) && pixelFootprint(volume, camera) <= kPacketFootprint;
}

TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested, RayHits wanted)
{
    return requested == TraversalKind::Auto ? volume.autoTraversal(wanted) : requested;
}

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& o,
                    const CastControl& control)
{
    // Hit counts and translucency walk every ray to its end; packets sweep
    // the flat traversal's bits (RayTracer::tracePacket's conditions).
    const bool inPackets = castsImageInPackets(volume, camera, o);
    const TraversalKind kind = resolveTraversal(volume, o.traversal,
                                                inPackets                      ? RayHits::InPackets
                                                : o.hitCount || o.translucency ? RayHits::All
                                                                               : RayHits::First);
    const CutView view(camera, o.cuts);
    const ShadingSetup setup(volume, o);
    const CutShader shader(view, setup.style, setup.layout);
    const std::size_t surfaces = volume.surfaceCount();
    const std::uint64_t everySurface =
        surfaces >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << surfaces) - 1;

    CastImage img;
    img.colour = Rgb8Image(camera.width, camera.height);
    if (o.depth) img.depth = FloatImage::depth(camera.width, camera.height);
    if (o.hitCount) img.hitCount = FloatImage::hitCounts(camera.width, camera.height);

    // What a pixel shows without a hit: the background, whatever its cut (a
    // cap needs a solid around the ray, known only from its crossings).
    const CutShader::Pixel none = shader.shade({}, view.ray(0, 0), 0, 0);
    const PixelRays source(volume, camera, o.rayBounds);
    // One pixel's ray: its cut, the hits it keeps, and when it wants no more.
    struct PixelCast {
        RayCut cut;
        CutShader::Trace trace{};
        std::vector<HitSample> samples;
        std::uint32_t count = 0;
        std::uint64_t crossed = 0;
        bool found = false;
        glm::dvec3 dir{0.0};

        void begin(const RayCut& c, CutShader::Trace t, const glm::dvec3& worldDir)
        {
            cut = c;
            trace = t;
            dir = worldDir;
            samples.clear();
            count = 0;
            crossed = 0;
            found = false;
        }
        // The tracer's sink: whether the ray should go on.
        bool take(const SurfaceHit& h, SampleMaker& maker, bool hitCount, std::uint64_t everySurface)
        {
            if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
            ++count;
            const float t = float(h.t);
            const bool visible = cut.visible(t, h.surface);
            if (trace == CutShader::Trace::FirstKept) {
                if (!found && visible) {
                    samples.push_back(maker.make(h, dir));
                    found = true;
                }
                // Past the last depth any cut keeps, nothing more can show.
                return hitCount || (!found && !(t > cut.end()));
            }
            if (trace == CutShader::Trace::All) {
                samples.push_back(visible ? maker.make(h, dir) : SampleMaker::bare(h));
                return true;
            }
            // Opaque: only the first kept hit can show (a cap before it
            // is drawn from crossings); later ones are crossings too.
            samples.push_back(visible && !found ? maker.make(h, dir) : SampleMaker::bare(h));
            found = found || visible;
            crossed |= std::uint64_t(1) << h.surface;
            return hitCount || !((found || t > cut.end()) && crossed == everySurface);
        }
    };
    const auto write = [&](int x, int y, const CutShader::Pixel& px, std::uint32_t count) {
        std::uint8_t* p = img.colour.pixel(x, y);
        p[0] = px.colour.r;
        p[1] = px.colour.g;
        p[2] = px.colour.b;
        if (o.depth) img.depth.at(x, y) = px.depth;
        if (o.hitCount) img.hitCount.at(x, y) = float(count);
    };

    const bool done = runRayLoop(
        volume, kind, o.finder, source, control, img.stats, [&](auto& tracer, CastTally& tally, auto&& rays) {
            SampleMaker maker(volume, o, setup, tracer.samples());
            tracer.setPackets(inPackets);
            const auto finish = [&](const LoopRay& r, const PixelCast& pc) {
                write(r.x, r.y, shader.shade(pc.samples, pc.cut, r.x, r.y), pc.count);
                tally.hits += o.hitCount ? pc.count : pc.samples.size();
            };
            if (!tracer.packetsApply()) {
                PixelCast pc;
                rays([&](const LoopRay& r) {
                    if (r.culled()) {  // no hit: no cut, trace or shading to compute
                        write(r.x, r.y, none, 0);
                        return;
                    }
                    const RayCut cut = view.ray(r.x, r.y);
                    pc.begin(cut, shader.traceFor(cut), r.world.dir);
                    tally.counters += tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
                        return pc.take(h, maker, o.hitCount, everySurface);
                    });
                    finish(r, pc);
                });
            } else {
                std::array<PixelCast, RayPacket::kMax> pcs;
                forEachPacket(
                    rays, [&](const LoopRay& r) { write(r.x, r.y, none, 0); },
                    [&](const RayPacket& p) {
                        for (int i = 0; i < p.n; ++i) {
                            const LoopRay& r = *p.rays[std::size_t(i)];
                            const RayCut cut = view.ray(r.x, r.y);
                            pcs[std::size_t(i)].begin(cut, shader.traceFor(cut), r.world.dir);
                        }
                        tally.counters += tracer.tracePacket(
                            p.index.data(), p.depths.data(), p.n, [&](int i, const SurfaceHit& h) {
                                return pcs[std::size_t(i)].take(h, maker, o.hitCount, everySurface);
                            });
                        for (int i = 0; i < p.n; ++i) finish(*p.rays[std::size_t(i)], pcs[std::size_t(i)]);
                    });
            }
            tally.normals += maker.normals;
            tally.textureLookups += maker.textureLookups;
        });
    if (!done) return CastImage{};
    return img;
}

}  // namespace isocut
