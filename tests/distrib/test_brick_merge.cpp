// Bricks cast apart and merged give one process's intersection buffer, bit for
// bit (issue 18): every offset, depth, intensity, normal, surface and crossing,
// and the dropped count under a per-ray cap. The reference is the whole
// volume's castBuffer; the bricks are built as their processes build them —
// each from a grid holding only the voxels its plan names (the rest cleared to
// background, as a clipped read leaves it). Cuts fall through the surface, on
// leaf faces and at odd offsets, along each axis; rays run oblique, along
// lattice edges exactly on a cut plane, and from inside the volume; all three
// finders (the linear one carries values from cube to cube across the cuts),
// both traversals, one and two surfaces, an integer-plateau field whose hits
// meet at cube faces.
#include "camera/camera.h"
#include "camera/framing.h"
#include "distrib/brick_merge.h"
#include "distrib/brick_plan.h"
#include "render/cast_buffer.h"
#include "render/density_cap_range.h"
#include "render/render_volume.h"
#include "render/scene_setup.h"
#include "scene/scene_file.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <map>
#include <numeric>
#include <random>

namespace isocut {
namespace {

// A generated field with world = index (spacing 1 at the origin), so a camera
// can put its rays exactly on lattice lines.
openvdb::FloatGrid::Ptr indexGrid(const char* spec)
{
    initOpenVDB();
    DenseVolume v = generate(parseGeneratorSpec(spec));
    v.spacing = {1, 1, 1};
    v.origin = {0, 0, 0};
    return makeDensityGrid(v);
}

// Values in {0, 1, 2}: with T = 1 the surface passes through lattice points
// and runs along faces (the robustness suite's plateau class).
openvdb::FloatGrid::Ptr plateauGrid(int n)
{
    initOpenVDB();
    DenseVolume v;
    v.dims = {n, n + 3, n - 2};
    v.values.resize(v.voxelCount());
    std::mt19937 rng(7);
    for (float& x : v.values) x = float(rng() % 3);
    return makeDensityGrid(v);
}

CubeBox cubeBoxOf(const RenderVolume& v)
{
    return v.cubeBox();
}

// Slabs along axis cut at `cuts`; the other axes whole.
BrickPlan slabPlan(const CubeBox& cubes, int axis, std::vector<int> cuts)
{
    BrickPlan p = evenBricks(cubes, axis, 1);
    p.cuts[std::size_t(axis)] = std::move(cuts);
    return p;
}

// The brick's grid as its process holds it: only `voxels`, the rest background.
openvdb::FloatGrid::Ptr clipped(const openvdb::FloatGrid& full, const openvdb::CoordBBox& voxels)
{
    openvdb::FloatGrid::Ptr g = full.deepCopy();
    if (voxels.empty())
        g->clear();
    else
        g->clip(voxels);
    return g;
}

template <class T> bool same(const std::vector<T>& a, const std::vector<T>& b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameBuffers(const HitBuffer& a, const HitBuffer& b, const std::string& what)
{
    ASSERT_EQ(a.width(), b.width()) << what;
    ASSERT_EQ(a.height(), b.height()) << what;
    EXPECT_TRUE(a.layout() == b.layout()) << what;
    EXPECT_EQ(a.hitCount(), b.hitCount()) << what;
    EXPECT_EQ(a.droppedHits(), b.droppedHits()) << what;
    EXPECT_EQ(a.maxHitsPerRay(), b.maxHitsPerRay()) << what;
    const HitChannels &x = a.channels(), &y = b.channels();
    EXPECT_TRUE(same(x.offsets, y.offsets)) << what << ": offsets";
    EXPECT_TRUE(same(x.depth, y.depth)) << what << ": depths";
    EXPECT_TRUE(same(x.intensity, y.intensity)) << what << ": intensities";
    EXPECT_TRUE(same(x.normal, y.normal)) << what << ": normals";
    EXPECT_TRUE(same(x.surfaceKind, y.surfaceKind)) << what << ": surfaces and crossings";
    EXPECT_TRUE(same(x.texture, y.texture)) << what << ": texture";
}

// Casts the bricks of plan and merges them; the whole volume's buffer is the reference.
void expectMergedEqualsWhole(const openvdb::FloatGrid::Ptr& grid, const std::vector<float>& Ts,
                             const BrickPlan& plan, const Camera& cam, CastOptions o, const std::string& what)
{
    const RenderVolume whole(grid, Ts);
    const HitBuffer reference = castBuffer(whole, cam, o);
    ASSERT_GT(reference.hitCount(), 0u) << what;
    checkPlan(plan, cubeBoxOf(whole));
    const openvdb::CoordBBox domain = grid->evalActiveVoxelBoundingBox();
    CastOptions part = o;
    part.maxHitsPerRay = 0;  // the cap applies after the merge
    std::vector<HitBuffer> parts;
    std::uint64_t partHits = 0;
    for (int b = 0; b < plan.count(); ++b) {
        const BrickRegion region{domain, plan.owned(b, whole.cubeBox())};
        const RenderVolume brick(clipped(*grid, plan.voxels(b, domain)), Ts, region);
        parts.push_back(castBuffer(brick, cam, part));
        partHits += parts.back().hitCount();
        if (brick.memory().flatBits > 0) {
            // A flat brick's bits cover its own cubes (those its voxels hold
            // all eight corners of), not the whole domain's box.
            const CubeBox bits = brick.flatBox();
            const openvdb::CoordBBox voxels = plan.voxels(b, domain);
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(bits.lo[a], voxels.min()[a]) << what << ", brick " << b;
                EXPECT_LE(bits.hi[a], voxels.max()[a] - 1) << what << ", brick " << b;
            }
            EXPECT_LE(brick.flatBitsBytes(), whole.flatBitsBytes()) << what << ", brick " << b;
        }
    }
    const HitBuffer merged =
        mergeBricks(parts, raySigns(whole, cam, 0, cam.height), brickOrders(plan), o.maxHitsPerRay);
    expectSameBuffers(merged, reference, what);
    if (o.maxHitsPerRay == 0) {
        EXPECT_EQ(partHits, reference.hitCount()) << what << ": a hit reported twice";
    }
}

std::vector<Camera> cameras(const RenderVolume& v, int size)
{
    const auto& o = v.samples().origin();
    const auto& d = v.samples().dims();
    const glm::dvec3 lo(o[0], o[1], o[2]), hi(o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1);
    const glm::dvec3 mid = (lo + hi) * 0.5;
    std::vector<Camera> out;
    Camera oblique;
    oblique.eye = mid + glm::dvec3(1.7, 1.1, 1.3) * (hi.x - lo.x + 4.0);
    oblique.target = mid;
    oblique.up = {0, 0, 1};
    oblique.fovYDegrees = 40;
    oblique.width = oblique.height = size;
    out.push_back(oblique);
    Camera inside = oblique;  // from within the volume, rays in both directions along every axis
    inside.eye = mid + glm::dvec3(0.3, -0.2, 0.45);
    inside.target = mid + glm::dvec3(2, 1, -1.5);
    inside.fovYDegrees = 100;
    out.push_back(inside);
    // Orthographic along -x with pixel centres on integer y and z: every ray
    // runs along a lattice edge, some exactly in a cut plane.
    Camera edges;
    edges.projection = Projection::Orthographic;
    edges.width = int(d[1]);
    edges.height = int(d[2]);
    edges.viewWidth = double(d[1]);
    edges.target = {mid.x, lo.y + d[1] * 0.5 - 0.5, lo.z + d[2] * 0.5 - 0.5};
    edges.eye = edges.target + glm::dvec3(3.0 * d[0], 0, 0);
    edges.up = {0, 0, 1};
    out.push_back(edges);
    return out;
}

TEST(BrickMerge, EveryFinderTraversalAndCutGivesTheWholeBuffer)
{
    const auto grid = indexGrid("torus:res=40");
    const std::vector<float> Ts{float(parseGeneratorSpec("torus:res=40").threshold)};
    const RenderVolume whole(grid, Ts);
    const CubeBox cubes = whole.cubeBox();
    for (const char* finder : {"linear", "exact", "sampled:4"})
        for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical})
            for (int axis = 0; axis < 3; ++axis) {
                // Through the surface at odd offsets, on a leaf face, one thin brick.
                const int lo = cubes.lo[std::size_t(axis)], hi = cubes.hi[std::size_t(axis)] + 1;
                const std::vector<std::vector<int>> cutSets{
                    {lo, hi}, {lo, 16, hi}, {lo, 7, 13, 21, hi}, {lo, 8, 9, 24, 31, hi}};
                for (const auto& cuts : cutSets) {
                    const BrickPlan plan = slabPlan(cubes, axis, cuts);
                    CastOptions o;
                    o.finder = HitFinder::parse(finder);
                    o.traversal = t;
                    int k = 0;
                    for (const Camera& cam : cameras(whole, 24))
                        expectMergedEqualsWhole(grid, Ts, plan, cam, o,
                                                std::string(finder) + " axis " + std::to_string(axis) +
                                                    " bricks " + std::to_string(plan.count()) + " camera " +
                                                    std::to_string(k++));
                }
            }
}

