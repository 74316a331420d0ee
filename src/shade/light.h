// The runtime lighting description the shader is prepared from: lights, the
// surface material and the scene's ambient term, all in world space. The
// renderer builds these from the scene file's LightSpec / MaterialSpec
// (scene/scene.h); note the conventions differ on purpose:
//
//  - Light::direction points TOWARDS the light (the l of n·l), whereas
//    LightSpec::direction is the way the light travels; the renderer negates it.
//  - A directional light without a direction is a headlight: it shines along
//    the view direction, i.e. l = v at every point (for a perspective camera v
//    varies over the image, so the headlight follows each ray).
//  - A point light has no distance attenuation: its contribution depends on the
//    direction to it only, so moving it nearer never brightens the surface
//    (scenes are lit for legibility, not physical accuracy). LightSpec's "point
//    light at the eye" is the renderer's to resolve into a position.
#pragma once

#include "shade/rgb.h"

#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace isocut {

struct Light {
    enum class Type { Directional, Point };

    Type type = Type::Directional;
    std::optional<glm::vec3>
        direction;                 // directional: towards the light, any length > 0; nothing = headlight
    glm::vec3 position{0.0f};      // point lights only
    Rgb colour{1.0f, 1.0f, 1.0f};  // folded in as its luminance
    float intensity = 1.0f;

    static Light headlight(float intensity = 1.0f)
    {
        Light l;
        l.intensity = intensity;
        return l;
    }
    static Light directional(glm::vec3 towardsLight, float intensity = 1.0f)
    {
        Light l;
        l.direction = towardsLight;
        l.intensity = intensity;
        return l;
    }
    static Light point(glm::vec3 position, float intensity = 1.0f)
    {
        Light l;
        l.type = Type::Point;
        l.position = position;
        l.intensity = intensity;
        return l;
    }

    bool operator==(const Light&) const = default;
};

// Defaults are MaterialSpec's. ambient scales Lighting::ambient (the scene file
// has only the scene-wide ambient, so 1 leaves it as given).
struct Material {
    float ambient = 1.0f;
    float diffuse = 0.8f;
    float specular = 0.3f;
    float shininess = 32.0f;
    bool twoSided = true;  // back faces are lit as if facing the viewer (cut-open surfaces show their inside)

    bool operator==(const Material&) const = default;
};

struct Lighting {
    std::vector<Light> lights = std::vector<Light>(1);  // the scene default: one white headlight
    float ambient = 0.1f;

    bool operator==(const Lighting&) const = default;
};

// Throws isocut::Error naming the light or field when a value cannot shade:
// non-finite numbers, a zero direction, negative intensity, colour, ambient or
// material coefficients.
void validate(const Lighting& lighting, const Material& material);

}  // namespace isocut
