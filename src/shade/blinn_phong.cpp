#include "shade/blinn_phong.h"

#include "util/error.h"

#include <cmath>
#include <string>

namespace isocut {

namespace {

bool finite(glm::vec3 v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void requireNonNegative(float value, const std::string& what)
{
    if (!std::isfinite(value) || value < 0.0f)
        throw Error(what + " must be a finite number >= 0, got " + std::to_string(value));
}

}  // namespace

void validate(const Lighting& lighting, const Material& material)
{
    requireNonNegative(lighting.ambient, "ambient");
    requireNonNegative(material.ambient, "material ambient");
    requireNonNegative(material.diffuse, "material diffuse");
    requireNonNegative(material.specular, "material specular");
    requireNonNegative(material.shininess, "material shininess");
    for (std::size_t i = 0; i < lighting.lights.size(); ++i) {
        const Light& light = lighting.lights[i];
        const std::string name = "light " + std::to_string(i);
        requireNonNegative(light.intensity, name + " intensity");
        requireNonNegative(light.colour.r, name + " colour red");
        requireNonNegative(light.colour.g, name + " colour green");
        requireNonNegative(light.colour.b, name + " colour blue");
        if (light.type == Light::Type::Point) {
            if (!finite(light.position)) throw Error(name + ": position is not finite");
        } else if (light.direction) {
            if (!finite(*light.direction)) throw Error(name + ": direction is not finite");
            const glm::dvec3 d(*light.direction);
            if (glm::dot(d, d) <= 0.0) throw Error(name + ": direction is zero");
        }
    }
}

BlinnPhong::BlinnPhong(const Lighting& lighting, const Material& material)
{
    validate(lighting, material);
    ambient_ = lighting.ambient * material.ambient;
    shininess_ = material.shininess;
    wholeShininess_ = shininess_ <= 256.0f && shininess_ == std::floor(shininess_) ? int(shininess_) : -1;
    twoSided_ = material.twoSided;
    lights_.reserve(lighting.lights.size());
    for (const Light& light : lighting.lights) {
        const float weight = light.intensity * luminance(light.colour);
        Prepared p{Kind::Headlight, glm::vec3(0.0f), weight * material.diffuse, weight * material.specular};
        if (light.type == Light::Type::Point) {
            p.kind = Kind::Point;
            p.vector = light.position;
        } else if (light.direction) {
            p.kind = Kind::Directional;
            // In double: a float dot product under- or overflows for extreme lengths.
            p.vector = glm::vec3(glm::normalize(glm::dvec3(*light.direction)));
        }
        // A light that cannot add anything costs nothing per hit.
        if (p.diffuse > 0.0f || p.specular > 0.0f) {
            lights_.push_back(p);
            needsPosition_ = needsPosition_ || p.kind == Kind::Point;
        }
    }
}

}  // namespace isocut
