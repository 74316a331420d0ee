#include "render/cast_image.h"

#include "cut/cut_view.h"
#include "render/hit_samples.h"
#include "render/ray_loop.h"

namespace isocut {

TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested, RayHits wanted)
{
    return requested == TraversalKind::Auto ? volume.autoTraversal(wanted) : requested;
}

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& o,
                    const CastControl& control)
{
    // Hit counts and translucency walk every ray to its end.
    const TraversalKind kind =
        resolveTraversal(volume, o.traversal, o.hitCount || o.translucency ? RayHits::All : RayHits::First);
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
    const bool done = runRayLoop(
        volume, kind, o.finder, source, control, img.stats, [&](auto& tracer, CastTally& tally, auto&& rays) {
            SampleMaker maker(volume, o, setup, tracer.samples());
            std::vector<HitSample> samples;
            rays([&](const LoopRay& r) {
                if (r.culled()) {  // no hit: no cut, trace or shading to compute
                    std::uint8_t* p = img.colour.pixel(r.x, r.y);
                    p[0] = none.colour.r;
                    p[1] = none.colour.g;
                    p[2] = none.colour.b;
                    if (o.depth) img.depth.at(r.x, r.y) = none.depth;
                    if (o.hitCount) img.hitCount.at(r.x, r.y) = 0.0f;
                    return;
                }
                const RayCut cut = view.ray(r.x, r.y);
                const CutShader::Trace trace = shader.traceFor(cut);
                samples.clear();
                std::uint32_t count = 0;
                std::uint64_t crossed = 0;
                bool found = false;
                tally.counters += tracer.trace(r.index, r.depths, [&](const SurfaceHit& h) {
                    if (h.kind == HitKind::Touch) return true;  // a graze shows nothing
                    ++count;
                    const float t = float(h.t);
                    const bool visible = cut.visible(t, h.surface);
                    if (trace == CutShader::Trace::FirstKept) {
                        if (!found && visible) {
                            samples.push_back(maker.make(h, r.world.dir));
                            found = true;
                        }
                        // Past the last depth any cut keeps, nothing more can show.
                        return o.hitCount || (!found && !(t > cut.end()));
                    }
                    if (trace == CutShader::Trace::All) {
                        samples.push_back(visible ? maker.make(h, r.world.dir) : SampleMaker::bare(h));
                        return true;
                    }
                    // Opaque: only the first kept hit can show (a cap before it
                    // is drawn from crossings); later ones are crossings too.
                    samples.push_back(visible && !found ? maker.make(h, r.world.dir) : SampleMaker::bare(h));
                    found = found || visible;
                    crossed |= std::uint64_t(1) << h.surface;
                    return o.hitCount || !((found || t > cut.end()) && crossed == everySurface);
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
    if (!done) return CastImage{};
    return img;
}

}  // namespace isocut
