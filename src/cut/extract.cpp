#include "cut/extract.h"

#include "cut/composite.h"
#include "cut/first_kept_row.h"
#include "shade/oct_normal.h"
#include "shade/pixel.h"
#include "shade/shade_table.h"
#include "util/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>

namespace isocut {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One pixel's hits in the buffer.
struct BufferHits {
    const HitBuffer& buffer;
    HitOffset begin;
    std::uint32_t count;

    int size() const { return int(count); }
    float depth(int i) const { return buffer.depth()[begin + HitOffset(i)]; }
    int surface(int i) const
    {
        return buffer.surfaceKind().empty() ? 0 : surfaceOf(buffer.surfaceKind()[begin + HitOffset(i)]);
    }
    Crossing crossing(int i) const
    {
        return buffer.surfaceKind().empty() ? Crossing::Enter
                                            : crossingOf(buffer.surfaceKind()[begin + HitOffset(i)]);
    }
    std::uint8_t intensity(int i) const { return buffer.intensity()[begin + HitOffset(i)]; }
    std::uint32_t normal(int i) const { return buffer.normal()[begin + HitOffset(i)]; }
    std::uint16_t texture(int i) const { return buffer.texture()[begin + HitOffset(i)]; }
};

// A renderer's hits, read as a buffer of that layout would return them.
struct SampleHits {
    std::span<const HitSample> hits;
    bool surfaceKind;

    int size() const { return int(hits.size()); }
    float depth(int i) const { return hits[std::size_t(i)].depth; }
    int surface(int i) const
    {
        return surfaceKind ? surfaceOf(packSurfaceKind(hits[std::size_t(i)].surface, Crossing::Enter)) : 0;
    }
    Crossing crossing(int i) const { return surfaceKind ? hits[std::size_t(i)].crossing : Crossing::Enter; }
    std::uint8_t intensity(int i) const { return hits[std::size_t(i)].intensity; }
    std::uint32_t normal(int i) const { return hits[std::size_t(i)].normal; }
    std::uint16_t texture(int i) const { return hits[std::size_t(i)].texture; }
};

// A cut face that may carry a cap: its depth, the groups it bounds and the
// planes that may have made it.
struct Face {
    float t;
    std::uint8_t groups;
    const std::vector<int>* planes;
};

// Surfaces whose solid the ray is in, most recently entered last.
struct InsideStack {
    std::array<std::uint8_t, kMaxSurfaces> s;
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
    // Follows a hit: an Enter pushes its surface, an Exit removes it.
    void cross(Crossing k, int surface)
    {
        if (k == Crossing::Enter)
            push(surface);
        else if (k == Crossing::Exit)
            remove(surface);
    }
    // Starts a ray: the solids the eye is in, those whose first crossing
    // (Touches aside) is an Exit.
    template <class Hits> void aroundEye(const Hits& hits)
    {
        std::uint64_t seen = 0;
        for (int i = 0; i < hits.size(); ++i) {
            const Crossing k = hits.crossing(i);
            const int surface = hits.surface(i);
            if (k == Crossing::Touch || ((seen >> surface) & 1u)) continue;
            seen |= std::uint64_t(1) << surface;
            if (k == Crossing::Exit) push(surface);
        }
    }
};

// Ask early for the hits of a pixel further on: in the general path each
// pixel's work is long and branchy enough to hide nothing on its own.
void prefetchHits(const HitBuffer& b, HitOffset h)
{
    __builtin_prefetch(b.depth().data() + h);
    if (!b.intensity().empty()) __builtin_prefetch(b.intensity().data() + h);
    if (!b.surfaceKind().empty()) __builtin_prefetch(b.surfaceKind().data() + h);
}

// Load a byte of every cache line of [p, p + bytes) and use none: before the
// first-kept kernel's gathers, the row's depths. Its gathers, each waiting on
// its slowest lane, took a cold buffer's misses nearly one by one (1.13-1.23x
// the scalar loop's time from a cold buffer); these loads, independent of
// each other, overlap them. Prefetch instructions a row ahead measured no
// faster (hints a core may drop), and touching the intensities and kinds too
// made the warm extraction 1.2x slower.
void touchLines(const void* p, std::size_t bytes)
{
    const auto* c = static_cast<const unsigned char*>(p);
    unsigned sink = 0;
    for (std::size_t i = 0; i < bytes; i += 64) sink += c[i];
    asm volatile("" ::"r"(sink));
}

void write(std::uint8_t* rgb, float* z, int x, Rgb8 c, float t)
{
    rgb[3 * x] = c.r;
    rgb[3 * x + 1] = c.g;
    rgb[3 * x + 2] = c.b;
    if (z) z[x] = t;
}

}  // namespace