TEST(BrickMerge, TwoSurfacesCapsNormalsAndACapAfterTheMerge)
{
    const auto grid = indexGrid("nested:res=36");
    const std::vector<float> Ts{0.0f, 0.04f};
    const RenderVolume whole(grid, Ts);
    const CubeBox cubes = whole.cubeBox();
    // Five bricks, and one (a single rank: its buffer is the merge unless the cap cuts it).
    for (const BrickPlan& plan : {slabPlan(cubes, 2, {cubes.lo[2], 5, 11, 18, 27, cubes.hi[2] + 1}),
                                  slabPlan(cubes, 2, {cubes.lo[2], cubes.hi[2] + 1})})
        for (int cap : {0, 1, 3}) {
            CastOptions o;
            o.finder = HitFinder::parse("linear");
            o.caps = true;
            o.relight = true;
            o.maxHitsPerRay = cap;
            int k = 0;
            for (const Camera& cam : cameras(whole, 28))
                expectMergedEqualsWhole(grid, Ts, plan, cam, o,
                                        std::to_string(plan.count()) + " bricks, two surfaces, cap " +
                                            std::to_string(cap) + " camera " + std::to_string(k++));
        }
}

TEST(BrickMerge, PlateauFieldWithHitsOnFaces)
{
    const auto grid = plateauGrid(20);
    const std::vector<float> Ts{1.0f};
    const RenderVolume whole(grid, Ts);
    const CubeBox cubes = whole.cubeBox();
    for (const char* finder : {"linear", "exact"})
        for (int axis = 0; axis < 3; ++axis) {
            const BrickPlan plan = slabPlan(
                cubes, axis, {cubes.lo[std::size_t(axis)], 3, 4, 9, 16, cubes.hi[std::size_t(axis)] + 1});
            CastOptions o;
            o.finder = HitFinder::parse(finder);
            o.caps = true;
            int k = 0;
            for (const Camera& cam : cameras(whole, 20))
                expectMergedEqualsWhole(grid, Ts, plan, cam, o,
                                        std::string("plateau ") + finder + " axis " + std::to_string(axis) +
                                            " camera " + std::to_string(k++));
        }
}

