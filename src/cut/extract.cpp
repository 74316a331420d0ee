#include "cut/extract.h"

#include "cut/composite.h"
#include "shade/oct_normal.h"
#include "shade/pixel.h"
#include "util/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace isocut {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Everything a row needs, read once per image.
struct Context {
    const CutView& view;
    const ExtractStyle& style;
    const std::uint32_t* offsets;
    const float* depth;
    const std::uint8_t* intensity;
    const std::uint32_t* normal;
    const std::uint8_t* surfaceKind;  // null without several surfaces / caps
    const std::uint16_t* texture;
    std::array<Rgb8, 64> colour{};
    std::array<float, 64> opacity{};
    int width;

    int surface(std::uint32_t h) const { return surfaceKind ? surfaceOf(surfaceKind[h]) : 0; }

    // The ray of pixel (x, y) as the renderer casts it (relighting and caps
    // shade at world points along it).
    Ray pixelRay(int x, int y) const { return view.rays().pixelRay(x, y); }

    // The paper's case, small enough to inline into the pixel loop.
    bool plainColour() const { return !style.relight && !style.texture; }
    Rgb8 plainHitColour(std::uint32_t h) const
    {
        return shadePixel(colour[std::size_t(surface(h))], intensity[h]);
    }

    Rgb8 hitColour(std::uint32_t h, int x, int y) const
    {
        const int s = surface(h);
        const Rgb8 base =
            texture ? toRgb8(colourMap(*style.texture, dequantizeUnit16(texture[h]))) : colour[s];
        if (!style.relight) return shadePixel(base, intensity[h]);
        const Ray r = pixelRay(x, y);
        const glm::dvec3 p = r.at(double(depth[h]));
        const float i =
            style.lighting->intensity(glm::vec3(p), decodeOctNormal(normal[h]), glm::vec3(-r.dir));
        return shadePixel(base, quantizeIntensity(i));
    }

    void write(std::uint8_t* rgb, float* z, int x, Rgb8 c, float t) const
    {
        rgb[3 * x] = c.r;
        rgb[3 * x + 1] = c.g;
        rgb[3 * x + 2] = c.b;
        if (z) z[x] = t;
    }
};

// The cut applies to all surfaces alike and carves nothing: the paper's loop,
// on the near/far row.
template <bool kPlain>
void firstHitRow(const Context& c, const CutView::Row& row, int y, std::uint8_t* rgb, float* z)
{
    const float* nearT = row.near(0);
    const float* farT = row.far(0);
    const std::uint32_t* off = c.offsets + std::size_t(y) * std::size_t(c.width);
    for (int x = 0; x < c.width; ++x) {
        // Pixels' hits lie in order in memory; asking early for those a few
        // pixels on hides the misses that the hit loop's branches would
        // otherwise serialise.
        if (x + 32 < c.width) {
            __builtin_prefetch(c.depth + off[x + 32]);
            if (kPlain) __builtin_prefetch(c.intensity + off[x + 32]);
        }
        const float n = nearT[x], f = farT[x];
        std::uint32_t shown = kNone;
        for (std::uint32_t h = off[x], e = off[x + 1]; h < e; ++h) {
            const float t = c.depth[h];
            if (t > f) break;
            if (t >= n) {
                shown = h;
                break;
            }
        }
        if (shown == kNone)
            c.write(rgb, z, x, c.style.background, kInf);
        else
            c.write(rgb, z, x, kPlain ? c.plainHitColour(shown) : c.hitColour(shown, x, y), c.depth[shown]);
    }
}

// Per-surface cuts or carved regions, first kept hit only.
void firstVisibleRow(const Context& c, const CutView::Row& row, int y, std::uint8_t* rgb, float* z)
{
    const std::uint32_t* off = c.offsets + std::size_t(y) * std::size_t(c.width);
    for (int x = 0; x < c.width; ++x) {
        const RayCut rc = row.at(x);
        const float end = rc.end();
        std::uint32_t shown = kNone;
        for (std::uint32_t h = off[x], e = off[x + 1]; h < e; ++h) {
            const float t = c.depth[h];
            if (t > end) break;
            if (rc.visible(t, c.surface(h))) {
                shown = h;
                break;
            }
        }
        if (shown == kNone)
            c.write(rgb, z, x, c.style.background, kInf);
        else
            c.write(rgb, z, x, c.hitColour(shown, x, y), c.depth[shown]);
    }
}

