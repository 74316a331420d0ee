#include "viewer/default_scene.h"

#include "scene/palette.h"
#include "scene/scene_file.h"
#include "volume/generate_spec.h"
#include "volume/nested_spheres_field.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace isocut;

namespace {

// Whether a world point is removed by the scene's carve region 0.
bool carved(const Scene& s, const glm::dvec3& x)
{
    for (const CutPlaneSpec& c : s.cuts)
        if (glm::dot(x - c.point, c.normal) >= 0) return false;
    return true;
}

}  // namespace

TEST(DefaultScene, TwoSurfacesInThePalettesFirstTwoColours)
{
    const Scene s = defaultViewerScene();
    ASSERT_EQ(s.surfaces.size(), 2u);
    EXPECT_EQ(s.surfaces[0].threshold, 0.0);
    EXPECT_EQ(s.surfaces[0].color, surfaceColour(0));
    EXPECT_EQ(s.surfaces[1].color, surfaceColour(1));
    EXPECT_NE(s.surfaces[0].color, s.surfaces[1].color);
    EXPECT_TRUE(s.volume.path.empty());  // generated in memory
    EXPECT_EQ(s.volume.generate, kDefaultViewerVolume);
}

// Issue 17: the shell and the inner ball in distinct colours. Read from the
// field's own radial profile: T = 0 gives the ball and the shell's two faces,
// the second surface's threshold only the ball.
TEST(DefaultScene, TheBallHasASurfaceOfItsOwn)
{
    const Scene s = defaultViewerScene();
    const GeneratorSpec g = parseGeneratorSpec(s.volume.generate);
    const auto& f = std::get<NestedSpheresField>(g.field);
    const std::vector<double> all = f.surfaceRadii(*s.surfaces[0].threshold);
    ASSERT_EQ(all.size(), 3u);
    EXPECT_LT(all[0], f.kink());
    const std::vector<double> ball = f.surfaceRadii(*s.surfaces[1].threshold);
    ASSERT_EQ(ball.size(), 1u);
    EXPECT_LT(ball[0], f.kink());
    EXPECT_GT(ball[0], 0.5 * f.inner);  // a ball one sees, not a speck
}

TEST(DefaultScene, CarvesACornerOfTheShellThatHoldsTheWholeBall)
{
    const Scene s = defaultViewerScene(300, 200);
    EXPECT_EQ(s.camera.width, 300);
    EXPECT_EQ(s.camera.height, 200);
    EXPECT_TRUE(s.effects.caps);
    ASSERT_EQ(s.cuts.size(), 3u);
    for (const CutPlaneSpec& c : s.cuts) {
        EXPECT_EQ(c.mode, CutPlaneSpec::Mode::Carve);
        EXPECT_EQ(c.region, 0);
        ASSERT_TRUE(c.surfaces);
        EXPECT_EQ(*c.surfaces, std::vector<int>{0});  // the shell's surface alone
    }
    ASSERT_TRUE(s.camera.eye);
    const glm::dvec3 eye = *s.camera.eye;
    EXPECT_TRUE(carved(s, glm::normalize(eye) * 0.7));    // the shell towards the eye: gone
    EXPECT_FALSE(carved(s, -glm::normalize(eye) * 0.7));  // the far side stays
    EXPECT_FALSE(carved(s, glm::dvec3(-0.7, 0.0, 0.0)));
    // The T = 0 sphere around the ball lies wholly in the region: for each
    // plane, the farthest point of the sphere towards its kept side is still
    // on the carved side.
    const GeneratorSpec g = parseGeneratorSpec(s.volume.generate);
    const auto& f = std::get<NestedSpheresField>(g.field);
    const double r = f.surfaceRadii(0.0)[0];
    const glm::dvec3 centre(f.centre.x(), f.centre.y(), f.centre.z());
    for (const CutPlaneSpec& c : s.cuts)
        EXPECT_LT(glm::dot(centre - c.point, glm::normalize(c.normal)) + r, -0.02);
}

TEST(DefaultScene, SavesAndReadsBackUnchanged)
{
    const Scene s = defaultViewerScene();
    EXPECT_EQ(parseScene(sceneToJson(s), "default.json"), s);
}
