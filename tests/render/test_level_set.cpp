// A VDB level set written by OpenVDB's own tools renders as the solid it
// describes: inside is negative (volume/open_volume.h: applyInside holds it
// negated), and a scene's volume.inside overrides that.
#include "render/cast_image.h"
#include "render/probe.h"
#include "render/render_volume.h"
#include "render/scene_setup.h"

#include "support/test_support.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace isocut;
using openvdb::math::Vec3d;

namespace {

constexpr float kRadius = 8.0f;

std::filesystem::path writeSphere()
{
    openvdb::initialize();
    auto ls =
        openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(kRadius, openvdb::Vec3f(0, 0, 0), 1.0f);
    ls->setName("ls_sphere");  // not "density": the first float grid is taken
    const auto path = isocut::testing::scratchDir() / "sphere.vdb";
    openvdb::io::File file(path.string());
    file.write(openvdb::GridPtrVec{ls});
    file.close();
    return path;
}

Scene sphereScene(const std::filesystem::path& path, const std::string& inside = "")
{
    Scene s;
    s.volume.path = path;
    s.volume.inside = inside;
    s.surfaces[0].threshold = 0.0;
    s.camera.type = CameraSpec::Type::Orthographic;
    s.camera.eye = glm::dvec3(0, 0, 40);
    s.camera.target = glm::dvec3(0, 0, 0);
    s.camera.viewWidth = 24;
    s.camera.width = s.camera.height = 24;
    // Keep z <= 0: the cut face z = 0 crosses the sphere's middle.
    CutPlaneSpec cut;
    cut.normal = {0, 0, -1};
    s.cuts = {cut};
    s.effects.caps = true;
    return s;
}

ProbeHit firstHitAlongX(const RenderVolume& vol)
{
    const std::vector<IndexRay> rays{{Vec3d(-20, 0.3, 0.2), Vec3d(1, 0, 0)}};
    const auto hits = probeRays(vol, rays, ProbeOptions{});
    EXPECT_FALSE(hits.empty());
    return hits.empty() ? ProbeHit{} : hits.front();
}

}  // namespace

TEST(LevelSet, TheRayEntersAtTheSphereAndCapsShowItsInside)
{
    const auto path = writeSphere();
    const PreparedScene p = prepareScene(sphereScene(path));
    ASSERT_EQ(p.thresholds, std::vector<float>{0.0f});

    // The ray from -x meets the sphere where x = -sqrt(r^2 - y^2 - z^2), entering:
    // the outward normal points back along -x.
    const ProbeHit h = firstHitAlongX(*p.volume);
    const double enter = -std::sqrt(double(kRadius) * kRadius - 0.3 * 0.3 - 0.2 * 0.2);
    EXPECT_NEAR(h.point.x(), enter, 0.5);
    EXPECT_NEAR(h.t, enter + 20, 0.5);
    EXPECT_LT(h.normal.x(), -0.9);

    CastOptions o = p.cast;
    o.depth = true;
    const CastImage img = castImage(*p.volume, p.camera, o);
    // Pixel (12, 11) looks down at (0.5, 0.5): the cut face inside the sphere,
    // a cap at the plane's depth (40 from the eye), not the far shell at z = -8.
    EXPECT_NEAR(img.depth.at(12, 11, 0), 40.0f, 1e-3f);
    const std::uint8_t* cap = img.colour.pixel(12, 11);
    EXPECT_GT(int(cap[0]) + cap[1] + cap[2], 0);
    // Pixel (22, 1) looks down at (10.5, 10.5): inside the band's box but
    // outside the sphere, so neither cap nor surface.
    EXPECT_TRUE(std::isinf(img.depth.at(22, 1, 0))) << img.depth.at(22, 1, 0);
}

TEST(LevelSet, ASceneCanSayTheSolidIsAbove)
{
    // inside "above": the field as the file holds it, so the solid is the
    // outside of the sphere, and the ray leaves that solid at the sphere.
    const auto path = writeSphere();
    const PreparedScene p = prepareScene(sphereScene(path, "above"));
    const ProbeHit h = firstHitAlongX(*p.volume);
    EXPECT_NEAR(h.point.x(), -std::sqrt(double(kRadius) * kRadius - 0.13), 0.5);
    EXPECT_GT(h.normal.x(), 0.9);
    // Seen from the eye the first crossing leaves that solid, so the face at
    // the centre is outside it: no cap, the far shell (z = -8, depth 48) shows.
    CastOptions o = p.cast;
    o.depth = true;
    const CastImage img = castImage(*p.volume, p.camera, o);
    EXPECT_NEAR(img.depth.at(12, 11, 0), 48.0f, 0.5f);
}