// A cut face that may carry a cap: its depth, the groups it bounds and the
// planes that may have made it.
struct Face {
    float t;
    std::uint8_t groups;
    const std::vector<int>* planes;
};

// Surfaces whose solid the ray is in, most recently entered last.
struct InsideStack {
    std::array<std::uint8_t, 64> s;
    int n = 0;

    void remove(int surface)
    {
        for (int i = 0; i < n; ++i)
            if (s[std::size_t(i)] == surface) {
                std::copy(s.begin() + i + 1, s.begin() + n, s.begin() + i);
                --n;
                return;
            }
    }
    void push(int surface)
    {
        remove(surface);
        s[std::size_t(n++)] = std::uint8_t(surface);
    }
};

// Translucency and/or caps: walk hits and cut faces in depth order.
void compositeRow(const Context& c, const CutView::Row& row, int y, std::uint8_t* rgb, float* z)
{
    const CutSet& cuts = c.view.cuts();
    const std::uint32_t* off = c.offsets + std::size_t(y) * std::size_t(c.width);
    const bool caps = c.style.caps, translucent = c.style.translucency;
    for (int x = 0; x < c.width; ++x) {
        const RayCut rc = row.at(x);
        const std::uint32_t b = off[x], e = off[x + 1];
        FrontToBack acc;
        float shownDepth = kInf;
        auto add = [&](Rgb8 colour, int surface, float t) {
            acc.add(colour, translucent ? c.opacity[std::size_t(surface)] : 1.0f);
            if (shownDepth == kInf) shownDepth = t;
        };

        std::array<Face, CutSet::kMaxGroups + CutSet::kMaxIntervals> faces;
        int faceCount = 0, next = 0;
        InsideStack inside;
        if (caps) {
            for (int g = 0; g < rc.groupCount(); ++g) {
                const float n = rc.near(g);
                if (n > 0.0f && n < kInf && n <= rc.far(g))
                    faces[std::size_t(faceCount++)] = {n, std::uint8_t(1u << g), &cuts.keepPlanes(g)};
            }
            for (int i = 0; i < rc.removedCount(); ++i) {
                const RayCut::Removed& r = rc.removed(i);
                if (r.t0 < r.t1 && r.t1 > 0.0f && r.t1 < kInf)
                    faces[std::size_t(faceCount++)] = {r.t1, r.groups,
                                                       &cuts.intervals()[std::size_t(i)].planes};
            }
            std::sort(faces.begin(), faces.begin() + faceCount,
                      [](const Face& a, const Face& f) { return a.t < f.t; });
            // Solids the eye is in: a surface whose first crossing is an Exit.
            std::uint64_t seen = 0;
            for (std::uint32_t h = b; h < e; ++h) {
                const Crossing k = crossingOf(c.surfaceKind[h]);
                const int s = surfaceOf(c.surfaceKind[h]);
                if (k == Crossing::Touch || ((seen >> s) & 1u)) continue;
                seen |= std::uint64_t(1) << s;
                if (k == Crossing::Exit) inside.push(s);
            }
        }

        auto drawCap = [&](const Face& f) {
            for (int j = inside.n - 1; j >= 0; --j) {
                const int s = inside.s[std::size_t(j)];
                if (!((f.groups >> rc.groupOf(s)) & 1u) || !rc.visible(f.t, s)) continue;
                // The face's plane: the one that crosses this ray exactly there.
                glm::dvec3 n = cuts.planes()[std::size_t(f.planes->front())].normal;
                for (int k : *f.planes) {
                    const CutView::Crossing cr = c.view.crossing(k, x, y);
                    if (cr.facing && cr.t == f.t) {
                        n = cuts.planes()[std::size_t(k)].normal;
                        break;
                    }
                }
                const Ray r = c.pixelRay(x, y);
                const glm::dvec3 p = r.at(double(f.t));
                const Rgb8 base =
                    c.style.capColour ? toRgb8(c.style.capColour(p, s)) : c.colour[std::size_t(s)];
                const float i = c.style.lighting->intensity(glm::vec3(p), glm::vec3(-n), glm::vec3(-r.dir));
                add(shadePixel(base, quantizeIntensity(i)), s, f.t);
                return;
            }
        };

        for (std::uint32_t h = b; h < e && !acc.opaque(); ++h) {
            const float t = c.depth[h];
            while (next < faceCount && faces[std::size_t(next)].t <= t && !acc.opaque())
                drawCap(faces[std::size_t(next++)]);
            if (acc.opaque()) break;
            if (next >= faceCount && t > rc.end()) break;
            const int s = c.surface(h);
            if (rc.visible(t, s)) add(c.hitColour(h, x, y), s, t);
            if (caps) {
                const Crossing k = crossingOf(c.surfaceKind[h]);
                if (k == Crossing::Enter)
                    inside.push(s);
                else if (k == Crossing::Exit)
                    inside.remove(s);
            }
        }
        while (next < faceCount && !acc.opaque()) drawCap(faces[std::size_t(next++)]);
        c.write(rgb, z, x, acc.over(c.style.background), shownDepth);
    }
}

}  // namespace

void extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style, CutImage& out)
{
    if (buffer.width() != view.width() || buffer.height() != view.height())
        throw Error("extract: buffer is " + std::to_string(buffer.width()) + "x" +
                    std::to_string(buffer.height()) + " but the view " + std::to_string(view.width()) + "x" +
                    std::to_string(view.height()));
    const HitLayout layout = buffer.layout();
    if (style.caps && !layout.has(Channel::SurfaceKind))
        throw Error("extract: caps need hit crossings (the buffer's surfaceKind channel)");
    if (style.caps && !style.lighting) throw Error("extract: caps need lighting to shade the cut face");
    if (style.relight && !layout.has(Channel::Normal))
        throw Error("extract: relighting needs the buffer's normal channel");
    if (style.relight && !style.lighting) throw Error("extract: relighting needs lighting");
    if (!style.relight && !layout.has(Channel::Intensity) && buffer.hitCount() > 0)
        throw Error("extract: the buffer has no intensity channel (cast with shading, or relight)");
    if (style.texture && !layout.has(Channel::Texture))
        throw Error("extract: texture colours need the buffer's texture channel");

    Context c{view,
              style,
              buffer.offsets().data(),
              buffer.depth().data(),
              buffer.intensity().data(),
              buffer.normal().data(),
              layout.has(Channel::SurfaceKind) ? buffer.surfaceKind().data() : nullptr,
              layout.has(Channel::Texture) ? buffer.texture().data() : nullptr,
              {},
              {},
              view.width()};
    for (std::size_t s = 0; s < 64; ++s) {
        const SurfaceLook look = s < style.surfaces.size() ? style.surfaces[s] : SurfaceLook{};
        c.colour[s] = toRgb8(look.colour);
        c.opacity[s] = std::clamp(look.opacity, 0.0f, 1.0f);
    }

    const int w = view.width(), h = view.height();
    if (out.colour.width != w || out.colour.height != h) out.colour = Rgb8Image(w, h);
    if (style.depth) {
        if (out.depth.width != w || out.depth.height != h || out.depth.channels != 1)
            out.depth = FloatImage::depth(w, h);
    } else {
        out.depth = FloatImage();
    }

    const CutSet& cuts = view.cuts();
    const bool composite = style.caps || style.translucency;
    const bool simple = !composite && cuts.groupCount() == 1 && !cuts.hasCarve();
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        CutView::Row row;
        for (int y = rows.begin(); y < rows.end(); ++y) {
            view.evaluateRow(y, row);
            std::uint8_t* rgb = out.colour.pixel(0, y);
            float* z = style.depth ? &out.depth.at(0, y) : nullptr;
            if (simple && c.plainColour())
                firstHitRow<true>(c, row, y, rgb, z);
            else if (simple)
                firstHitRow<false>(c, row, y, rgb, z);
            else if (!composite)
                firstVisibleRow(c, row, y, rgb, z);
            else
                compositeRow(c, row, y, rgb, z);
        }
    });
}

CutImage extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style)
{
    CutImage out;
    extract(buffer, view, style, out);
    return out;
}

}  // namespace isocut
