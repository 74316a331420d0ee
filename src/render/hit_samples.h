// From a renderer's SurfaceHit to the HitSample a pixel's list holds: depth,
// and only the channels the layout has (intensity, octahedral normal, surface
// and crossing, texture coordinate). The one conversion both the direct cast
// and the intersection buffer use, so both hand CutShader the same numbers.
// Internal to render/ (.cpp files only).
#pragma once

#include "cut/extract.h"
#include "hitbuffer/hit_layout.h"
#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/hit_normal.h"
#include "render/render_volume.h"
#include "shade/blinn_phong.h"
#include "shade/oct_normal.h"
#include "shade/pixel.h"

#include <glm/geometric.hpp>

#include <memory>

namespace isocut {

// The buffer layout a set of options needs.
HitLayout layoutFor(const CastOptions& o, std::size_t surfaceCount);

// Shading state shared by every pixel of one image or buffer: the prepared
// lights and the extraction style built from the options.
struct ShadingSetup {
    // caps: where density-coloured caps read the density and its range
    // (cast_buffer.h); null: from the volume.
    ShadingSetup(const RenderVolume& volume, const CastOptions& o, const CapDensity* caps = nullptr);
    BlinnPhong phong;
    ExtractStyle style;
    HitLayout layout;
};

class SampleMaker {
  public:
    // samples: the calling thread's reader of volume's density (its tracer's).
    SampleMaker(const RenderVolume& volume, const CastOptions& o, const ShadingSetup& setup,
                SampleReader& samples)
        : volume_(volume), o_(o), phong_(setup.phong), layout_(setup.layout), samples_(samples)
    {
    }

    HitSample make(const SurfaceHit& h, const glm::dvec3& worldDir)
    {
        HitSample s = bare(h);
        const bool wantNormal =
            layout_.has(Channel::Normal) || (layout_.has(Channel::Intensity) && o_.shading);
        // The world point only where it is read: a point light, a texture.
        glm::dvec3 pos{0.0};
        if ((wantNormal && phong_.needsPosition()) || o_.texture) pos = worldPoint(h);
        if (wantNormal) {
            const glm::vec3 n = worldNormal(h, worldDir);
            ++normals;
            if (layout_.has(Channel::Normal)) s.normal = encodeOctNormal(n);
            if (layout_.has(Channel::Intensity))
                s.intensity = quantizeIntensity(phong_.intensity(glm::vec3(pos), n, glm::vec3(-worldDir)));
        } else {
            s.intensity = 255;
        }
        if (o_.texture && layout_.has(Channel::Texture)) {
            const glm::dvec3 q(o_.texture->worldToIndex * glm::dvec4(pos, 1.0));
            const float v = o_.texture->samples->trilinear(q.x, q.y, q.z);
            s.texture = quantizeUnit16(ValueRange{o_.texture->lo, o_.texture->hi}.toUnit(v));
            ++textureLookups;
        }
        return s;
    }

    // A hit that is never shown (cut away), only counted as a crossing: its
    // depth, surface and crossing, and none of the effects' work.
    static HitSample bare(const SurfaceHit& h)
    {
        HitSample s;
        s.depth = float(h.t);
        s.surface = h.surface;
        s.crossing = h.kind == HitKind::Exit ? Crossing::Exit : Crossing::Enter;
        return s;
    }

    std::uint64_t normals = 0, textureLookups = 0;

  private:
    glm::dvec3 worldPoint(const SurfaceHit& hit) const
    {
        const openvdb::math::Vec3d p = hit.indexPoint();
        return glm::dvec3(volume_.indexToWorld() * glm::dvec4(p.x(), p.y(), p.z(), 1.0));
    }
    // The outward unit world normal (the gradient points inward, to higher values).
    glm::vec3 worldNormal(const SurfaceHit& hit, const glm::dvec3& worldDir)
    {
        const openvdb::math::Vec3d g = indexGradient(samples_, o_.normals, hit);
        const glm::dvec3 gw = volume_.gradientToWorld() * glm::dvec3(g.x(), g.y(), g.z());
        const double len = glm::length(gw);
        if (!(len > 1e-300) || !std::isfinite(len)) return glm::vec3(-worldDir);
        return glm::vec3(-gw / len);
    }

    const RenderVolume& volume_;
    const CastOptions& o_;
    const BlinnPhong& phong_;
    HitLayout layout_;
    SampleReader& samples_;
};

}  // namespace isocut
