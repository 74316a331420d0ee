// Depth bounds (render/ray_bounds.h) change where rays begin and end, never
// what they hit. Checked two ways against traversals of the whole box: every
// pixel's range holds every transverse cube the full traversal reports on its
// ray (and is empty only where it reports none), and whole buffers and images
// cast with and without the bounds are equal bit for bit — on views from
// outside, from inside the volume, orthographic, at grazing angles, along rays
// lying exactly in the domain's faces, through an oblique (rotated, sheared)
// grid transform, and with two surfaces.
#include "camera/framing.h"
#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/index_ray.h"
#include "render/ray_bounds.h"
#include "render/render_volume.h"
#include "traverse/hierarchical_dda.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"
#include "volume/open_volume.h"

#include <openvdb/math/Mat4.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace isocut {
namespace {

struct Case {
    const char* name;
    Camera camera;
};

openvdb::FloatGrid::Ptr generated(const char* spec)
{
    initOpenVDB();
    return makeDensityGrid(generate(parseGeneratorSpec(spec)));
}

// An affine index-to-world map with rotation, shear and unequal spacing.
void makeOblique(openvdb::FloatGrid& grid)
{
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.setToRotation(openvdb::math::Vec3d(1, 2, 3).unit(), 0.7);
    openvdb::math::Mat4d shear = openvdb::math::Mat4d::identity();
    shear(1, 0) = 0.3;  // y' gets 0.3 x (row vectors: v' = v * M)
    openvdb::math::Mat4d scale = openvdb::math::Mat4d::identity();
    scale(0, 0) = 0.02;
    scale(1, 1) = 0.025;
    scale(2, 2) = 0.04;
    openvdb::math::Mat4d all = scale * shear * m;
    all.setTranslation(openvdb::math::Vec3d(0.3, -0.2, 0.1));
    grid.setTransform(openvdb::math::Transform::createLinearTransform(all));
}

std::vector<Case> cameras(const RenderVolume& v, int size)
{
    Camera base;
    base.width = size;
    base.height = size * 3 / 4;
    const WorldBox box = v.worldBox();
    const glm::dvec3 centre = 0.5 * (box.lo + box.hi);
    std::vector<Case> out;
    out.push_back({"front", frameBox(base, box, {0.3, 0.4, 1.0})});
    out.push_back({"far and small", zoom(frameBox(base, box, {-1.0, 0.2, 0.5}), 3.0)});
    Camera inside = frameBox(base, box, {0.2, -0.7, 0.4});
    inside.eye = centre + 0.15 * (box.hi - box.lo);
    out.push_back({"eye inside", inside});
    Camera grazing = frameBox(base, box, {1.0, 0.0, 1e-3});
    out.push_back({"grazing", zoom(grazing, 2.5)});
    Camera ortho = frameBox(base, box, {0.6, 0.5, -0.7});
    ortho.projection = Projection::Orthographic;
    ortho.viewWidth = glm::length(box.hi - box.lo);
    out.push_back({"orthographic", ortho});
    return out;
}

void expectBoundsHoldEveryCube(const RenderVolume& v, const Camera& cam, const char* name, int cell)
{
    const RayBounds bounds(v, cam, cell);
    ASSERT_EQ(bounds.cell(), cell);
    const RayGenerator gen(cam);
    HierarchicalDda dda = v.hierarchical();
    int culled = 0, traced = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const IndexRay ray = indexRay(gen.pixelRay(x, y), v.worldToIndex());
            double first = std::numeric_limits<double>::infinity(), last = -first;
            dda.traverse(ray, [&](const CubeSpan& s) {
                first = std::min(first, s.tIn);
                last = s.tOut;
                return true;
            });
            const DepthRange range = bounds.at(x, y);
            ASSERT_LE(range.near, first) << name << " pixel " << x << "," << y;
            ASSERT_GE(range.far, last) << name << " pixel " << x << "," << y;
            if (range.empty()) ++culled;
            if (first < std::numeric_limits<double>::infinity()) ++traced;
        }
    EXPECT_GT(traced, 0) << name;
    // The bounds are not trivially the whole ray: from afar, the rays around
    // the small volume are culled outright.
    if (std::strcmp(name, "far and small") == 0) {
        EXPECT_GT(culled, cam.width * cam.height / 2) << name;
    }
}

