// Blinn–Phong shading to one scalar intensity in [0, 1]: the paper's
// "intensity" I(i,j) that the intersection buffer stores per hit (its Fig. 5),
// here in one byte.
//
//   I = clamp(ambient + Σ_l w_l (kd max(0, n·l) + ks max(0, n·h)^shininess), 0, 1)
//
// with ambient = Lighting::ambient × Material::ambient, w_l = intensity ×
// luminance(colour), l the unit vector from the point towards light l (v for a
// headlight, normalize(position − p) for a point light), h = normalize(l + v).
// Colour enters only afterwards: a pixel is surfaceColour × I (shade/pixel.h).
// The specular term is not gated by n·l, exactly as the formula reads.
// When Material::twoSided and n·v < 0 the normal is flipped to face the viewer.
//
// Degenerate inputs give a defined intensity, never NaN: a zero normal lights
// with ambient only; a point light at the shaded point, or with l = −v (h
// undefined), contributes nothing to the term it makes undefined.
//
// BlinnPhong is built once per image (it validates and folds per-light
// constants); intensity() then allocates nothing and makes no virtual calls, so
// it can run per hit in every thread (copy or share it; it is immutable).
#pragma once

#include "shade/light.h"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <vector>

namespace isocut {

class BlinnPhong {
  public:
    // Validates (shade/light.h) and precomputes; throws isocut::Error.
    BlinnPhong(const Lighting& lighting, const Material& material);

    // p: world position, n: unit world normal, v: unit direction from p to the eye.
    float intensity(glm::vec3 p, glm::vec3 n, glm::vec3 v) const
    {
        if (twoSided_ && glm::dot(n, v) < 0.0f) n = -n;
        float sum = ambient_;
        for (const Prepared& light : lights_) {
            glm::vec3 l;
            if (light.kind == Kind::Point) {
                const glm::vec3 d = light.vector - p;
                const float len2 = glm::dot(d, d);
                if (!(len2 > kTinyLength2)) continue;
                l = d / std::sqrt(len2);
            } else {
                l = light.kind == Kind::Headlight ? v : light.vector;
            }
            const float nl = glm::dot(n, l);
            if (nl > 0.0f) sum += light.diffuse * nl;
            const glm::vec3 hv = l + v;
            const float hlen2 = glm::dot(hv, hv);
            const float nh = glm::dot(n, hv);
            // n·h > 0 also rejects NaN; |l + v| ≈ 0 leaves h undefined.
            if (nh > 0.0f && hlen2 > kTinyLength2 && light.specular > 0.0f)
                sum += light.specular * specularPower(nh / std::sqrt(hlen2));
        }
        if (!(sum > 0.0f)) return 0.0f;
        return sum < 1.0f ? sum : 1.0f;
    }

    float ambient() const { return ambient_; }
    // Whether intensity() reads p at all (a point light): callers may pass
    // anything for p when it does not, and skip computing it.
    bool needsPosition() const { return needsPosition_; }

    // x^shininess for x in (0, 1]. Whole exponents up to 256 (what scenes
    // use) by repeated squaring: a handful of multiplies instead of powf's
    // log and exp, with a relative error of about shininess ulps (< 3e-5 at
    // 256, far below an intensity byte's 1/510); others through std::pow.
    float specularPower(float x) const
    {
        if (wholeShininess_ < 0) return std::pow(x, shininess_);
        float result = 1.0f;
        for (int e = wholeShininess_; e; e >>= 1) {
            if (e & 1) result *= x;
            x *= x;
        }
        return result;
    }

  private:
    enum class Kind { Directional, Headlight, Point };
    struct Prepared {
        Kind kind;
        glm::vec3 vector;  // directional: unit direction towards the light; point: its position
        float diffuse;     // w_l kd
        float specular;    // w_l ks
    };
    static constexpr float kTinyLength2 = 1e-30f;

    std::vector<Prepared> lights_;
    float ambient_;
    float shininess_;
    int wholeShininess_;  // shininess_ when a whole number <= 256, else -1
    bool twoSided_;
    bool needsPosition_ = false;
};

}  // namespace isocut