// Bricks cut along two and three axes: the rays cross cut planes in every
// order, and the lattice-edge camera's rays run along the lines where four
// bricks meet.
TEST(BrickMerge, GridsOfBricksGiveTheWholeBuffer)
{
    const auto torus = indexGrid("torus:res=40");
    const std::vector<float> torusT{float(parseGeneratorSpec("torus:res=40").threshold)};
    const auto nested = indexGrid("nested:res=36");
    const std::vector<float> nestedT{0.0f, 0.04f};
    const auto plateau = plateauGrid(20);
    const std::vector<float> plateauT{1.0f};
    struct Case {
        const openvdb::FloatGrid::Ptr* grid;
        const std::vector<float>* Ts;
        std::array<std::vector<int>, 3> inner;  // the cuts inside the box, per axis
    };
    const std::vector<Case> cases{
        {&torus, &torusT, {{{16}, {13}, {}}}},             // 2x2x1, through the surface
        {&torus, &torusT, {{{7, 21}, {20}, {9}}}},         // 3x2x2 at odd offsets
        {&torus, &torusT, {{{16}, {16}, {16, 24}}}},       // leaf faces, 2x2x3
        {&nested, &nestedT, {{{11}, {18, 19}, {5, 27}}}},  // two surfaces, a one-layer brick
        {&plateau, &plateauT, {{{4}, {3, 9}, {9}}}},       // hits on faces
    };
    int c = 0;
    for (const Case& k : cases) {
        const RenderVolume whole(*k.grid, *k.Ts);
        const CubeBox cubes = whole.cubeBox();
        BrickPlan plan;
        for (std::size_t a = 0; a < 3; ++a) {
            plan.cuts[a] = {cubes.lo[a]};
            for (int x : k.inner[a]) plan.cuts[a].push_back(x);
            plan.cuts[a].push_back(cubes.hi[a] + 1);
        }
        ASSERT_GE(
            std::count_if(plan.cuts.begin(), plan.cuts.end(), [](const auto& c) { return c.size() > 2; }), 2);
        for (const char* finder : {"linear", "exact"})
            for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
                CastOptions o;
                o.finder = HitFinder::parse(finder);
                o.traversal = t;
                o.caps = true;
                o.maxHitsPerRay = c == 3 ? 2 : 0;
                int cam = 0;
                for (const Camera& camera : cameras(whole, 24))
                    expectMergedEqualsWhole(*k.grid, *k.Ts, plan, camera, o,
                                            "case " + std::to_string(c) + " " + finder + " " +
                                                std::to_string(plan.count()) + " bricks camera " +
                                                std::to_string(cam++));
            }
        ++c;
    }
}