template <class T> bool sameBits(std::span<const T> a, std::span<const T> b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameCasts(const RenderVolume& v, const Camera& cam, const char* name, CastOptions o)
{
    for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
        o.traversal = t;
        CastOptions off = o;
        off.rayBounds = false;
        const HitBuffer a = castBuffer(v, cam, o), b = castBuffer(v, cam, off);
        ASSERT_GT(a.hitCount(), 0u) << name;
        ASSERT_TRUE(sameBits(a.offsets(), b.offsets())) << name;
        ASSERT_TRUE(sameBits(a.depth(), b.depth())) << name;
        ASSERT_TRUE(sameBits(a.intensity(), b.intensity())) << name;
        ASSERT_TRUE(sameBits(a.surfaceKind(), b.surfaceKind())) << name;
        o.depth = off.depth = o.hitCount = off.hitCount = true;
        const CastImage ia = castImage(v, cam, o), ib = castImage(v, cam, off);
        ASSERT_EQ(ia.colour.rgb, ib.colour.rgb) << name;
        ASSERT_TRUE(sameBits(std::span<const float>(ia.depth.data), std::span<const float>(ib.depth.data)))
            << name;
        ASSERT_EQ(ia.hitCount.data, ib.hitCount.data) << name;
        EXPECT_EQ(ia.stats.hits, ib.stats.hits) << name;
        o.depth = off.depth = o.hitCount = off.hitCount = false;
    }
}

TEST(RayBounds, EveryPixelsRangeHoldsEveryTransverseCubeOnItsRay)
{
    for (const char* spec : {"torus:res=48", "noise:seed=3,res=40"}) {
        const RenderVolume v(generated(spec), {spec[0] == 't' ? 0.0f : 0.5f});
        // Every cell size, whatever the image's size (cellFor gives 2 and 4).
        for (int cell : {1, 2, 4})
            for (const Case& c : cameras(v, 72)) expectBoundsHoldEveryCube(v, c.camera, c.name, cell);
    }
}

TEST(RayBounds, HoldOnAnObliqueShearedGrid)
{
    auto grid = generated("torus:res=40");
    makeOblique(*grid);
    const RenderVolume v(grid, {0.0f});
    for (int cell : {1, 4})
        for (const Case& c : cameras(v, 64)) expectBoundsHoldEveryCube(v, c.camera, c.name, cell);
}

// Axis-aligned but scaled unequally and mirrored in y: the exact nearest
// distance (the eye clamped to the box in index space, measured in world
// units) must hold where index and world lengths differ by 25-50x.
TEST(RayBounds, HoldOnAScaledMirroredGrid)
{
    auto grid = generated("torus:res=40");
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m(0, 0) = 0.02;
    m(1, 1) = -0.03;
    m(2, 2) = 0.04;
    m.setTranslation(openvdb::math::Vec3d(0.3, 0.5, -0.1));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
    const RenderVolume v(grid, {0.0f});
    for (int cell : {1, 4})
        for (const Case& c : cameras(v, 64)) expectBoundsHoldEveryCube(v, c.camera, c.name, cell);
    expectSameCasts(v, cameras(v, 48)[2].camera, "eye inside, mirrored", CastOptions{});
}

