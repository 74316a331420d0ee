// What each effect costs over the bare cast (first hit, no shading): shading
// with either normal method, a texture lookup, a second surface, tracing every
// hit; and, from the intersection buffer, stored normals, translucency and
// caps. Times and bytes, all casts of one table interleaved.
#include "bench/cast_timing.h"
#include "bench/datasets.h"
#include "bench/effects_buffer.h"
#include "bench/suite.h"
#include "render/render_volume.h"
#include "volume/value_stats.h"

namespace isocut {

std::vector<Table> runEffects(const BenchOptions& opt)
{
    const int repeats = opt.quick ? 3 : opt.repeats;
    const int image = opt.quick ? 128 : 512;
    opt.say("effects: loading CThead");
    const BenchDataset one = paperDataset("CThead", opt.volumesDir, false);
    const BenchDataset two = one.real ? paperDataset("CThead", opt.volumesDir, true) : [&] {
        BenchDataset d = generatedDataset("nested:res=128");
        return d;
    }();
    const Camera cam = one.camera(image);

    CastOptions bare = paperCast("linear");
    bare.shading = false;
    CastOptions shaded = paperCast("linear");
    CastOptions analytic = shaded;
    analytic.normals = NormalMethod::Analytic;
    CastOptions textured = shaded;
    const ValueStats range = valueStats(one.volume->density(), 1);
    textured.texture = TextureMap{&one.volume->samples(), one.volume->worldToIndex(), ColourMapId::Viridis,
                                  range.min, range.max};
    CastOptions allHits = bare;
    allHits.hitCount = true;

    struct Effect {
        std::string name;
        const BenchDataset* d;
        CastOptions o;
        double bytes;  // extra bytes over the bare cast's volume
    };
    // A texture is another grid of the same extent; here the density itself.
    const double texBytes = double(one.volume->density().memUsage());
    const double pixels = double(image) * image;
    std::vector<Effect> effects{
        {"bare cast (first hit, no shading)", &one, bare, 0},
        {"+ shading, paper normals", &one, shaded, 0},
        {"+ shading, analytic normals", &one, analytic, 0},
        {"+ shading + texture (density through viridis)", &one, textured, texBytes},
        {two.thresholds.size() > 1 ? "+ shading, 2 surfaces (skin 600, bone 1250)"
                                   : "+ shading, 2nd volume (stand-in)",
         &two, shaded, double(two.volume->bytes()) - double(one.volume->bytes())},
        {"all hits traced (hit counts)", &one, allHits, 4 * pixels},
    };
    if (two.thresholds.size() > 1) {
        effects[4].o.looks = {SurfaceLook{}, SurfaceLook{{1.0f, 1.0f, 0.9f}, 1.0f}};
    }
    std::vector<std::function<void()>> fns;
    std::vector<CastStats> stats(effects.size());
    for (std::size_t i = 0; i < effects.size(); ++i)
        fns.push_back(caster(*effects[i].d->volume, effects[i].d->camera(image), effects[i].o, &stats[i]));
    opt.say("effects: casts");
    const std::vector<Timing> t = timeSideBySide(repeats, fns);

    Table table;
    table.name = "effects";
    table.title = "Cost of each effect (" + one.name + (one.real ? "" : " stand-in") + ", " +
                  std::to_string(image) + "², linear finder; ratio against the bare cast, interleaved)";
    table.columns = {"effect", "ms", "× bare", "extra MB", "hits/pixel"};
    for (std::size_t i = 0; i < effects.size(); ++i)
        table.add(
            {effects[i].name, Cell::ms(t[i]), Cell::number(medianRatio(t[i], t[0]), 3),
             Cell::number(effects[i].bytes / 1e6, 3),
             Cell::number(double(stats[i].hits) / double(std::max<std::uint64_t>(1, stats[i].rays)), 3)});
    for (auto& row : bufferEffectRows(one, cam, repeats)) table.add(row);
    table.notes = {"extra MB: memory the effect needs beyond the bare cast's volume (texture samples, the "
                   "second surface's mask and bits, the hit-count image)."};
    for (const auto& n : bufferEffectNotes()) table.notes.push_back(n);
    return {table};
}

}  // namespace isocut
