// Picks against independent references: the hit probe mode finds on the same
// ray (render/probe.h), the plane a cap lies on, the generator's analytic
// field, and a trilinear interpolation written out here from the grid's voxels.
#include "viewer/pick.h"

#include "measure/measurement.h"
#include "render/cast_buffer.h"
#include "render/probe.h"
#include "render/render_volume.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"
#include "support/test_support.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

using namespace isocut;

namespace {

struct Picked {
    Scene scene;
    PreparedScene prepared;
    HitBuffer buffer;
    CastOptions options;
    std::unique_ptr<ExtractSettings> settings;
    std::unique_ptr<CutView> view;
    std::unique_ptr<CutShader> shader;

    explicit Picked(Scene s) : scene(std::move(s)), prepared(prepareScene(scene))
    {
        options = prepared.cast;
        buffer = castBuffer(*prepared.volume, prepared.camera, options);
        settings = std::make_unique<ExtractSettings>(*prepared.volume, options);
        view = std::make_unique<CutView>(prepared.camera, options.cuts);
        shader = std::make_unique<CutShader>(*view, settings->style(), buffer.layout());
    }
    Pick pick(int x, int y) const
    {
        return pickPixel(buffer, *shader, prepared.camera, *prepared.volume, x, y);
    }
};

// A sphere of radius 0.75 in [-1, 1]^3 (48^3 voxels) seen from +z.
Scene sphereScene(std::vector<double> thresholds = {0.0})
{
    Scene s;
    s.volume.generate = "sphere:res=48";
    s.surfaces.clear();
    for (double T : thresholds) {
        SurfaceSpec sp;
        sp.threshold = T;
        s.surfaces.push_back(sp);
    }
    s.camera.eye = glm::dvec3(0, 0, 3);
    s.camera.target = glm::dvec3(0.0);
    s.camera.width = s.camera.height = 96;
    return s;
}

// Trilinear interpolation of the grid's voxel values, written out.
double trilinear(const openvdb::FloatGrid& g, const glm::dvec3& p)
{
    const auto acc = g.getConstAccessor();
    const glm::dvec3 f = glm::floor(p), u = p - f;
    double v = 0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        const openvdb::Coord ijk(int(f.x) + dx, int(f.y) + dy, int(f.z) + dz);
        const double w = (dx ? u.x : 1 - u.x) * (dy ? u.y : 1 - u.y) * (dz ? u.z : 1 - u.z);
        v += w * double(acc.getValue(ijk));
    }
    return v;
}

// Probe mode's hits on the index-space image of pixel (x, y)'s ray.
std::vector<ProbeHit> probePixel(const Picked& s, int x, int y)
{
    const Ray w = RayGenerator(s.prepared.camera).pixelRay(x, y);
    const Ray r = toIndexSpace(w, s.prepared.volume->worldToIndex());
    IndexRay ir;
    ir.origin = {r.origin.x, r.origin.y, r.origin.z};
    ir.dir = {r.dir.x, r.dir.y, r.dir.z};
    ProbeOptions o;
    o.finder = s.options.finder;
    o.traversal = resolveTraversal(*s.prepared.volume, s.options.traversal);
    o.normals = s.options.normals;
    return probeRays(*s.prepared.volume, std::span<const IndexRay>(&ir, 1), o);
}

glm::dvec3 toWorld(const Picked& s, const openvdb::Vec3d& index)
{
    return glm::dvec3(s.prepared.volume->indexToWorld() * glm::dvec4(index.x(), index.y(), index.z(), 1.0));
}

}  // namespace

