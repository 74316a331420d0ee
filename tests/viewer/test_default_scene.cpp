#include "viewer/default_scene.h"

#include "scene/palette.h"
#include "scene/scene_file.h"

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
    EXPECT_EQ(s.surfaces[1].threshold, 0.05);
    EXPECT_EQ(s.surfaces[0].color, surfaceColour(0));
    EXPECT_EQ(s.surfaces[1].color, surfaceColour(1));
    EXPECT_NE(s.surfaces[0].color, s.surfaces[1].color);
    EXPECT_TRUE(s.volume.path.empty());  // the embedded nested spheres
    EXPECT_TRUE(s.volume.generate.empty());
}

TEST(DefaultScene, CarvesTheOctantFacingTheEyeWithCaps)
{
    const Scene s = defaultViewerScene(300, 200);
    EXPECT_EQ(s.camera.width, 300);
    EXPECT_EQ(s.camera.height, 200);
    EXPECT_TRUE(s.effects.caps);
    ASSERT_EQ(s.cuts.size(), 3u);
    for (const CutPlaneSpec& c : s.cuts) {
        EXPECT_EQ(c.mode, CutPlaneSpec::Mode::Carve);
        EXPECT_EQ(c.region, 0);
        EXPECT_FALSE(c.surfaces);
    }
    ASSERT_TRUE(s.camera.eye);
    const glm::dvec3 eye = *s.camera.eye;
    EXPECT_TRUE(carved(s, glm::normalize(eye) * 0.5));    // towards the eye: gone
    EXPECT_FALSE(carved(s, -glm::normalize(eye) * 0.5));  // the far side stays
    EXPECT_FALSE(carved(s, glm::dvec3(-0.5, -0.5, 0.5)));
}

TEST(DefaultScene, SavesAndReadsBackUnchanged)
{
    const Scene s = defaultViewerScene();
    EXPECT_EQ(parseScene(sceneToJson(s), "default.json"), s);
}
