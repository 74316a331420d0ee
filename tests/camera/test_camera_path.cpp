#include "camera/camera_path.h"

#include "support/test_support.h"
#include "util/error.h"

#include <gtest/gtest.h>

using namespace isocut;

namespace {

std::string errorOf(const std::string& text)
{
    try {
        parseCameraPath(text, "p.txt");
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(CameraPath, RoundTripsBitForBit)
{
    std::vector<PathCamera> path{
        {{2.2, -2.6, 1.8}, {0, 0, 0}, {0, 0, 1}, 32},
        {{0.1, 1.0 / 3.0, -2e-17 + 5}, {1e-300, 0, 0}, {0, 1, 0}, 29.999999999999996}};
    EXPECT_EQ(parseCameraPath(cameraPathText(path), "p.txt"), path);
    const auto dir = isocut::testing::scratchDir();
    saveCameraPath(path, dir / "p.txt");
    EXPECT_EQ(loadCameraPath(dir / "p.txt"), path);
}

TEST(CameraPath, ReplacesTheViewOnlyAndRefusesBadLines)
{
    Camera base;
    base.width = 320;
    base.viewWidth = 7;
    const Camera c = withPath(base, {{1, 2, 3}, {0, 0, 0}, {0, 0, 1}, 45});
    EXPECT_EQ(c.eye, glm::dvec3(1, 2, 3));
    EXPECT_EQ(c.fovYDegrees, 45);
    EXPECT_EQ(c.width, 320);
    EXPECT_EQ(c.viewWidth, 7);
    EXPECT_EQ(pathCamera(c), (PathCamera{{1, 2, 3}, {0, 0, 0}, {0, 0, 1}, 45}));
    EXPECT_EQ(errorOf("# header only\n"), "p.txt: no cameras in the path");
    EXPECT_EQ(errorOf("\n1 2 3 0 0 0 0 0 1\n"), "p.txt:2: expected 10 numbers (eye, target, up, fov), got 9");
    EXPECT_EQ(errorOf("1 2 3 0 0 0 0 0 1 nan\n"), "p.txt:1: 'nan' is not a finite number");
    EXPECT_NE(errorOf("0 0 0 0 0 0 0 0 1 30\n").find("p.txt:1: "), std::string::npos);  // eye at the target
    EXPECT_THROW(loadCameraPath("/nonexistent/path.txt"), Error);
}