TEST(Pick, ASurfaceHitIsWhereProbeModeFindsIt)
{
    const Picked s(sphereScene());
    const double voxel = 2.0 / 47.0;
    int checked = 0;
    for (int y = 20; y < 80; y += 13)
        for (int x = 20; x < 80; x += 11) {
            SCOPED_TRACE(::testing::Message() << "pixel " << x << "," << y);
            const Pick p = s.pick(x, y);
            ASSERT_EQ(p.what, Pick::What::Surface);
            EXPECT_EQ(p.surface, 0);
            EXPECT_FALSE(p.crossingKnown);  // one surface, no caps: no crossings kept
            const auto probe = probePixel(s, x, y);
            ASSERT_FALSE(probe.empty());
            EXPECT_LT(glm::length(p.world - toWorld(s, probe[0].point)), 0.5 * voxel);
            EXPECT_NEAR(p.depth, probe[0].t, 1e-5 * probe[0].t);
            EXPECT_NEAR(glm::length(p.world), 0.75, voxel);  // the analytic sphere
            EXPECT_NEAR(p.density, trilinear(s.prepared.volume->density(), p.index), 1e-6);
            EXPECT_NEAR(p.density, 0.0, 1e-3);  // on the surface T = 0
            const glm::dvec3 back = glm::dvec3(s.prepared.volume->indexToWorld() * glm::dvec4(p.index, 1.0));
            EXPECT_LT(glm::length(back - p.world), 1e-9);
            ++checked;
        }
    EXPECT_GE(checked, 20);
}

TEST(Pick, ACapLiesOnItsPlaneWithTheDensityThere)
{
    Scene sc = sphereScene();
    CutPlaneSpec keep;  // keep z <= 0.1: the front of the sphere is cut away
    keep.point = glm::dvec3(0, 0, 0.1);
    keep.normal = glm::dvec3(0, 0, -1);
    sc.cuts = {keep};
    sc.effects.caps = true;
    const Picked s(sc);
    for (const auto& [x, y] : {std::pair{48, 48}, std::pair{30, 60}, std::pair{62, 40}}) {
        const Pick p = s.pick(x, y);
        ASSERT_EQ(p.what, Pick::What::Cap);
        EXPECT_EQ(p.plane, 0);
        EXPECT_EQ(p.surface, 0);
        EXPECT_EQ(p.inside, 1u);
        EXPECT_NEAR(p.world.z, 0.1, 1e-5);
        EXPECT_NEAR(p.density, 0.75 - glm::length(p.world), 0.01);  // value = r - |p|
        EXPECT_NEAR(p.density, trilinear(s.prepared.volume->density(), p.index), 1e-6);
    }
}

TEST(Pick, ACarvedFrontShowsTheSolidBehindItLeaving)
{
    Scene sc = sphereScene({0.0, 0.3});  // two surfaces: the buffer keeps crossings
    CutPlaneSpec carve;                  // carve z > 0
    carve.normal = glm::dvec3(0, 0, -1);
    carve.mode = CutPlaneSpec::Mode::Carve;
    sc.cuts = {carve};
    const Picked s(sc);
    const Pick p = s.pick(48, 48);
    ASSERT_EQ(p.what, Pick::What::Surface);
    EXPECT_EQ(p.surface, 1);
    EXPECT_EQ(p.crossing, Crossing::Exit);
    EXPECT_TRUE(p.crossingKnown);
    EXPECT_NEAR(p.world.z, -0.45, 2.0 / 47.0);
    EXPECT_TRUE(p.inside & 1u);  // still inside the outer solid
    EXPECT_NE(describe(p, {"outer", "inner"}).find("inner (leaving)"), std::string::npos);
}

TEST(Pick, BackgroundAndOutsidePickNothing)
{
    const Picked s(sphereScene());
    EXPECT_EQ(s.pick(0, 0).what, Pick::What::Nothing);
    EXPECT_EQ(s.pick(-1, 5).what, Pick::What::Nothing);
    EXPECT_EQ(s.pick(96, 5).what, Pick::What::Nothing);
    EXPECT_EQ(describe(s.pick(0, 0), {}), "nothing");
}

TEST(Pick, BufferPixelScalesToAPreview)
{
    EXPECT_EQ(bufferPixel({10.5, 20.5}, 200, 100, 200, 100), glm::ivec2(10, 20));
    EXPECT_EQ(bufferPixel({10.5, 20.5}, 200, 100, 50, 25), glm::ivec2(2, 5));
    EXPECT_EQ(bufferPixel({199.9, 99.9}, 200, 100, 50, 25), glm::ivec2(49, 24));
    EXPECT_FALSE(bufferPixel({200, 5}, 200, 100, 200, 100));
    EXPECT_FALSE(bufferPixel({-0.1, 5}, 200, 100, 200, 100));
}