// The order brickOrders gives against each ray's own entries into the
// bricks' boxes, found by the slab test in double precision: every brick a
// ray passes through comes in the order of its entry.
TEST(BrickPlan, OrdersFollowEveryRayThroughAGrid)
{
    const CubeBox cubes{{-5, 0, 3}, {40, 29, 20}};
    BrickPlan plan;
    plan.cuts = {std::vector<int>{-5, 4, 17, 41}, std::vector<int>{0, 12, 30},
                 std::vector<int>{3, 8, 15, 21}};
    ASSERT_NO_THROW(checkPlan(plan, cubes));
    ASSERT_EQ(plan.count(), 18);
    const auto orders = brickOrders(plan);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-20, 60), dir(-1, 1);
    int checked = 0, crossings = 0;
    for (int n = 0; n < 20000; ++n) {
        const std::array<double, 3> o{pos(rng), pos(rng), pos(rng)};
        std::array<double, 3> d{dir(rng), dir(rng), dir(rng)};
        if (n % 4 == 1) d[std::size_t(n % 3)] = 0;  // a ray with no component on an axis
        std::vector<std::pair<double, int>> entries;
        for (int b = 0; b < plan.count(); ++b) {
            const CubeBox box = plan.owned(b, cubes);
            double t0 = -1e30, t1 = 1e30;
            for (std::size_t a = 0; a < 3; ++a) {
                const double lo = box.lo[a], hi = box.hi[a] + 1.0;
                if (d[a] == 0) {
                    if (o[a] < lo || o[a] >= hi) t1 = -1e31;
                    continue;
                }
                double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            if (t0 < t1) entries.push_back({t0, b});
        }
        std::sort(entries.begin(), entries.end());
        const int pattern = (d[0] < 0 ? 1 : 0) | (d[1] < 0 ? 2 : 0) | (d[2] < 0 ? 4 : 0);
        const std::vector<int>& order = orders[std::size_t(pattern)];
        std::vector<int> rank(order.size());
        for (std::size_t i = 0; i < order.size(); ++i) rank[std::size_t(order[i])] = int(i);
        for (std::size_t i = 1; i < entries.size(); ++i)
            ASSERT_LT(rank[std::size_t(entries[i - 1].second)], rank[std::size_t(entries[i].second)])
                << "ray " << n << ": brick " << entries[i - 1].second << " then " << entries[i].second;
        crossings += int(entries.size() > 1 ? entries.size() - 1 : 0);
        ++checked;
    }
    EXPECT_GT(crossings, 5000);
    EXPECT_EQ(checked, 20000);
}

TEST(BrickPlan, GridShapeHasTheSmallestCutFaces)
{
    const CubeBox head{{0, 0, 0}, {254, 254, 111}};  // CThead's cubes
    EXPECT_EQ(gridShape(head, 8), (std::array<int, 3>{2, 4, 1}));
    EXPECT_EQ(gridShape(head, 4), (std::array<int, 3>{2, 2, 1}));
    EXPECT_EQ(gridShape(head, 3), (std::array<int, 3>{1, 3, 1}));  // prime: the slab across y (z, x after)
    EXPECT_EQ(gridShape(head, 1), (std::array<int, 3>{1, 1, 1}));
    const CubeBox cube{{0, 0, 0}, {99, 99, 99}};
    EXPECT_EQ(gridShape(cube, 8), (std::array<int, 3>{2, 2, 2}));
    EXPECT_EQ(gridShape(cube, 2), (std::array<int, 3>{1, 1, 2}));  // z on ties, as longestAxis
    EXPECT_EQ(gridShape(CubeBox{{0, 0, 0}, {9, 199, 9}}, 4), (std::array<int, 3>{1, 4, 1}));
    for (int n = 1; n <= 12; ++n) {
        const std::array<int, 3> g = gridShape(head, n);
        EXPECT_EQ(g[0] * g[1] * g[2], n);
        EXPECT_EQ(evenBricks(head, g).count(), n);
    }
    EXPECT_EQ(parseBrickShape("grid"), BrickShape::Grid);
    EXPECT_STREQ(brickShapeName(parseBrickShape("slab")), "slab");
    EXPECT_THROW(parseBrickShape("cubes"), Error);
    EXPECT_THROW(gridShape(head, 0), Error);
}

TEST(BrickMerge, BrickScenesReadOnlyTheirVoxelsAndMergeToTheScene)
{
    // The path the processes take: prepareBrickScene reads the brick's voxels
    // (a generated volume is cropped) and frames the camera on the whole.
    Scene scene;
    scene.volume.generate = "hydrogen:res=48";
    scene.camera.width = scene.camera.height = 40;
    const PreparedScene one = prepareScene(scene);
    const HitBuffer reference = castBuffer(*one.volume, one.camera, one.cast);
    const openvdb::CoordBBox domain = sceneVolumeDomain(scene);
    EXPECT_EQ(domain, one.volume->density().evalActiveVoxelBoundingBox());
    const std::vector<std::uint64_t> weights = layerWeights(*one.volume, one.volume->cubeBox(), 2);
    {  // against a count of the mask's cubes one by one
        const CubeBox& c = one.volume->cubeBox();
        std::vector<std::uint64_t> counted(std::size_t(c.hi[2] - c.lo[2] + 1), 0);
        for (auto it = one.volume->unionMask().tree().cbeginValueOn(); it; ++it) {
            openvdb::CoordBBox b;
            it.getBoundingBox(b);
            for (auto v = b.begin(); v; ++v) ++counted[std::size_t((*v).z() - c.lo[2])];
        }
        EXPECT_EQ(weights, counted);
    }
    const BrickPlan plan = balancedBricks(one.volume->cubeBox(), 2, weights, 3);
    std::vector<HitBuffer> parts;
    for (int b = 0; b < plan.count(); ++b) {
        const PreparedScene p = prepareBrickScene(
            scene, BrickRegion{domain, plan.owned(b, one.volume->cubeBox())}, plan.voxels(b, domain));
        EXPECT_EQ(p.camera, one.camera);
        const openvdb::CoordBBox held = p.volume->density().evalActiveVoxelBoundingBox();
        EXPECT_LE(held.dim().z(), plan.voxels(b, domain).dim().z() + 7) << "brick " << b << " read too much";
        parts.push_back(castBuffer(*p.volume, p.camera, p.cast));
    }
    const HitBuffer merged = mergeBricks(parts, raySigns(*one.volume, one.camera, 0, one.camera.height),
                                         brickOrders(plan), one.cast.maxHitsPerRay);
    expectSameBuffers(merged, reference, "hydrogen bricks");
}