CutShader::CutShader(const CutView& view, const ExtractStyle& style, HitLayout layout)
    : view_(view), style_(style), layout_(layout), plain_(!style.relight && !style.texture),
      composite_(style.caps || style.translucency)
{
    if (style.caps && !layout.has(Channel::SurfaceKind))
        throw Error("extract: caps need hit crossings (the buffer's surfaceKind channel)");
    if (style.caps && !style.lighting) throw Error("extract: caps need lighting to shade the cut face");
    if (style.relight && !layout.has(Channel::Normal))
        throw Error("extract: relighting needs the buffer's normal channel");
    if (style.relight && !style.lighting) throw Error("extract: relighting needs lighting");
    if (!style.relight && !layout.has(Channel::Intensity))
        throw Error("extract: the buffer has no intensity channel (cast with shading, or relight)");
    if (style.texture && !layout.has(Channel::Texture))
        throw Error("extract: texture colours need the buffer's texture channel");
    for (std::size_t s = 0; s < std::size_t(kMaxSurfaces); ++s) {
        const SurfaceLook look = s < style.surfaces.size() ? style.surfaces[s] : SurfaceLook{};
        colour_[s] = toRgb8(look.colour);
        opacity_[s] = std::clamp(look.opacity, 0.0f, 1.0f);
    }
}

template <class Hits> inline Rgb8 CutShader::colourOf(const Hits& hits, int i, int x, int y) const
{
    if (plain_) return shadePixel(colour_[std::size_t(hits.surface(i))], hits.intensity(i));
    return effectColourOf(hits, i, x, y);
}

template <class Hits> Rgb8 CutShader::effectColourOf(const Hits& hits, int i, int x, int y) const
{
    const int s = hits.surface(i);
    const Rgb8 base = style_.texture ? toRgb8(colourMap(*style_.texture, dequantizeUnit16(hits.texture(i))))
                                     : colour_[std::size_t(s)];
    if (!style_.relight) return shadePixel(base, hits.intensity(i));
    // Shaded along the ray the renderer casts, at the stored depth.
    const Ray r = view_.rays().pixelRay(x, y);
    const glm::dvec3 p = r.at(double(hits.depth(i)));
    const float q =
        style_.lighting->intensity(glm::vec3(p), decodeOctNormal(hits.normal(i)), glm::vec3(-r.dir));
    return shadePixel(base, quantizeIntensity(q));
}

Rgb8 CutShader::capColour(const std::vector<int>& planes, float t, int surface, float rayLength, int x,
                          int y) const
{
    // The face's plane: the one that crosses this ray exactly there.
    const CutSet& cuts = view_.cuts();
    glm::dvec3 n = cuts.planes()[std::size_t(planes.front())].normal;
    if (planes.size() > 1)
        for (int k : planes) {
            const CutView::Crossing cr = view_.crossing(k, x, y, rayLength);
            if (cr.facing && cr.t == t) {
                n = cuts.planes()[std::size_t(k)].normal;
                break;
            }
        }
    const Ray r = view_.pixelRay(x, y, rayLength);
    const glm::dvec3 p = r.at(double(t));
    const Rgb8 base = style_.capColour ? toRgb8(style_.capColour(p, surface)) : colour_[std::size_t(surface)];
    // The face looks back along the ray: -N, as D·N > 0 for a face the ray enters.
    const float q = style_.lighting->intensity(glm::vec3(p), glm::vec3(-n), glm::vec3(-r.dir));
    return shadePixel(base, quantizeIntensity(q));
}