// The cost per pick is printed for the record; speed is shown by benchmarks
// (BENCHMARKS.md), never asserted by a test.
TEST(Pick, ManyPicksOverACappedCutFindTheCaps)
{
    Scene sc = sphereScene({0.0, 0.3});
    sc.camera.width = sc.camera.height = 256;
    CutPlaneSpec keep;
    keep.normal = glm::dvec3(0.3, 0.2, -1);
    sc.cuts = {keep};
    sc.effects.caps = true;
    const Picked s(sc);
    const auto t0 = std::chrono::steady_clock::now();
    int caps = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i)
        caps += s.pick(64 + (i * 7) % 128, 64 + (i * 13) % 128).what == Pick::What::Cap;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GT(caps, n / 4);
    std::printf("pick: %.4f ms each (%d of %d on caps)\n", ms / n, caps, n);
}

TEST(Pick, OnCtheadsSkinWithinHalfAVoxelOfProbeMode)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    Scene sc = loadScene(isocut::testing::sourceDir() / "volumes" / "scenes" / "cthead.json", {});
    sc.volume.path = vols / "CThead" / "CThead";
    sc.camera.width = sc.camera.height = 120;
    sc.cutSets.clear();
    const Picked s(sc);
    int checked = 0;
    for (int y = 20; y < 100; y += 9)
        for (int x = 20; x < 100; x += 9) {
            const Pick p = s.pick(x, y);
            if (p.what != Pick::What::Surface) continue;
            SCOPED_TRACE(::testing::Message() << "pixel " << x << "," << y);
            EXPECT_EQ(p.surface, 0);  // skin first, from outside
            const auto probe = probePixel(s, x, y);
            ASSERT_FALSE(probe.empty());
            EXPECT_EQ(probe[0].surface, 0);
            const glm::dvec3 d =
                p.index - glm::dvec3(probe[0].point.x(), probe[0].point.y(), probe[0].point.z());
            EXPECT_LE(glm::length(d), 0.5);  // index units: voxels
            EXPECT_NEAR(p.density, trilinear(s.prepared.volume->density(), p.index), 1e-3);
            ++checked;
        }
    EXPECT_GE(checked, 30);
}

TEST(Pick, AMeasurementOnCtheadHonoursItsSpacing)
{
    // Two skin points picked far apart vertically (world z is the slice axis,
    // 2 units a slice): the measured length equals the distance between probe
    // mode's hits on the same rays with the spacing applied by hand.
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    Scene sc = loadScene(isocut::testing::sourceDir() / "volumes" / "scenes" / "cthead.json", {});
    sc.volume.path = vols / "CThead" / "CThead";
    sc.camera.width = sc.camera.height = 120;
    sc.cutSets.clear();
    const Picked s(sc);
    const Pick a = s.pick(60, 30), b = s.pick(60, 95);
    ASSERT_EQ(a.what, Pick::What::Surface);
    ASSERT_EQ(b.what, Pick::What::Surface);
    MeasurementSpec m;
    m.a = a.world;
    m.b = b.world;
    const auto pa = probePixel(s, 60, 30), pb = probePixel(s, 60, 95);
    ASSERT_FALSE(pa.empty());
    ASSERT_FALSE(pb.empty());
    const openvdb::Vec3d d = pa[0].point - pb[0].point;
    const double want = std::sqrt(d.x() * d.x() + d.y() * d.y() + 4.0 * d.z() * d.z());  // spacing 1:1:2
    EXPECT_NEAR(measuredLength(m), want, 1e-3);
    EXPECT_GT(std::abs(d.z()), 20.0);                 // far apart along the slices
    EXPECT_GT(measuredLength(m), d.length() + 10.0);  // not the index distance
}