TEST(BrickPlan, BalancedCutsFallMidLeafAndShareTheWeight)
{
    const CubeBox cubes{{0, 0, 0}, {9, 9, 99}};
    std::vector<std::uint64_t> w(100, 0);
    for (int z = 40; z < 80; ++z) w[std::size_t(z)] = 10;  // all the weight in 40..79
    const BrickPlan p = balancedBricks(cubes, 2, w, 4);
    ASSERT_EQ(p.count(), 4);
    EXPECT_EQ(p.cuts[2].front(), 0);
    EXPECT_EQ(p.cuts[2].back(), 100);
    for (int b = 1; b < 4; ++b) EXPECT_EQ(p.cuts[2][std::size_t(b)] % 8, 4) << b;
    EXPECT_EQ(p.cuts[2][1], 52);  // 100 of 400 lie below 50: the nearest mid-leaf is 52 (120) vs 44 (40)
    EXPECT_EQ(p.cuts[2][2], 60);  // 200 below 60 exactly
    EXPECT_EQ(p.cuts[2][3], 68);  // 280 below 68 against 360 below 76
    EXPECT_NO_THROW(checkPlan(p, cubes));
    // All the weight in one layer: still no idle rank while places to cut remain.
    std::vector<std::uint64_t> one(100, 0);
    one[50] = 1000;
    const BrickPlan q = balancedBricks(cubes, 2, one, 3);
    for (int b = 0; b < 3; ++b) EXPECT_LT(q.cuts[2][std::size_t(b)], q.cuts[2][std::size_t(b) + 1]) << b;
    // More bricks than places to cut (one, at 4): the last ones stay empty.
    const BrickPlan thin =
        balancedBricks(CubeBox{{0, 0, 0}, {9, 9, 9}}, 2, std::vector<std::uint64_t>(10, 1), 4);
    EXPECT_EQ(thin.cuts[2], (std::vector<int>{0, 4, 10, 10, 10}));
    // Negative coordinates (a level set's) cut mid-leaf too.
    const BrickPlan neg =
        balancedBricks(CubeBox{{0, 0, -20}, {9, 9, 19}}, 2, std::vector<std::uint64_t>(40, 1), 2);
    EXPECT_EQ(neg.cuts[2], (std::vector<int>{-20, -4, 20}));
    EXPECT_THROW(checkPlan(slabPlan(cubes, 2, {1, 100}), cubes), Error);
    EXPECT_THROW(balancedBricks(cubes, 2, std::vector<std::uint64_t>(3, 1), 2), Error);
    // The voxels a brick reads: one below its first cube, two above its last.
    const openvdb::CoordBBox domain(openvdb::Coord(0), openvdb::Coord(10, 10, 100));
    EXPECT_EQ(p.voxels(1, domain), openvdb::CoordBBox(openvdb::Coord(0, 0, 51), openvdb::Coord(10, 10, 61)));
    EXPECT_EQ(p.voxels(0, domain).min().z(), 0);
    EXPECT_EQ(p.voxels(3, domain).max().z(), 100);
}

// The memory weights against a count of the leaves' voxels one by one, and
// summed over bricks (each counting its own cubes' layers only) the whole's.
TEST(BrickPlan, MemoryWeightsCountEachLeafVoxelOnceOverTheBricks)
{
    Scene scene;
    scene.volume.generate = "hydrogen:res=48";
    const PreparedScene one = prepareScene(scene);
    const CubeBox& cubes = one.volume->cubeBox();
    const std::vector<std::uint64_t> w = layerWeights(*one.volume, cubes, 2, BrickBalance::Memory);
    std::vector<std::uint64_t> counted(w.size(), 0);
    for (auto leaf = one.volume->density().tree().cbeginLeaf(); leaf; ++leaf)
        for (auto v = leaf->cbeginValueAll(); v; ++v) {
            const int z = v.getCoord().z();
            if (z >= cubes.lo[2] && z <= cubes.hi[2]) ++counted[std::size_t(z - cubes.lo[2])];
        }
    EXPECT_EQ(w, counted);
    EXPECT_GT(std::accumulate(w.begin(), w.end(), std::uint64_t(0)), 0u);
    EXPECT_NE(w, layerWeights(*one.volume, cubes, 2, BrickBalance::Work));

    const openvdb::CoordBBox domain = sceneVolumeDomain(scene);
    const BrickPlan plan = evenBricks(cubes, 2, 3);
    std::vector<std::uint64_t> sum(w.size(), 0);
    for (int b = 0; b < plan.count(); ++b) {
        const PreparedScene p =
            prepareBrickScene(scene, BrickRegion{domain, plan.owned(b, cubes)}, plan.voxels(b, domain));
        const std::vector<std::uint64_t> part = layerWeights(*p.volume, cubes, 2, BrickBalance::Memory);
        for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += part[i];
    }
    EXPECT_EQ(sum, w);
    // Over a grid of bricks, whose ghosts and mid-leaf cuts put a leaf in
    // several bricks across the other axes: each axis's sums, of both
    // weights, are still the whole's.
    BrickPlan grid = evenBricks(cubes, {2, 3, 2});
    grid.cuts[0][1] = 20;  // mid-leaf
    grid.cuts[1][1] = 17;
    for (BrickBalance balance : {BrickBalance::Memory, BrickBalance::Work})
        for (int a = 0; a < 3; ++a) {
            const std::vector<std::uint64_t> want = layerWeights(*one.volume, cubes, a, balance);
            std::vector<std::uint64_t> got(want.size(), 0);
            for (int b = 0; b < grid.count(); ++b) {
                const PreparedScene p = prepareBrickScene(scene, BrickRegion{domain, grid.owned(b, cubes)},
                                                          grid.voxels(b, domain));
                const std::vector<std::uint64_t> part = layerWeights(*p.volume, cubes, a, balance);
                for (std::size_t i = 0; i < got.size(); ++i) got[i] += part[i];
            }
            EXPECT_EQ(got, want) << brickBalanceName(balance) << " along "
                                 << "xyz"[a];
        }
    EXPECT_EQ(parseBrickBalance("memory"), BrickBalance::Memory);
    EXPECT_STREQ(brickBalanceName(parseBrickBalance("work")), "work");
    EXPECT_THROW(parseBrickBalance("voxels"), Error);
}