// The first kept hit, or the background: a pixel without caps or
// translucency, and one with opaque caps whose ray meets no cut face.
template <class Hits>
[[gnu::always_inline]] inline CutShader::Pixel CutShader::firstKept(const Hits& hits, const RayCut& rc, int x,
                                                                    int y) const
{
    const float end = rc.end();
    for (int i = 0; i < hits.size(); ++i) {
        const float t = hits.depth(i);
        if (t > end) break;
        if (rc.visible(t, hits.surface(i))) return {colourOf(hits, i, x, y), t};
    }
    return {style_.background, kInf};
}

// Inlined into extract()'s pixel loop, whose RayCut then stays in registers:
// called, translucent extraction of CThead measured 1.6x slower at the same
// instruction count.
template <class Hits>
[[gnu::always_inline]] inline CutShader::Pixel CutShader::shadeHits(const Hits& hits, const RayCut& rc, int x,
                                                                    int y) const
{
    if (!composite_) return firstKept(hits, rc, x, y);
    return style_.translucency ? compositeHits<true>(hits, rc, x, y) : compositeHits<false>(hits, rc, x, y);
}

// The cut faces of a ray that a cap can be drawn on: the near face of a
// group's kept span, fn(t, 1 << g, -1 - g), and the far face of removed
// interval i, fn(t, its groups, i).
template <class Fn> [[gnu::always_inline]] inline void forEachCapFace(const RayCut& rc, Fn&& fn)
{
    for (int g = 0; g < rc.groupCount(); ++g) {
        const float n = rc.near(g);
        if (n > 0.0f && n < kInf && n <= rc.far(g)) fn(n, std::uint8_t(1u << g), -1 - g);
    }
    for (int i = 0; i < rc.removedCount(); ++i) {
        const RayCut::Removed& r = rc.removed(i);
        if (r.t0 < r.t1 && r.t1 > 0.0f && r.t1 < kInf) fn(r.t1, r.groups, i);
    }
}

CutShader::Trace CutShader::traceFor(const RayCut& rc) const
{
    if (!composite_) return Trace::FirstKept;
    if (style_.translucency) return Trace::All;
    bool face = false;
    forEachCapFace(rc, [&](float, std::uint8_t, int) { face = true; });
    return face ? Trace::UntilCrossed : Trace::FirstKept;
}

