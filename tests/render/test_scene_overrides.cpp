// The flags isocut-render and isocut-view share (render/scene_overrides.h).
#include "render/scene_overrides.h"
#include "scene/palette.h"
#include "util/error.h"

#include <gtest/gtest.h>

using namespace isocut;

TEST(SceneOverrides, SurfacesAddedByThresholdsTakeDistinctPaletteColours)
{
    Scene scene;
    scene.surfaces[0].color = {0.1, 0.2, 0.3};  // the scene's own look is kept
    SceneOverrides o;
    o.thresholds = {600, 1250, 2000};
    applyOverrides(scene, o);
    ASSERT_EQ(scene.surfaces.size(), 3u);
    EXPECT_EQ(scene.surfaces[0].color, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(scene.surfaces[1].color, kSurfacePalette[1]);
    EXPECT_EQ(scene.surfaces[2].color, kSurfacePalette[2]);
    EXPECT_NE(scene.surfaces[1].color, scene.surfaces[2].color);
    EXPECT_EQ(scene.surfaces[2].threshold, 2000.0);
}

TEST(SceneOverrides, GridAndSurfaceLimit)
{
    Scene scene;
    SceneOverrides o;
    o.volume = "x.vdb";
    o.grid = "phi";
    applyOverrides(scene, o);
    EXPECT_EQ(scene.volume.grid, "phi");

    SceneOverrides many;
    many.thresholds.assign(std::size_t(kMaxSurfaces) + 1, 1.0);
    try {
        applyOverrides(scene, many);
        FAIL() << "65 thresholds accepted";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "-T: 65 surfaces (thresholds), at most 64");
    }
    many.thresholds.pop_back();
    applyOverrides(scene, many);
    EXPECT_EQ(scene.surfaces.size(), std::size_t(kMaxSurfaces));
}

TEST(SceneOverrides, FormatSeriesAndFrameReachTheVolume)
{
    Scene scene;
    scene.volume.series = "2";
    SceneOverrides o;
    o.volume = "/data/ct";
    o.format = "dicom";
    applyOverrides(scene, o);
    EXPECT_EQ(scene.volume.format, "dicom");
    EXPECT_EQ(scene.volume.series, "");  // a new --volume starts from defaults
    o = {};
    o.series = "1.2.3";
    o.frame = 4;
    applyOverrides(scene, o);
    EXPECT_EQ(scene.volume.format, "dicom");  // unstated: the scene's
    EXPECT_EQ(scene.volume.series, "1.2.3");
    EXPECT_EQ(scene.volume.frame, 4);
}