// The voxels the bricks answer for partition the domain, the top faces
// included, whatever the plan: a grid, more slabs than layers (empty runs
// between), an empty last run (whose clipped box ends at the top cube); each
// lies within what its brick reads, and brickOf names the brick owning each
// cube.
TEST(BrickPlan, OwnedVoxelsPartitionTheDomain)
{
    const openvdb::CoordBBox domain(openvdb::Coord(-3, 2, 5), openvdb::Coord(20, 17, 30));
    const openvdb::CoordBBox c = cubesOf(domain);
    const CubeBox cubes{{c.min().x(), c.min().y(), c.min().z()}, {c.max().x(), c.max().y(), c.max().z()}};
    BrickPlan odd = evenBricks(cubes, {3, 2, 1});
    odd.cuts[0] = {-3, 5, 20, 20};  // the last run empty
    odd.cuts[1] = {2, 3, 17};       // a run of one layer
    for (const BrickPlan& plan : {evenBricks(cubes, {2, 3, 2}), evenBricks(cubes, 0, 30), odd}) {
        checkPlan(plan, cubes);
        std::map<std::array<int, 3>, int> owners;
        for (int b = 0; b < plan.count(); ++b) {
            const openvdb::CoordBBox own = plan.ownedVoxels(b, domain);
            if (own.empty()) {
                EXPECT_TRUE(plan.owned(b, cubes).empty()) << "brick " << b;
                continue;
            }
            EXPECT_TRUE(plan.voxels(b, domain).isInside(own)) << "brick " << b;
            for (int x = own.min().x(); x <= own.max().x(); ++x)
                for (int y = own.min().y(); y <= own.max().y(); ++y)
                    for (int z = own.min().z(); z <= own.max().z(); ++z) ++owners[{x, y, z}];
        }
        EXPECT_EQ(owners.size(), std::size_t(domain.volume()));
        for (const auto& [v, n] : owners) {
            EXPECT_TRUE(domain.isInside(openvdb::Coord(v[0], v[1], v[2])));
            EXPECT_EQ(n, 1) << v[0] << "," << v[1] << "," << v[2];
        }
        for (int x = cubes.lo[0]; x <= cubes.hi[0]; ++x)
            for (int y = cubes.lo[1]; y <= cubes.hi[1]; ++y)
                for (int z = cubes.lo[2]; z <= cubes.hi[2]; ++z)
                    EXPECT_TRUE(plan.owned(plan.brickOf({x, y, z}), cubes).contains({x, y, z}));
    }
}