TEST(RayBounds, CastsWithAndWithoutThemAreBitIdentical)
{
    const RenderVolume two(generated("nested:res=40"), {0.0f, 0.05f});
    CastOptions o;
    o.caps = true;
    for (const Case& c : cameras(two, 48)) expectSameCasts(two, c.camera, c.name, o);
    // Culled pixels are written without tracing: they must show what a traced
    // ray without hits shows, under a cut with caps, opaque or translucent,
    // with a background no image starts with.
    o.background = Rgb8{40, 90, 200};
    o.cuts =
        CutSet({CutPlane{{20, 20, 20}, {0.3, 1, 0.2}}, CutPlane{{20, 20, 24}, {0, 0, 1}, CutMode::Carve}});
    o.looks = {SurfaceLook{{0.9f, 0.8f, 0.7f}, 0.5f}, SurfaceLook{{0.8f, 0.2f, 0.2f}, 0.6f}};
    for (bool translucent : {false, true}) {
        o.translucency = translucent;
        for (const Case& c : cameras(two, 48)) expectSameCasts(two, c.camera, c.name, o);
    }
    o = CastOptions{};

    auto grid = generated("noise:seed=5,res=32");
    makeOblique(*grid);
    const RenderVolume oblique(grid, {0.5f});
    for (const Case& c : cameras(oblique, 48)) expectSameCasts(oblique, c.camera, c.name, CastOptions{});
}

// The hard case of the traversals' closed box (clip.h): orthographic rays
// lying exactly in the domain's faces and lattice planes, the upper faces
// included, where the cubes on one side only are met.
TEST(RayBounds, HoldForRaysLyingInTheDomainsFaces)
{
    // Index = world: spacing 1 from the origin, voxels 0..15, cubes 0..14.
    const RenderVolume v(generated("noise:seed=3,res=16,bounds=0,15,spacing=1"), {0.5f});
    Camera along;
    along.projection = Projection::Orthographic;
    along.width = along.height = 32;
    along.viewWidth = 32;  // one pixel per voxel, pixel centres on integers
    along.target = {7.5, 7.5, 7.5};
    along.eye = {7.5, 7.5, 40.0};
    along.up = {0, 1, 0};
    Camera side = along;
    side.eye = {7.5, -30.0, 7.5};
    side.up = {0, 0, 1};
    for (const Camera& cam : {along, side}) {
        const RayGenerator gen(cam);
        const Ray r = gen.pixelRay(23, 8);  // x = 15: the upper face
        ASSERT_EQ(r.origin.x, 15.0);
        // Rays in that face do meet cubes (those below it), so the case is not vacuous.
        int met = 0;
        HierarchicalDda dda = v.hierarchical();
        for (int y = 0; y < cam.height; ++y)
            dda.traverse(indexRay(gen.pixelRay(23, y), v.worldToIndex()), [&](const CubeSpan&) {
                ++met;
                return false;
            });
        EXPECT_GT(met, 0);
        for (int cell : {1, 4}) expectBoundsHoldEveryCube(v, cam, "in the faces", cell);
        expectSameCasts(v, cam, "in the faces", CastOptions{});
    }
}

TEST(RayBounds, HoldOnALevelSetOfManyLeavesSplattedInParallel)
{
    initOpenVDB();
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(250.f, {0, 0, 0}, 1.f, 3.f);
    applyInside(*grid, "");
    const RenderVolume v(grid, {0.f});
    ASSERT_GT(v.occupiedBoxes().size(), RayBounds::kParallelBoxes);
    Camera cam = frameBox(Camera{}, v.worldBox(), {0.3, 0.2, 1.0});
    cam.width = 64;
    cam.height = 48;
    for (int cell : {1, 4}) expectBoundsHoldEveryCube(v, cam, "level set", cell);
    expectSameCasts(v, cam, "level set", CastOptions{});
}

// The cell size follows the image's width: finer at small sizes.
TEST(RayBounds, CellsAreFinerAtSmallSizes)
{
    const RenderVolume v(generated("torus:res=16"), {0.0f});
    Camera cam = frameBox(Camera{}, v.worldBox(), {0.3, 0.2, 1.0});
    cam.width = cam.height = 16;
    EXPECT_EQ(RayBounds(v, cam).cell(), 2);
    EXPECT_EQ(RayBounds(v, cam, 3).cell(), 2);  // a power of two
    EXPECT_EQ(RayBounds(v, cam, 4).cell(), 4);
    EXPECT_EQ(RayBounds::cellFor(64), 2);
    EXPECT_EQ(RayBounds::cellFor(300), 2);
    EXPECT_EQ(RayBounds::cellFor(639), 2);
    EXPECT_EQ(RayBounds::cellFor(640), 4);
    EXPECT_EQ(RayBounds::cellFor(1024), 4);
    EXPECT_EQ(RayBounds::cellFor(4096), 4);
}

