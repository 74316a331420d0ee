// Blinn–Phong against the formula evaluated independently (double precision,
// written out term by term), plus the edge cases the renderer relies on.
#include "shade/blinn_phong.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace isocut {
namespace {

glm::dvec3 randomUnit(std::mt19937& rng)
{
    std::normal_distribution<double> g;
    for (;;) {
        const glm::dvec3 v(g(rng), g(rng), g(rng));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

// The formula as the brief states it, with nothing shared with the shader.
double referenceIntensity(const Lighting& lighting, const Material& m, glm::dvec3 p, glm::dvec3 n,
                          glm::dvec3 v)
{
    if (m.twoSided && glm::dot(n, v) < 0.0) n = -n;
    double sum = double(lighting.ambient) * m.ambient;
    for (const Light& light : lighting.lights) {
        glm::dvec3 l;
        if (light.type == Light::Type::Point)
            l = glm::normalize(glm::dvec3(light.position) - p);
        else if (light.direction)
            l = glm::normalize(glm::dvec3(*light.direction));
        else
            l = v;
        const glm::dvec3 h = glm::normalize(l + v);
        const double w =
            light.intensity * (0.2126 * light.colour.r + 0.7152 * light.colour.g + 0.0722 * light.colour.b);
        sum += w * (m.diffuse * std::max(0.0, glm::dot(n, l)) +
                    m.specular * std::pow(std::max(0.0, glm::dot(n, h)), double(m.shininess)));
    }
    return std::clamp(sum, 0.0, 1.0);
}

TEST(BlinnPhong, MatchesTheFormulaForRandomLightsAndNormals)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double worst = 0.0;
    int nonTrivial = 0;
    for (int scene = 0; scene < 200; ++scene) {
        Lighting lighting;
        lighting.ambient = 0.2f * u(rng);
        lighting.lights.clear();
        const int count = 1 + scene % 4;
        for (int i = 0; i < count; ++i) {
            Light light;
            const int kind = (scene + i) % 3;
            if (kind == 0) light = Light::headlight();
            if (kind == 1) light = Light::directional(glm::vec3(randomUnit(rng)) * (0.1f + 5.0f * u(rng)));
            if (kind == 2) light = Light::point(glm::vec3(randomUnit(rng)) * 10.0f);
            light.colour = {u(rng), u(rng), u(rng)};
            light.intensity = 0.6f * u(rng);
            lighting.lights.push_back(light);
        }
        Material m;
        m.diffuse = u(rng);
        m.specular = u(rng);
        m.shininess = 1.0f + 60.0f * u(rng);
        m.twoSided = scene % 2 == 0;
        const BlinnPhong shader(lighting, m);
        for (int k = 0; k < 200; ++k) {
            const glm::dvec3 p = randomUnit(rng) * 2.0;
            const glm::dvec3 n = randomUnit(rng);
            const glm::dvec3 v = randomUnit(rng);
            const double expected = referenceIntensity(lighting, m, p, n, v);
            const float got = shader.intensity(glm::vec3(p), glm::vec3(n), glm::vec3(v));
            worst = std::max(worst, std::abs(got - expected));
            if (expected > lighting.ambient + 0.05 && expected < 1.0) ++nonTrivial;
        }
    }
    EXPECT_LT(worst, 2e-5);
    // The comparison must exercise lit, unclamped points, not just ambient.
    EXPECT_GT(nonTrivial, 5000);
}

TEST(BlinnPhong, SpecularPowerIsPowToFarBelowAnIntensityByte)
{
    // Whole exponents go by repeated squaring, others through std::pow.
    for (float shininess : {0.0f, 1.0f, 2.0f, 7.0f, 24.0f, 32.0f, 100.0f, 256.0f, 2.5f, 300.0f}) {
        Material m;
        m.shininess = shininess;
        const BlinnPhong phong(Lighting{}, m);
        for (int i = 1; i <= 1000; ++i) {
            const float x = float(i) / 1000.0f;
            const float want = std::pow(x, shininess);
            const float got = phong.specularPower(x);
            if (shininess == std::floor(shininess) && shininess <= 256.0f)
                // Each squaring doubles the relative error: about shininess ulps.
                EXPECT_LE(std::fabs(got - want), (shininess + 1.0f) * 1.2e-7f * want)
                    << "x=" << x << " shininess=" << shininess;
            else
                EXPECT_EQ(got, want) << "x=" << x << " shininess=" << shininess;
        }
    }
}

TEST(BlinnPhong, TwoSidedFlipsBackFacingNormals)
{
    Lighting lighting;
    lighting.lights = {Light::directional({0.3f, 0.2f, 1.0f})};
    Material two;
    two.twoSided = true;
    Material one = two;
    one.twoSided = false;
    const BlinnPhong twoSided(lighting, two), oneSided(lighting, one);
    const glm::vec3 p(0.0f), v(0.0f, 0.0f, 1.0f);
    const glm::vec3 front = glm::normalize(glm::vec3(0.1f, -0.2f, 1.0f));
    // Back-facing normal: two-sided shades it as its front-facing twin.
    EXPECT_FLOAT_EQ(twoSided.intensity(p, -front, v), twoSided.intensity(p, front, v));
    EXPECT_GT(twoSided.intensity(p, -front, v), 0.5f);
    // One-sided: light and viewer on the far side, only ambient remains.
    EXPECT_FLOAT_EQ(oneSided.intensity(p, -front, v), lighting.ambient);
    EXPECT_FLOAT_EQ(oneSided.intensity(p, front, v), twoSided.intensity(p, front, v));
}

TEST(BlinnPhong, HeadlightShinesAlongTheView)
{
    Lighting lighting;
    lighting.ambient = 0.05f;
    lighting.lights = {Light::headlight(0.5f)};
    Material m;
    m.diffuse = 0.6f;
    m.specular = 0.25f;
    const BlinnPhong shader(lighting, m);
    // Facing the eye: l = h = v = n, so I = ambient + w (kd + ks).
    const glm::vec3 v = glm::normalize(glm::vec3(1.0f, 2.0f, -0.5f));
    EXPECT_NEAR(shader.intensity(glm::vec3(3.0f), v, v), 0.05f + 0.5f * (0.6f + 0.25f), 1e-6f);
    // The headlight follows v: the same normal seen from another direction is darker.
    const glm::vec3 v2 = glm::normalize(v + glm::vec3(0.0f, 0.0f, 1.5f));
    const double c = glm::dot(v, v2);
    EXPECT_NEAR(shader.intensity(glm::vec3(3.0f), v, v2), 0.05 + 0.5 * (0.6 * c + 0.25 * std::pow(c, 32.0)),
                1e-5);
}

TEST(BlinnPhong, PointLightDirectionIsTowardsItsPosition)
{
    Lighting lighting;
    lighting.ambient = 0.0f;
    const glm::vec3 p(1.0f, 2.0f, 3.0f), n(0.0f, 0.0f, 1.0f);
    lighting.lights = {Light::point(p + glm::vec3(4.0f, 0.0f, 3.0f))};  // l = (0.8, 0, 0.6)
    Material m;
    m.specular = 0.0f;
    m.diffuse = 1.0f;
    const BlinnPhong shader(lighting, m);
    EXPECT_NEAR(shader.intensity(p, n, n), 0.6f, 1e-6f);
    // No attenuation: twice as far along the same direction, the same intensity.
    lighting.lights = {Light::point(p + 2.0f * glm::vec3(4.0f, 0.0f, 3.0f))};
    EXPECT_NEAR(BlinnPhong(lighting, m).intensity(p, n, n), 0.6f, 1e-6f);
    // Below the surface (one-sided): no diffuse light.
    m.twoSided = false;
    lighting.lights = {Light::point(p - glm::vec3(0.0f, 0.0f, 1.0f))};
    EXPECT_EQ(BlinnPhong(lighting, m).intensity(p, n, n), 0.0f);
}

TEST(BlinnPhong, ColourFoldsInAsLuminance)
{
    Lighting lighting;
    lighting.ambient = 0.0f;
    Light green = Light::headlight();
    green.colour = {0.0f, 1.0f, 0.0f};
    lighting.lights = {green};
    Material m;
    m.specular = 0.0f;
    m.diffuse = 1.0f;
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    EXPECT_NEAR(BlinnPhong(lighting, m).intensity({}, n, n), 0.7152f, 1e-6f);
}

TEST(BlinnPhong, AlwaysInUnitIntervalAndNeverNaN)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    Lighting lighting;
    lighting.ambient = 0.1f;
    const glm::vec3 p(0.5f, 0.5f, 0.5f);
    lighting.lights = {Light::headlight(3.0f), Light::point(p),
                       Light::directional({0.0f, 0.0f, -1.0f}, 2.0f)};
    for (bool twoSided : {false, true}) {
        Material m;
        m.twoSided = twoSided;
        const BlinnPhong shader(lighting, m);
        const glm::vec3 normals[] = {{0, 0, 0}, {nan, 0, 0}, {inf, 0, 0},
                                     {0, 0, 1}, {0, 0, -1},  {1e30f, 1e30f, 0}};
        const glm::vec3 views[] = {{0, 0, 1}, {0, 0, -1}, {0, 0, 0}, {nan, nan, nan}};
        for (glm::vec3 n : normals)
            for (glm::vec3 v : views)
                for (glm::vec3 q : {p, glm::vec3(nan), glm::vec3(0.0f)}) {
                    const float i = shader.intensity(q, n, v);
                    EXPECT_FALSE(std::isnan(i));
                    EXPECT_GE(i, 0.0f);
                    EXPECT_LE(i, 1.0f);
                }
        // A zero normal is lit by ambient only.
        EXPECT_FLOAT_EQ(shader.intensity(p, glm::vec3(0.0f), {0, 0, 1}), 0.1f);
    }
    // The light at the shaded point contributes nothing, however bright.
    Lighting atPoint;
    atPoint.ambient = 0.25f;
    atPoint.lights = {Light::point(p, 100.0f)};
    EXPECT_FLOAT_EQ(BlinnPhong(atPoint, Material{}).intensity(p, {0, 0, 1}, {0, 0, 1}), 0.25f);
    // l = -v leaves h undefined: the specular term is dropped, diffuse (0 here) kept.
    Lighting behind;
    behind.ambient = 0.0f;
    behind.lights = {Light::directional({0.0f, 0.0f, -1.0f})};
    Material m;
    m.twoSided = false;
    EXPECT_EQ(BlinnPhong(behind, m).intensity({}, {0, 0, 1}, {0, 0, 1}), 0.0f);
}

TEST(BlinnPhong, InvalidLightingThrowsNamingTheProblem)
{
    auto message = [](const Lighting& l, const Material& m) {
        try {
            BlinnPhong shader(l, m);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    Lighting l;
    l.lights = {Light::headlight(), Light::directional({0.0f, 0.0f, 0.0f})};
    EXPECT_NE(message(l, {}).find("light 1: direction is zero"), std::string::npos);
    l.lights = {Light::point({std::numeric_limits<float>::infinity(), 0.0f, 0.0f})};
    EXPECT_NE(message(l, {}).find("light 0: position"), std::string::npos);
    l.lights = {Light::headlight(-1.0f)};
    EXPECT_NE(message(l, {}).find("light 0 intensity"), std::string::npos);
    Material m;
    m.shininess = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(message(Lighting{}, m).find("shininess"), std::string::npos);
    l = Lighting{};
    l.ambient = -0.5f;
    EXPECT_NE(message(l, {}).find("ambient"), std::string::npos);
    // Extreme but valid direction lengths normalize correctly.
    Lighting far;
    far.ambient = 0.0f;
    far.lights = {Light::directional({0.0f, 0.0f, 1e30f})};
    Material d;
    d.specular = 0.0f;
    d.diffuse = 1.0f;
    EXPECT_NEAR(BlinnPhong(far, d).intensity({}, {0, 0, 1}, {0, 0, 1}), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace isocut