// Translucency and/or caps: hits and cut faces in depth order.
template <bool kTranslucent, class Hits>
[[gnu::always_inline]] inline CutShader::Pixel CutShader::compositeHits(const Hits& hits, const RayCut& rc,
                                                                        int x, int y) const
{
    const int count = hits.size();
    const CutSet& cuts = view_.cuts();
    const bool caps = style_.caps;
    // Opaque surfaces (caps alone): the first colour added is the pixel,
    // exactly what compositing it at opacity 1 over the background gives.
    FrontToBack acc;
    Rgb8 first = style_.background;
    bool done = false;
    float shownDepth = kInf;
    auto add = [&](Rgb8 colour, int surface, float t) {
        if constexpr (kTranslucent) {
            acc.add(colour, opacity_[std::size_t(surface)]);
        } else {
            first = colour;
            done = true;
        }
        if (shownDepth == kInf) shownDepth = t;
    };
    auto opaque = [&] {
        if constexpr (kTranslucent) return acc.opaque();
        return done;
    };
    auto result = [&] {
        if constexpr (kTranslucent) return Pixel{acc.over(style_.background), shownDepth};
        return Pixel{first, shownDepth};
    };

    std::array<Face, CutSet::kMaxGroups + CutSet::kMaxIntervals> faces;
    int faceCount = 0, next = 0;
    InsideStack inside;
    if (caps) {
        forEachCapFace(rc, [&](float t, std::uint8_t groups, int which) {
            faces[std::size_t(faceCount++)] = {t, groups,
                                               which < 0 ? &cuts.keepPlanes(-1 - which)
                                                         : &cuts.intervals()[std::size_t(which)].planes};
        });
        std::sort(faces.begin(), faces.begin() + faceCount,
                  [](const Face& a, const Face& b) { return a.t < b.t; });
    }
    // Without a cut face on this ray no cap can be drawn, so which solids the
    // ray is in does not matter (most pixels of a cut view).
    const bool tracksInside = faceCount > 0;
    if (!tracksInside && !kTranslucent) return firstKept(hits, rc, x, y);
    if (tracksInside) inside.aroundEye(hits);

    auto drawCap = [&](const Face& f) {
        for (int j = inside.n - 1; j >= 0; --j) {
            const int s = inside.s[std::size_t(j)];
            if (!((f.groups >> rc.groupOf(s)) & 1u) || !rc.visible(f.t, s)) continue;
            add(capColour(*f.planes, f.t, s, rc.length(), x, y), s, f.t);
            return;
        }
    };

    for (int i = 0; i < count && !opaque(); ++i) {
        const float t = hits.depth(i);
        while (next < faceCount && faces[std::size_t(next)].t <= t && !opaque())
            drawCap(faces[std::size_t(next++)]);
        if (opaque()) break;
        if (next >= faceCount && t > rc.end()) break;
        const int s = hits.surface(i);
        if (rc.visible(t, s)) add(colourOf(hits, i, x, y), s, t);
        if (tracksInside) inside.cross(hits.crossing(i), s);
    }
    while (next < faceCount && !opaque()) drawCap(faces[std::size_t(next++)]);
    return result();
}

CutShader::Pixel CutShader::shade(std::span<const HitSample> hits, const RayCut& cut, int x, int y) const
{
    return shadeHits(SampleHits{hits, layout_.has(Channel::SurfaceKind)}, cut, x, y);
}

// shadeHits for caps on one surface group with keep planes only and opaque
// surfaces (a plane dragged through the volume), on the row arrays: with one
// group every solid counts at the near face and no hit before it is
// visible, so a pixel shows the cap of the solid entered last if the crossings
// before the face leave the ray inside one, and otherwise its first kept hit.
void CutShader::capsRow(const HitBuffer& buf, const CutView::Row& row, int y, int viewY, std::uint8_t* rgb,
                        float* z, const ShadeTable& shade) const
{
    const int width = buf.width();
    // Hits indexed from the row's first (hit_buffer.h: offsets are mod 2^32).
    const std::uint32_t* off = buf.offsets().data() + std::size_t(y) * std::size_t(width);
    const std::uint32_t o0 = off[0];
    const HitOffset base = buf.rowStart(y);
    const float* depth = buf.depth().data() + base;
    const std::uint8_t* kind = buf.surfaceKind().data() + base;
    const std::uint8_t* intensity = buf.intensity().data() + base;
    const float* nearT = row.near(0);
    const float* farT = row.far(0);
    const float* length = row.length();
    const std::vector<int>& planes = view_.cuts().keepPlanes(0);
    for (int x = 0; x < width; ++x) {
        const float n = nearT[x], f = farT[x];
        std::uint32_t h = off[x] - o0;
        const std::uint32_t e = off[x + 1] - o0;
        if (n > 0.0f && n < kInf && n <= f) {
            InsideStack inside;
            inside.aroundEye(BufferHits{buf, base + h, e - h});
            for (; h < e && depth[h] < n; ++h) inside.cross(crossingOf(kind[h]), surfaceOf(kind[h]));
            if (inside.n > 0) {
                write(rgb, z, x,
                      capColour(planes, n, inside.s[std::size_t(inside.n - 1)], length[x], x, viewY), n);
                continue;
            }
        }
        while (h < e && depth[h] < n) ++h;
        if (h < e && depth[h] <= f)
            write(rgb, z, x, shade(surfaceOf(kind[h]), intensity[h]), depth[h]);
        else
            write(rgb, z, x, style_.background, kInf);
    }
}

