// The scene files shipped in volumes/scenes/ must stay loadable as the format
// evolves.
#include "scene/scene_file.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace isocut;

namespace {

fs::path scenesDir()
{
    return isocut::testing::sourceDir() / "volumes" / "scenes";
}

}  // namespace

TEST(ExampleScenes, EveryFileParses)
{
    int count = 0;
    for (const auto& entry : fs::directory_iterator(scenesDir())) {
        if (entry.path().extension() != ".json") continue;
        SCOPED_TRACE(entry.path().string());
        EXPECT_NO_THROW({
            const Scene s = loadScene(entry.path());
            // Each one says where its volume comes from.
            EXPECT_TRUE(s.volume.path.empty() != s.volume.generate.empty());
            // And survives the viewer's save.
            EXPECT_EQ(parseScene(sceneToJson(s), "saved"), s);
        });
        ++count;
    }
    EXPECT_GE(count, 2);
}

TEST(ExampleScenes, TorusIsGeneratedWithTwoCuts)
{
    const Scene s = loadScene(scenesDir() / "torus.json");
    EXPECT_EQ(s.volume.generate, "torus:res=96");
    EXPECT_EQ(s.cuts.size(), 2u);
}

TEST(ExampleScenes, CtheadPointsAtTheSharedSlices)
{
    const Scene s = loadScene(scenesDir() / "cthead.json");
    EXPECT_EQ(s.volume.format, "stanford");
    EXPECT_EQ(s.volume.stanford.spacing, (std::array<double, 3>{1, 1, 2}));
    ASSERT_EQ(s.surfaces.size(), 2u);
    EXPECT_EQ(s.surfaces[0].threshold, 600.0);
    EXPECT_EQ(s.surfaces[1].threshold, 1250.0);
    EXPECT_EQ(s.cutSets.size(), 3u);

    ISOCUT_REQUIRE_SHARED_VOLUMES(shared);
    // The relative path resolves, from the scene's directory, to the slices.
    EXPECT_TRUE(fs::exists(fs::path(s.volume.path.string() + ".1"))) << s.volume.path;
    EXPECT_TRUE(fs::equivalent(fs::path(s.volume.path.string() + ".1"), shared / "CThead" / "CThead.1"));
}
