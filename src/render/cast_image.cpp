#include "render/cast_image.h"

#include "cut/cut_view.h"
#include "render/hit_samples.h"
#include "render/ray_loop.h"

namespace isocut {

TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested)
{
    return requested == TraversalKind::Auto ? volume.autoTraversal() : requested;
}

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& o)
{
    const TraversalKind kind = resolveTraversal(volume, o.traversal);
    const CutView view(camera, o.cuts);
    const ShadingSetup setup(volume, o);
    const CutShader shader(view, setup.style, setup.layout);
    const bool firstOnly = shader.stopsAtFirstKeptHit();

    CastImage img;
    img.colour = Rgb8Image(camera.width, camera.height);
    if (o.depth) img.depth = FloatImage::depth(camera.width, camera.height);
    if (o.hitCount) img.hitCount = FloatImage::hitCounts(camera.width, camera.height);

    const PixelRays source(volume, camera, o.rayBounds);
    runRayLoop(volume, kind, o.finder, source, {}, img.stats,
               [&](auto& tracer, CastTally& tally, auto&& rays) {
                   SampleMaker maker(volume, o, setup, tracer.samples());
                   std::vector<HitSample> samples;
                   rays([&](const LoopRay& r) {
                       const RayCut cut = view.ray(r.x, r.y);
                       samples.clear();
                       std::uint32_t count = 0;
                       bool found = false;
                       tally.counters += tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
                           if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                           ++count;
                           if (!firstOnly) {
                               samples.push_back(maker.make(h, r.world.dir));
                               return true;
                           }
                           if (!found && cut.visible(float(h.t), h.surface)) {
                               samples.push_back(maker.make(h, r.world.dir));
                               found = true;
                           }
                           // Past the last depth any cut keeps, nothing more can show.
                           return o.hitCount || (!found && !(float(h.t) > cut.end()));
                       });
                       const CutShader::Pixel px = shader.shade(samples, cut, r.x, r.y);
                       std::uint8_t* p = img.colour.pixel(r.x, r.y);
                       p[0] = px.colour.r;
                       p[1] = px.colour.g;
                       p[2] = px.colour.b;
                       if (o.depth) img.depth.at(r.x, r.y) = px.depth;
                       if (o.hitCount) img.hitCount.at(r.x, r.y) = float(count);
                       tally.hits += o.hitCount ? count : samples.size();
                   });
                   tally.normals += maker.normals;
                   tally.textureLookups += maker.textureLookups;
               });
    return img;
}

}  // namespace isocut