namespace {

// shown[x]: pixel x's hit from base, or cutrow::kNoHit. Inlined into
// plainRowT: as a call of its own (GCC's choice once plainRow became a
// template) the uncut 1024² extraction measured 11% slower. (Gathers of the
// intensities, the table's colours and the depths, 16 pixels at a time, were
// measured slower still: 0.95 against the vector first pass alone's 0.72 of
// the old extraction, on AVX-512.)
[[gnu::always_inline]] inline void shadeRow(const HitBuffer& buf, HitOffset base, const std::uint32_t* shown,
                                            int width, std::uint8_t* rgb, float* z, Rgb8 background,
                                            const ShadeTable& shade)
{
    const float* depth = buf.depth().data() + base;
    const std::uint8_t* intensity = buf.intensity().data() + base;
    const std::uint8_t* surfaceKind = buf.surfaceKind().empty() ? nullptr : buf.surfaceKind().data() + base;
    for (int x = 0; x < width; ++x) {
        const std::uint32_t h = shown[x];
        if (h == cutrow::kNoHit) {
            write(rgb, z, x, background, kInf);
        } else {
            const int s = surfaceKind ? surfaceOf(surfaceKind[h]) : 0;
            write(rgb, z, x, shade(s, intensity[h]), depth[h]);
        }
    }
}

// The paper's case and the classic cut-away: a cut that applies to all
// surfaces alike (one surface group), plain colours (surface colour x stored
// intensity), and any number of carved intervals. Decides exactly as
// CutShader::shadeHits does (near <= t <= far and outside every removed
// interval is visible() for one group), on the row arrays directly, in two
// passes per row: first each pixel's shown hit (cut/first_kept_row.h's vector
// compares over its depths), then its colour (lookups). Split, each loop keeps
// its values in registers. A row's hits are consecutive in memory: the shade
// pass's lookups the hardware prefetcher follows; the gathers of the first it
// does not, so the row's depths are touched first (touchLines). Hit indices
// are from the row's first hit: depth points at it and off[x] - o0 is pixel
// x's first (hit_buffer.h). Below 2^32 hits in the buffer the offsets are the
// indices themselves (kWide false: o0 = 0 and depth the array's start), which
// spares the kernel a register.
template <bool kWide>
void plainRowT(const HitBuffer& buf, const CutView::Row& row, int intervals, int y, std::uint8_t* rgb,
               float* z, Rgb8 background, const ShadeTable& shade, std::vector<std::uint32_t>& shown)
{
    const int width = buf.width();
    shown.resize(std::size_t(width));
    const std::uint32_t* off = buf.offsets().data() + std::size_t(y) * std::size_t(width);
    const std::uint32_t o0 = off[0];
    const HitOffset from = kWide ? buf.rowStart(y) : 0;
    const float* depth = buf.depth().data() + from;
    std::array<const float*, CutSet::kMaxIntervals> t0, t1;
    for (int i = 0; i < intervals; ++i) {
        t0[std::size_t(i)] = row.t0(i);
        t1[std::size_t(i)] = row.t1(i);
    }
    const HitOffset first = buf.rowStart(y), count = buf.rowStart(y + 1) - first;
    touchLines(buf.depth().data() + first, count * sizeof(float));
    cutrow::firstKeptRow({off, kWide ? o0 : 0, depth}, row.near(0), row.far(0), intervals, t0.data(),
                         t1.data(), std::size_t(width), shown.data());
    shadeRow(buf, from, shown.data(), width, rgb, z, background, shade);
}

// Not inlined into extract()'s row loop: there, next to the general and the
// caps paths, GCC allocates its registers worse (measured: 10% more
// instructions per pixel).
[[gnu::noinline]] void plainRow(const HitBuffer& buf, const CutView::Row& row, int intervals, int y,
                                std::uint8_t* rgb, float* z, Rgb8 background, const ShadeTable& shade,
                                std::vector<std::uint32_t>& shown)
{
    if (buf.wide())
        plainRowT<true>(buf, row, intervals, y, rgb, z, background, shade, shown);
    else
        plainRowT<false>(buf, row, intervals, y, rgb, z, background, shade, shown);
}

}  // namespace