// What the ranks of mpirun do for the density caps' range, without MPI:
// each brick, built as its rank builds it (only its voxels read), counts its
// owned voxels; merged, the counts are the whole volume's multiset and give
// its range (a lattice of stride 2 here, cuts mid-leaf and at odd offsets).
TEST(BrickPlan, BricksCountTheWholeVolumesDensityCapRange)
{
    Scene scene;
    scene.volume.generate = "nested:res=112,centre=0.013,-0.021,0.007";
    scene.surfaces.assign(1, SurfaceSpec{});
    scene.surfaces[0].threshold = 0.02;
    const PreparedScene one = prepareScene(scene);
    ASSERT_EQ(one.volume->surfaces().front().threshold, 0.02f);
    const CubeBox& cubes = one.volume->cubeBox();
    const openvdb::CoordBBox domain = sceneVolumeDomain(scene);
    const VoxelBounds whole{{domain.min().x(), domain.min().y(), domain.min().z()},
                            {domain.max().x(), domain.max().y(), domain.max().z()}};
    ASSERT_EQ(capLattice(whole).stride, 2);
    const std::vector<WeightedValue> want = densityCapValues(*one.volume, whole);
    ASSERT_GT(want.size(), 1000u);
    BrickPlan grid = evenBricks(cubes, {2, 2, 3});
    grid.cuts[0][1] = 52;  // mid-leaf
    grid.cuts[2][1] = 37;  // odd
    std::vector<WeightedValue> parts;
    for (int b = 0; b < grid.count(); ++b) {
        const PreparedScene p =
            prepareBrickScene(scene, BrickRegion{domain, grid.owned(b, cubes)}, grid.voxels(b, domain));
        const openvdb::CoordBBox own = grid.ownedVoxels(b, domain);
        const std::vector<WeightedValue> part =
            densityCapValues(*p.volume, VoxelBounds{{own.min().x(), own.min().y(), own.min().z()},
                                                    {own.max().x(), own.max().y(), own.max().z()}});
        parts.insert(parts.end(), part.begin(), part.end());
    }
    const std::vector<WeightedValue> merged = mergeCapValues(parts);
    ASSERT_EQ(merged.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint32_t>(merged[i].value), std::bit_cast<std::uint32_t>(want[i].value));
        EXPECT_EQ(merged[i].weight, want[i].weight);
    }
    EXPECT_EQ(densityCapRangeOf(merged, 0.02f), one.volume->densityCapRange());
}

// A cut mid-leaf makes the bricks on its two sides hold one layer of leaves
// in common; a cut on a leaf face made them hold two.
TEST(BrickPlan, EachMidLeafCutHoldsOneLayerOfLeavesTwice)
{
    Scene scene;
    scene.volume.generate = "hydrogen:res=64";
    const PreparedScene one = prepareScene(scene);
    const CubeBox& cubes = one.volume->cubeBox();
    const openvdb::CoordBBox domain = sceneVolumeDomain(scene);
    std::map<int, std::size_t> perLayer;
    for (auto leaf = one.volume->density().tree().cbeginLeaf(); leaf; ++leaf) ++perLayer[leaf->origin().z()];
    std::size_t widest = 0;
    for (const auto& [z, n] : perLayer) widest = std::max(widest, n);
    const std::size_t whole = one.volume->density().tree().leafCount();
    const auto held = [&](const BrickPlan& plan) {
        std::size_t n = 0;
        for (int b = 0; b < plan.count(); ++b)
            n += prepareBrickScene(scene, BrickRegion{domain, plan.owned(b, cubes)}, plan.voxels(b, domain))
                     .volume->density()
                     .tree()
                     .leafCount();
        return n;
    };
    const BrickPlan mid =
        balancedBricks(cubes, 2, layerWeights(*one.volume, cubes, 2, BrickBalance::Memory), 4);
    ASSERT_EQ(mid.count(), 4);
    for (int b = 1; b < 4; ++b) ASSERT_EQ(mid.cuts[2][std::size_t(b)] % 8, 4) << b;
    EXPECT_LE(held(mid), whole + 3 * widest);
    const BrickPlan faces = slabPlan(cubes, 2, {cubes.lo[2], 16, 32, 48, cubes.hi[2] + 1});
    EXPECT_GT(held(faces), whole + 3 * widest);
}

TEST(BrickMerge, PackAndRowsRoundTrip)
{
    const auto grid = indexGrid("torus:res=24");
    const RenderVolume v(grid, {float(parseGeneratorSpec("torus:res=24").threshold)});
    CastOptions o;
    o.relight = true;
    o.caps = true;
    const HitBuffer b = castBuffer(v, cameras(v, 17).front(), o);
    expectSameBuffers(unpackBuffer(packBuffer(b)), b, "pack");
    const std::vector<HitBuffer> bands{bufferRows(b, 0, 5), bufferRows(b, 5, 5), bufferRows(b, 5, 17)};
    expectSameBuffers(stackRows(bands), b, "rows");
    std::vector<std::uint8_t> bytes = packBuffer(b);
    bytes.pop_back();
    EXPECT_THROW(unpackBuffer(bytes), Error);
}