TEST(RayBounds, AnEmptyVolumeCullsEveryRay)
{
    const RenderVolume v(generated("sphere:res=16"), {1e9f});  // no cube straddles
    Camera cam = frameBox(Camera{}, v.worldBox(), {0, 0, 1});
    cam.width = cam.height = 20;
    const RayBounds s(v, cam);
    EXPECT_EQ(s.emptyCells(), s.cellCount());
}

// The bounds are tight where it pays: a leaf that covers several cells is
// splatted as its occupied octants (leaf_octants.h), so on a surface sheet
// running diagonally through the leaves a ray starts nearer its first cube
// than any leaf box could let it, even one fitted to that ray alone.
TEST(RayBounds, StartRaysNearerTheSurfaceThanTheirLeafBoxes)
{
    initOpenVDB();
    // F = x + z (index = world), T = 16.5: the transverse cubes are the
    // sheet x + z in {15, 16}, which crosses each leaf it meets corner to
    // corner (z = 15 - x spans a leaf's 8 columns in one leaf row).
    auto grid = openvdb::FloatGrid::create(0.0f);
    auto acc = grid->getAccessor();
    for (int z = 0; z < 32; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) acc.setValue({x, y, z}, float(x + z));
    const RenderVolume v(grid, {16.5f});
    Camera cam;  // orthographic along +z, 8 pixels a voxel
    cam.projection = Projection::Orthographic;
    cam.width = 256;
    cam.height = 64;
    cam.viewWidth = 32;
    cam.target = {16, 16, 16};
    cam.eye = {16, 16, -40};
    cam.up = {0, 1, 0};
    const RayBounds bounds(v, cam);
    const RayGenerator gen(cam);
    HierarchicalDda dda = v.hierarchical();
    double slack = 0, leafSlack = 0;
    int traced = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const IndexRay ray = indexRay(gen.pixelRay(x, y), v.worldToIndex());
            double first = std::numeric_limits<double>::infinity();
            dda.traverse(ray, [&](const CubeSpan& s) {
                first = s.tIn;
                return false;
            });
            if (!(first < std::numeric_limits<double>::infinity())) continue;
            // The nearest entry into a leaf box this very ray passes through.
            double leafNear = std::numeric_limits<double>::infinity();
            for (const CubeBox& b : v.occupiedBoxes()) {
                double t0 = 0, t1 = std::numeric_limits<double>::infinity();
                for (int a = 0; a < 3; ++a) {
                    const double lo = b.lo[a], hi = b.hi[a] + 1.0, o = ray.origin[a], d = ray.dir[a];
                    if (d == 0) {
                        if (o < lo || o > hi) t1 = -1;
                        continue;
                    }
                    const double ta = (lo - o) / d, tb = (hi - o) / d;
                    t0 = std::max(t0, std::min(ta, tb));
                    t1 = std::min(t1, std::max(ta, tb));
                }
                if (t0 <= t1) leafNear = std::min(leafNear, t0);
            }
            ASSERT_LE(leafNear, first);
            ASSERT_LE(bounds.at(x, y).near, first);
            slack += first - bounds.at(x, y).near;
            leafSlack += first - leafNear;
            ++traced;
        }
    ASSERT_GT(traced, cam.width * cam.height / 2);
    // Leaf boxes leave 3.5 cubes on average in front of the sheet (0 to 7
    // across a leaf), octants 1.5, plus under a cube for the 4-pixel cells.
    EXPECT_LT(slack / traced, 0.75 * (leafSlack / traced))
        << "mean slack " << slack / traced << " cubes, leaf boxes' " << leafSlack / traced;
}

}  // namespace
}  // namespace isocut