void extract(const HitBuffer& buffer, const CutView& view, const ExtractStyle& style, CutImage& out)
{
    if (buffer.width() != view.width() || buffer.height() != view.height())
        throw Error("extract: buffer is " + std::to_string(buffer.width()) + "x" +
                    std::to_string(buffer.height()) + " but the view " + std::to_string(view.width()) + "x" +
                    std::to_string(view.height()));
    extractRows(buffer, 0, view, style, out);
}

void extractRows(const HitBuffer& buffer, int firstRow, const CutView& view, const ExtractStyle& style,
                 CutImage& out)
{
    if (buffer.width() != view.width() || firstRow < 0 || firstRow + buffer.height() > view.height())
        throw Error("extract: a band of " + std::to_string(buffer.width()) + "x" +
                    std::to_string(buffer.height()) + " from row " + std::to_string(firstRow) +
                    " does not lie in the view's " + std::to_string(view.width()) + "x" +
                    std::to_string(view.height()));
    HitLayout layout = buffer.layout();
    // An empty buffer needs no intensities.
    if (buffer.hitCount() == 0) layout.channels |= std::uint32_t(Channel::Intensity);
    const CutShader shader(view, style, layout);

    // The band's rows: y in the buffer and the image, firstRow + y in the view.
    const int w = view.width(), h = buffer.height();
    if (out.colour.width != w || out.colour.height != h) out.colour = Rgb8Image(w, h);
    if (style.depth) {
        if (out.depth.width != w || out.depth.height != h || out.depth.channels != 1)
            out.depth = FloatImage::depth(w, h);
    } else {
        out.depth = FloatImage();
    }

    const CutSet& cuts = view.cuts();
    const bool oneGroup = !shader.composite_ && shader.plain_ && cuts.groupCount() == 1;
    const int intervals = int(cuts.intervals().size());
    const bool capsOneGroup = style.caps && !style.translucency && shader.plain_ && cuts.groupCount() == 1 &&
                              intervals == 0 && !cuts.empty();
    std::optional<ShadeTable> shade;  // the plain rows' colours
    if (oneGroup || capsOneGroup)
        shade.emplace(
            std::span<const Rgb8>(shader.colour_.data(),
                                  std::min<std::size_t>(style.surfaces.size(), shader.colour_.size())),
            toRgb8(SurfaceLook{}.colour));
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        // Per thread, kept from task to task and frame to frame: tasks are a
        // row or two, and allocating and zeroing these per task cost 10% of a
        // plain extraction. A task runs no nested parallel work, so nothing
        // else on this thread uses them meanwhile.
        thread_local CutView::Row row;
        thread_local std::vector<std::uint32_t> shown;
        for (int y = rows.begin(); y < rows.end(); ++y) {
            const int viewY = firstRow + y;
            view.evaluateRow(viewY, row);
            std::uint8_t* rgb = out.colour.pixel(0, y);
            float* z = style.depth ? &out.depth.at(0, y) : nullptr;
            if (oneGroup) {
                plainRow(buffer, row, intervals, y, rgb, z, style.background, *shade, shown);
                continue;
            }
            if (capsOneGroup) {
                shader.capsRow(buffer, row, y, viewY, rgb, z, *shade);
                continue;
            }
            const std::uint32_t* off = buffer.offsets().data() + std::size_t(y) * std::size_t(w);
            const std::uint32_t o0 = off[0];
            const HitOffset base = buffer.rowStart(y);
            for (int x = 0; x < w; ++x) {
                if (x + 32 < w) prefetchHits(buffer, base + std::uint32_t(off[x + 32] - o0));
                const BufferHits hits{buffer, base + std::uint32_t(off[x] - o0), off[x + 1] - off[x]};
                const CutShader::Pixel p = shader.shadeHits(hits, row.at(x), x, viewY);
                write(rgb, z, x, p.colour, p.depth);
            }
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