// A rank extracts its band of rows from its merged band alone: each band's
// image is those rows of the whole image, colour and depth bit for bit, on
// every path of the extraction (the plain rows, caps on one group of keep
// planes, per-surface groups with a carved region, translucency, relighting).
TEST(BrickMerge, BandsExtractTheWholeImagesRows)
{
    const auto grid = indexGrid("nested:res=36");
    const std::vector<float> Ts{0.0f, 0.04f};
    const RenderVolume v(grid, Ts);
    const glm::dvec3 c = (v.worldBox().lo + v.worldBox().hi) * 0.5;
    CutPlane carve{c + glm::dvec3(0.1, 0.2, 0), glm::dvec3(-1, 0.3, 0.2), CutMode::Carve, 1};
    CutPlane carve2{c, glm::dvec3(0.2, -1, 0.1), CutMode::Carve, 1};
    CutPlane outerOnly{c, glm::dvec3(0.3, 0.1, 1), CutMode::Keep, 0, SurfaceMask(1)};
    const std::vector<std::pair<const char*, CutSet>> cutSets{
        {"uncut", CutSet()},
        {"a wedge of two keep planes",
         CutSet({CutPlane{c, glm::dvec3(1, 0.2, -0.4)}, CutPlane{c, glm::dvec3(-0.3, 1, 0.2)}})},
        {"groups and a carved region", CutSet({outerOnly, carve, carve2})}};
    // Plain colours; caps alone (their own row path with one keep plane);
    // caps and translucency; caps and relighting.
    for (int effects = 0; effects < 4; ++effects) {
        CastOptions o;
        o.caps = effects >= 1;
        o.translucency = effects == 2;
        o.relight = effects == 3;
        o.depth = true;
        const ExtractSettings settings(v, o);
        for (const Camera& cam : cameras(v, 23)) {
            const HitBuffer whole = castBuffer(v, cam, o);
            for (const auto& [what, cuts] : cutSets) {
                SCOPED_TRACE(::testing::Message() << what << ", effects " << effects);
                CutImage full;
                extractImage(whole, cam, cuts, settings, full);
                for (const auto& [y0, y1] :
                     {std::pair{0, 5}, std::pair{5, 5}, std::pair{5, 17}, std::pair{17, 23}}) {
                    CutImage band;
                    extractImageRows(bufferRows(whole, y0, y1), y0, cam, cuts, settings, band);
                    ASSERT_EQ(band.colour.height, y1 - y0);
                    if (y1 == y0) continue;  // an empty band: nothing to compare (and no pixel to point at)
                    const std::size_t w = std::size_t(cam.width);
                    EXPECT_EQ(std::memcmp(band.colour.pixel(0, 0), full.colour.pixel(0, y0),
                                          w * 3 * std::size_t(y1 - y0)),
                              0)
                        << "rows " << y0 << ".." << y1;
                    EXPECT_EQ(std::memcmp(&band.depth.at(0, 0), &full.depth.at(0, y0),
                                          w * sizeof(float) * std::size_t(y1 - y0)),
                              0)
                        << "rows " << y0 << ".." << y1;
                }
            }
        }
    }
    // A band that runs past the view's last row.
    const Camera cam = cameras(v, 23).front();
    const CastOptions plain;
    const HitBuffer tail = bufferRows(castBuffer(v, cam, plain), 10, 23);
    CutImage out;
    EXPECT_THROW(extractImageRows(tail, 11, cam, CutSet(), ExtractSettings(v, plain), out), Error);
}

// Buffers past 2^32 hits keep 32-bit offsets that wrap (hit_buffer.h). The
// same hits with offsets that wrap inside the buffer (started just below 2^32)
// must split into rows, stack, pack and merge to the buffers the plain
// offsets give.
TEST(BrickMerge, OffsetsThatWrapPast32BitsMergeAndTravelTheSame)
{
    const auto grid = indexGrid("torus:res=24");
    const RenderVolume v(grid, {float(parseGeneratorSpec("torus:res=24").threshold)});
    CastOptions o;
    o.caps = true;
    const HitBuffer b = castBuffer(v, cameras(v, 17).front(), o);
    auto wrapped = [](const HitBuffer& x, std::uint32_t origin) {
        HitChannels c = x.channels();
        for (std::uint32_t& off : c.offsets) off += origin;
        return HitBuffer(x.width(), x.height(), x.layout(), std::move(c), x.droppedHits(), x.maxHitsPerRay());
    };
    const HitBuffer w = wrapped(b, 0u - std::uint32_t(b.hitCount() / 3));
    ASSERT_TRUE(w.wide());
    // Rows and packing give buffers from origin 0: the plain ones.
    for (const auto& [y0, y1] : {std::pair{0, 6}, std::pair{6, 11}, std::pair{11, 17}})
        expectSameBuffers(bufferRows(w, y0, y1), bufferRows(b, y0, y1), "rows");
    const std::vector<HitBuffer> bands{wrapped(bufferRows(b, 0, 8), 0u - 5u), bufferRows(b, 8, 17)};
    expectSameBuffers(stackRows(bands), b, "stacked");
    const HitBuffer back = unpackBuffer(packBuffer(w));
    EXPECT_EQ(back.channels().offsets, w.channels().offsets);
    EXPECT_EQ(back.channels().depth, w.channels().depth);
    // A merge of two parts (the buffer and nothing) with wrapped offsets.
    HitBuffer empty(b.width(), b.height(), b.layout(),
                    HitChannels{std::vector<std::uint32_t>(b.pixelCount() + 1, 7u), {}, {}, {}, {}, {}});
    const std::vector<std::uint8_t> signs(b.pixelCount(), 0);
    const auto two = brickOrders(evenBricks(v.cubeBox(), 2, 2)),
               one = brickOrders(evenBricks(v.cubeBox(), 2, 1));
    const std::vector<HitBuffer> parts{w, empty};
    expectSameBuffers(mergeBricks(parts, signs, two, 0), b, "merge");
    expectSameBuffers(mergeBricks(parts, signs, two, 2),
                      mergeBricks(std::vector<HitBuffer>{b}, signs, one, 2), "capped");
}

}  // namespace
}  // namespace isocut
