// The Embree frame against isocut's cast of the same sphere with the same
// camera, and both against the analytic sphere: the pixels they cover agree
// but for silhouette pixels, and their first-hit depths agree with the exact
// ray–sphere depth (and so with each other) to a fraction of a voxel. An
// independent check that the mesh route and isocut draw the same surface
// from the same rays, so their timings compare like with like.
#include "bench/datasets.h"
#include "bench/embree_frame.h"
#include "bench/embree_scene.h"
#include "bench/frame_agreement.h"
#include "bench/isosurface_mesh.h"
#include "camera/camera.h"
#include "render/cast_image.h"
#include "render/render_volume.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace isocut {
namespace {

constexpr double kRadius = 0.75;  // sphere:res=N's default, centred at 0 in [-1, 1]³

// The exact first hit of the ray with the sphere, and how close the ray
// passes to the centre relative to the radius (1 = grazing).
struct Exact {
    double t = std::numeric_limits<double>::infinity();
    double closeness = 2;
};
Exact exactHit(const Ray& r)
{
    const double b = glm::dot(r.origin, r.dir), c = glm::dot(r.origin, r.origin) - kRadius * kRadius;
    const double disc = b * b - c;
    Exact e;
    e.closeness = std::sqrt(std::max(0.0, glm::dot(r.origin, r.origin) - b * b)) / kRadius;
    if (disc >= 0) e.t = -b - std::sqrt(disc);
    return e;
}

TEST(EmbreeFrame, HitsAndDepthsAgreeWithIsocutsCastOnASphere)
{
    const BenchDataset d = generatedDataset("sphere:res=64");
    const RenderVolume& volume = *d.volume;
    ASSERT_EQ(volume.surfaces()[0].threshold, 0.0f);
    const double voxel = 2.0 / 63.0;
    const Camera cam = d.camera(160);

    CastOptions o;
    o.finder = HitFinder::parse("linear");
    o.shading = false;
    o.depth = true;
    const CastImage cast = castImage(volume, cam, o);

    const TriangleMesh mesh = isosurfaceMesh(volume.density(), 0.0f);
    const EmbreeScene scene(mesh);
    EXPECT_EQ(scene.triangles(), mesh.triangles.size());
    MeshFrameOptions mo;
    mo.shading = false;
    mo.depth = true;
    MeshFrame frame;
    renderMeshFrame(scene, cam, mo, frame);
    ASSERT_EQ(frame.depth.width, 160);
    ASSERT_EQ(frame.colour.height, 160);

    const RayGenerator rays(cam);
    long long castHits = 0, meshHits = 0, mismatched = 0, silhouette = 0, compared = 0;
    double worstCast = 0, worstMesh = 0, worstBetween = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const float a = cast.depth.at(x, y), b = frame.depth.at(x, y);
            const bool ha = std::isfinite(a), hb = std::isfinite(b);
            castHits += ha;
            meshHits += hb;
            mismatched += ha != hb;
            const Exact e = exactHit(rays.pixelRay(x, y));
            // A silhouette pixel: its ray passes within a voxel of the rim.
            silhouette += std::abs(e.closeness - 1.0) * kRadius < voxel;
            if (ha != hb) {
                EXPECT_LT(std::abs(e.closeness - 1.0) * kRadius, voxel) << x << "," << y;
            }
            // Depths away from the rim, where a grazing ray's depth is ill-conditioned.
            if (ha && hb && e.closeness < 0.9) {
                ++compared;
                worstCast = std::max(worstCast, std::abs(a - e.t));
                worstMesh = std::max(worstMesh, std::abs(b - e.t));
                worstBetween = std::max(worstBetween, double(std::abs(a - b)));
            }
        }
    EXPECT_GT(castHits, 160 * 160 / 5);
    EXPECT_GT(meshHits, 160 * 160 / 5);
    EXPECT_LE(mismatched, silhouette);
    EXPECT_LT(double(mismatched), 0.02 * double(castHits));
    EXPECT_GT(compared, castHits / 2);
    EXPECT_LT(worstCast, 0.25 * voxel);
    EXPECT_LT(worstMesh, 0.25 * voxel);
    EXPECT_LT(worstBetween, 0.25 * voxel);

    // compareDepths (what the suite prints) counts the same mismatches.
    const FrameAgreement agree = compareDepths(cast.depth, frame.depth);
    EXPECT_DOUBLE_EQ(agree.coverageMismatch, double(mismatched) / (160.0 * 160.0));
    EXPECT_LT(agree.p99DepthDiff, 0.25 * voxel);
}

TEST(EmbreeFrame, ShadedPixelsAreLitTheUnshadedFlatAndMissesBackground)
{
    const BenchDataset d = generatedDataset("sphere:res=32");
    const TriangleMesh mesh = isosurfaceMesh(d.volume->density(), 0.0f);
    const EmbreeScene scene(mesh);
    const Camera cam = d.camera(64);
    MeshFrameOptions shaded, flat;
    flat.shading = false;
    flat.depth = true;
    MeshFrame a, b;
    renderMeshFrame(scene, cam, shaded, a);
    renderMeshFrame(scene, cam, flat, b);
    EXPECT_EQ(a.depth.width, 0);  // not asked for
    int lit = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const std::uint8_t* p = a.colour.pixel(x, y);
            const std::uint8_t* q = b.colour.pixel(x, y);
            if (!std::isfinite(b.depth.at(x, y))) {
                EXPECT_EQ(p[0] + p[1] + p[2], 0);
                EXPECT_EQ(q[0] + q[1] + q[2], 0);
                continue;
            }
            EXPECT_EQ(q[0], 230);  // the surface colour at full intensity
            EXPECT_LE(p[0], q[0]);
            lit += p[0] > 0 && p[0] < q[0];
        }
    EXPECT_GT(lit, 100);
    // The centre pixel faces the headlight: ambient + diffuse (+ specular) saturate towards full.
    EXPECT_GT(a.colour.pixel(32, 32)[0], 200);
}

TEST(EmbreeFrame, AnEmptyMeshIsAnEmptySceneThatEveryRayMisses)
{
    const EmbreeScene scene{TriangleMesh{}};  // a cut that keeps nothing
    MeshFrameOptions o;
    o.depth = true;
    MeshFrame f;
    Camera cam;
    cam.width = 13;  // not a multiple of the 4x2 packet
    cam.height = 7;
    renderMeshFrame(scene, cam, o, f);
    for (float d : f.depth.data) EXPECT_FALSE(std::isfinite(d));
    for (std::uint8_t c : f.colour.rgb) EXPECT_EQ(c, 0);
}

}  // namespace
}  // namespace isocut
