// Golden images: renders of the shipped scenes, compared with stored
// references (looked at when they were made) within a tolerance, so a change
// that alters what a user sees is noticed. ISOCUT_UPDATE_GOLDEN=1 rewrites the
// references instead (then look at them before committing).
#include "image/image_compare.h"
#include "image/image_file.h"
#include "render/cast_buffer.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace fs = std::filesystem;
using namespace isocut;

namespace {

bool updating()
{
    const char* e = std::getenv("ISOCUT_UPDATE_GOLDEN");
    return e && std::string(e) == "1";
}

// Renders a scene at a small size: the scene's own cuts cast directly, and
// the first cut set extracted from a buffer.
void checkScene(const std::string& name, int width, int height)
{
    const fs::path src = isocut::testing::sourceDir();
    Scene scene = loadScene(src / "volumes" / "scenes" / (name + ".json"));
    scene.camera.width = width;
    scene.camera.height = height;
    const PreparedScene p = prepareScene(scene);
    std::vector<std::pair<std::string, Rgb8Image>> images;
    images.emplace_back(name, castImage(*p.volume, p.camera, p.cast).colour);
    if (!scene.cutSets.empty()) {
        const HitBuffer buffer = castBuffer(*p.volume, p.camera, p.cast);
        const auto& set = scene.cutSets.front();
        images.emplace_back(name + "-" + set.name,
                            extractImage(*p.volume, buffer, p.camera, sceneCuts(set.cuts), p.cast).colour);
    }
    for (const auto& [stem, img] : images) {
        const fs::path golden = src / "tests" / "golden" / (stem + ".png");
        if (updating()) {
            writePng(golden, img);
            continue;
        }
        ASSERT_TRUE(fs::exists(golden)) << golden << " missing: run with ISOCUT_UPDATE_GOLDEN=1";
        const Rgb8Image ref = readRgb8(golden);
        const ImageDifference d = compareImages(img, ref, 3);
        // Allow rounding-level differences between compilers and libm, not a
        // changed picture.
        EXPECT_LE(d.pixelsOverTolerance, d.pixels / 200) << stem << ": max difference " << d.maxAbsAll();
        EXPECT_LT(d.meanAbsAll, 0.5) << stem;
        if (d.pixelsOverTolerance > d.pixels / 200) {
            const fs::path diff = fs::temp_directory_path() / (stem + "-diff.png");
            writeDifferencePng(diff, img, ref, 8);
            std::printf("difference image: %s\n", diff.c_str());
        }
    }
}

}  // namespace

TEST(Golden, Torus)
{
    checkScene("torus", 160, 120);
}
TEST(Golden, NestedSpheres)
{
    checkScene("nested", 128, 128);
}

TEST(Golden, CThead)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    checkScene("cthead", 128, 128);
}
