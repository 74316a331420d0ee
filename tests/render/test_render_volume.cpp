#include "camera/framing.h"
#include "render/cast_buffer.h"
#include "render/cast_image.h"
#include "render/render_volume.h"
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "util/error.h"
#include "util/limits.h"
#include "volume/density_grid.h"
#include "volume/generate.h"
#include "volume/generate_spec.h"

#include "support/constant_regions.h"
#include "support/dense_copy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <span>

#include <cstring>

using namespace isocut;

namespace {

openvdb::FloatGrid::Ptr rampGrid(std::array<int, 3> dims, std::array<double, 3> spacing)
{
    DenseVolume v;
    v.dims = dims;
    v.spacing = spacing;
    v.origin = {-3.0, 1.0, 7.0};
    v.values.resize(v.voxelCount());
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) v.at(i, j, k) = float(i + 100 * j + 10000 * k);
    return makeDensityGrid(v);
}

// A size x size camera framing the volume from one side and above.
Camera framed(const RenderVolume& v, int size)
{
    Camera cam;
    cam.width = cam.height = size;
    return frameBox(cam, v.worldBox(), {0.6, -0.5, 0.7});
}

}  // namespace

TEST(RenderVolume, SamplesAreTheGridValues)
{
    const auto grid = rampGrid({11, 7, 5}, {1, 1, 1});
    const RenderVolume vol(grid, {50.f});
    EXPECT_EQ(vol.samples().dims(), (std::array<int, 3>{11, 7, 5}));
    SampleReader s(vol.samples());
    auto acc = grid->getConstAccessor();
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 7; ++j)
            for (int i = 0; i < 11; ++i) ASSERT_EQ(s.value(i, j, k), acc.getValue(openvdb::Coord(i, j, k)));
    const CubeCorners c = s.corners({3, 2, 1});
    for (int b = 0; b < 8; ++b)
        EXPECT_EQ(c.v[b], acc.getValue(openvdb::Coord(3 + (b & 1), 2 + ((b >> 1) & 1), 1 + ((b >> 2) & 1))));
    EXPECT_FLOAT_EQ(s.trilinear(3.5, 2.25, 1.0), 3.5f + 225.f + 10000.f);
}

TEST(RenderVolume, TransformsFollowTheSpacingAndOrigin)
{
    const RenderVolume vol(rampGrid({9, 9, 9}, {1, 1, 2}), {300.f});
    const glm::dvec3 w(vol.indexToWorld() * glm::dvec4(2, 3, 4, 1));
    EXPECT_EQ(w, glm::dvec3(2 - 3.0, 3 + 1.0, 8 + 7.0));
    const glm::dvec3 back(vol.worldToIndex() * glm::dvec4(w, 1));
    EXPECT_NEAR(glm::length(back - glm::dvec3(2, 3, 4)), 0.0, 1e-12);
    // ∂F/∂z_world = ∂F/∂k / 2 for spacing 2.
    const glm::dvec3 g = vol.gradientToWorld() * glm::dvec3(0, 0, 1);
    EXPECT_DOUBLE_EQ(g.z, 0.5);
    const WorldBox box = vol.worldBox();
    EXPECT_EQ(box.lo, glm::dvec3(-3, 1, 7));
    EXPECT_EQ(box.hi, glm::dvec3(5, 9, 23));
}

TEST(RenderVolume, UnionCoversEverySurfaceAndTheFlatBitsAreTheUnion)
{
    const std::vector<float> Ts = {5.5f, 12.5f, 30000.f};
    const auto grid = rampGrid({20, 6, 4}, {1, 1, 1});
    const RenderVolume vol(grid, Ts);
    ASSERT_EQ(vol.surfaceCount(), 3u);
    // Classified from the density, several surfaces keep their union alone.
    for (const auto& s : vol.surfaces()) EXPECT_EQ(s.mask, nullptr);
    EXPECT_TRUE(vol.masksFollowCorners());
    std::size_t perSurface = std::size_t(vol.unionMask().memUsage());
    for (const auto& m : classifyTransverse(*grid, Ts)) perSurface += std::size_t(m->memUsage());
    EXPECT_LT(vol.memory().masks, perSurface);
    EXPECT_GT(vol.unionMask().activeVoxelCount(), 0u);
    auto acc = grid->getConstAccessor();
    const auto straddlesAny = [&](int x, int y, int z) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int b = 0; b < 8; ++b) {
            const float v = acc.getValue(openvdb::Coord(x + (b & 1), y + ((b >> 1) & 1), z + ((b >> 2) & 1)));
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        bool any = false;
        for (float T : Ts) any |= hi > T && lo <= T;
        return any;
    };
    const CubeBits& bits = vol.flatBits();
    EXPECT_EQ(vol.memory().flatBits, bits.bytes());
    EXPECT_EQ(bits.bytes(), vol.flatBitsBytes());
    // The bits cover the union's active box, inside the 19x5x3 domain; every
    // cube of the domain outside it is in no surface.
    const CubeBox domain = vol.cubeBox(), box = vol.flatBox();
    ASSERT_EQ(domain.hi, (std::array<int, 3>{18, 4, 2}));
    ASSERT_EQ(bits.origin(), box.lo);
    for (int z = domain.lo[2]; z <= domain.hi[2]; ++z)
        for (int y = domain.lo[1]; y <= domain.hi[1]; ++y)
            for (int x = domain.lo[0]; x <= domain.hi[0]; ++x) {
                const bool any = straddlesAny(x, y, z);
                ASSERT_EQ(vol.unionMask().tree().isValueOn(openvdb::Coord(x, y, z)), any);
                if (box.contains({x, y, z}))
                    ASSERT_EQ(bits.test(x, y, z), any);
                else
                    ASSERT_FALSE(any) << x << "," << y << "," << z << " lies outside the flat bits' box";
            }
}

// Past its budget the flat traversal is refused with a message that says
// what to do instead, and auto does not pick it; hdda renders as before.
TEST(RenderVolume, FlatBitsOverTheirBudgetAreRefusedAndAutoAvoidsThem)
{
    const auto grid = makeDensityGrid(generate(parseGeneratorSpec("sphere:res=48")));
    setFlatBitsBudget(100);  // bytes: far less than the sphere's box of cubes in bits
    const RenderVolume small(grid, {0.5f});
    setFlatBitsBudget(kDefaultFlatBitsBudget);
    EXPECT_EQ(small.flatBitsBudget(), 100u);
    EXPECT_GT(small.flatBitsBytes(), 100u);
    EXPECT_EQ(small.autoTraversal(), TraversalKind::Hierarchical);
    EXPECT_EQ(small.autoTraversal(RayHits::All), TraversalKind::Hierarchical);
    EXPECT_EQ(small.autoTraversal(RayHits::InPackets), TraversalKind::Hierarchical);
    try {
        small.flatBits();
        ADD_FAILURE() << "flat bits over budget were built";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("budget"), std::string::npos) << m;
        // The bits would cover the sphere's box of cubes, not the domain's 47^3.
        const CubeBox b = small.flatBox();
        const std::string dims = std::to_string(b.hi[0] - b.lo[0] + 1) + "x" +
                                 std::to_string(b.hi[1] - b.lo[1] + 1) + "x" +
                                 std::to_string(b.hi[2] - b.lo[2] + 1) + " cubes";
        EXPECT_NE(m.find(dims), std::string::npos) << m;
        EXPECT_EQ(m.find("47x47x47"), std::string::npos) << m;
        EXPECT_NE(m.find("hdda"), std::string::npos) << m;
    }
    Camera cam;
    cam.width = cam.height = 32;
    cam = frameBox(cam, small.worldBox(), {0.6, -0.5, 0.7});
    CastOptions o;
    o.traversal = TraversalKind::Flat;
    EXPECT_THROW(castImage(small, cam, o), Error);
    o.traversal = TraversalKind::Auto;
    const CastImage a = castImage(small, cam, o);
    const RenderVolume roomy(grid, {0.5f});
    o.traversal = TraversalKind::Flat;
    EXPECT_EQ(a.colour, castImage(roomy, cam, o).colour);
    EXPECT_EQ(small.memory().flatBits, 0u);
}

// The auto choice probes both traversals, so it builds the flat bits; a
// volume cast only with the hierarchical traversal (a brick under mpirun
// with --traversal hdda) must never hold them.
TEST(RenderVolume, OnlyAnAutoCastProbesAndBuildsTheFlatBits)
{
    const auto grid = makeDensityGrid(generate(parseGeneratorSpec("sphere:res=48")));
    const RenderVolume vol(grid, {0.5f});
    ASSERT_LE(vol.flatBitsBytes(), std::size_t(grid->memUsage()) / 2) << "auto would weigh the flat DDA";
    EXPECT_EQ(vol.memory().flatBits, 0u);
    const Camera cam = framed(vol, 24);
    CastOptions o;
    o.traversal = TraversalKind::Hierarchical;
    const HitBuffer hdda = castBuffer(vol, cam, o);
    (void)castImage(vol, cam, o);
    EXPECT_GT(hdda.hitCount(), 0u);
    EXPECT_EQ(vol.memory().flatBits, 0u) << "an hdda cast built the flat bits";
    const TraversalKind first = vol.autoTraversal();
    EXPECT_EQ(vol.memory().flatBits, vol.flatBitsBytes()) << "the probe ran on the flat bits";
    EXPECT_EQ(vol.autoTraversal(), first) << "decided once";
}

TEST(RenderVolume, RefusesMoreSurfacesThanIdsCanName)
{
    const auto grid = makeDensityGrid(generate(parseGeneratorSpec("sphere:res=8")));
    std::vector<float> Ts(std::size_t(kMaxSurfaces) + 1, 0.5f);
    EXPECT_THROW(RenderVolume(grid, Ts), Error);
}

TEST(RenderVolume, DensityCapRangeIsTheThresholdToThe99thPercentileAbove)
{
    // Values 0..999 along x (one row): above T = 99.5 are 100..999, whose 99th
    // percentile (index 891 of 900 sorted values) is 991.
    DenseVolume v;
    v.dims = {1000, 2, 2};
    v.values.resize(4000);
    for (int i = 0; i < 4000; ++i) v.values[std::size_t(i)] = float(i % 1000);
    const RenderVolume vol(makeDensityGrid(v), {99.5f});
    const ValueRange r = vol.densityCapRange();
    EXPECT_EQ(r.lo, 99.5f);
    // 3600 values above, sorted in fours: element 3564 is value 100 + 3564 / 4 = 991.
    EXPECT_EQ(r.hi, 991.0f);
    EXPECT_EQ(vol.densityCapRange().hi, r.hi);  // kept, not recomputed differently
}

// Tiles stand for all their voxels: the range of a grid whose constant blocks
// are tiles is the range of the same values held voxel by voxel (both under
// a million leaf voxels, so every voxel counts), and the 99th percentile
// computed here by brute force over the dense values.
TEST(RenderVolume, DensityCapRangeCountsATileAsItsVoxels)
{
    // 64^3: a constant half above T (tiles once pruned) beside a varied half.
    DenseVolume v;
    v.dims = {64, 64, 64};
    v.values.resize(64 * 64 * 64);
    for (int z = 0; z < 64; ++z)
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                v.values[std::size_t(x + 64 * (y + 64 * z))] =
                    x < 32 ? 700.f : float(400 + (x - 32) * 13 + y * 3) + 0.5f * float(z);
    const float T = 500.f;
    const RenderVolume pruned(makeDensityGrid(v), {T});
    const RenderVolume leaves(makeDensityGrid(v, ConstantBlocks::Leaves), {T});
    ASSERT_LT(pruned.density().tree().leafCount(), leaves.density().tree().leafCount());
    ASSERT_LE(leaves.density().tree().leafCount() * 512, 1000000u);
    std::vector<float> above;
    for (float x : v.values)
        if (x > T) above.push_back(x);
    ASSERT_FALSE(above.empty());
    std::sort(above.begin(), above.end());
    const float want = std::max(T + 1, above[above.size() * 99 / 100]);
    EXPECT_EQ(leaves.densityCapRange().hi, want);
    EXPECT_EQ(pruned.densityCapRange().hi, want);
}

// Constant blocks held as tiles: the renderer reads the same samples and draws
// the same pixels as from a grid of leaves only, and its memory shows the
// smaller grid.
TEST(RenderVolume, PrunedGridRendersTheImagesOfTheUnprunedOne)
{
    const DenseVolume v = isocut::testing::constantRegionsVolume();
    const std::vector<float> Ts = {500.f, 1000.f};
    const RenderVolume pruned(makeDensityGrid(v), Ts);
    const RenderVolume leaves(makeDensityGrid(v, ConstantBlocks::Leaves), Ts);
    ASSERT_LT(pruned.density().tree().leafCount(), leaves.density().tree().leafCount());

    const isocut::testing::DenseCopy a(pruned.density()), b(leaves.density());
    ASSERT_EQ(a.dims, b.dims);
    ASSERT_EQ(a.origin, b.origin);
    EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)), 0);
    EXPECT_EQ(pruned.flatBits().words(), leaves.flatBits().words());

    const Camera cam = framed(pruned, 80);
    for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
        CastOptions o;
        o.traversal = t;
        o.depth = true;
        const CastImage ia = castImage(pruned, cam, o);
        const CastImage ib = castImage(leaves, cam, o);
        EXPECT_GT(ia.stats.hits, 0u);
        EXPECT_EQ(ia.colour, ib.colour) << traversalName(t);
        ASSERT_EQ(ia.depth.data.size(), ib.depth.data.size());
        EXPECT_EQ(
            std::memcmp(ia.depth.data.data(), ib.depth.data.data(), ia.depth.data.size() * sizeof(float)), 0)
            << traversalName(t);
    }

    const RenderMemory m = pruned.memory(), n = leaves.memory();
    EXPECT_EQ(m.grid, pruned.density().memUsage());
    EXPECT_EQ(m.total(), m.grid + m.masks + m.flatBits);
    EXPECT_EQ(pruned.bytes(), m.total());
    EXPECT_LT(m.grid, n.grid);
    EXPECT_EQ(m.flatBits, n.flatBits);
    // Nothing dense but the flat bits: everything else is the tree's.
    EXPECT_LT(m.total(), m.grid + m.masks + std::size_t(v.voxelCount()) / 8 + 64);
}

template <class T> bool sameBits(std::span<const T> a, std::span<const T> b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// The dense copy is the yardstick the tree reads are timed against
// (isocut-bench cast): it must cast the very same buffers and images, on a
// grid with tiles (pruned constant blocks), two surfaces, shaded and with
// normals in the buffer, both traversals. It holds the box's floats on top.
TEST(RenderVolume, TheDenseCopyYardstickCastsTheTreesBuffersAndImages)
{
    const DenseVolume v = isocut::testing::constantRegionsVolume();
    const RenderVolume tree(makeDensityGrid(v), {500.f, 1000.f});
    ASSERT_GT(tree.density().tree().activeTileCount(), 0u);
    const RenderVolume dense = tree.withSampleStorage(SampleStorage::DenseCopy);
    EXPECT_EQ(tree.samples().storage(), SampleStorage::Tree);
    EXPECT_EQ(dense.samples().storage(), SampleStorage::DenseCopy);
    EXPECT_EQ(dense.memory().denseSamples, std::size_t(v.voxelCount()) * sizeof(float));
    EXPECT_EQ(tree.memory().denseSamples, 0u);

    const Camera cam = framed(tree, 96);
    for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
        CastOptions o;
        o.traversal = t;
        o.relight = true;  // normals in the buffer
        const HitBuffer a = castBuffer(tree, cam, o), b = castBuffer(dense, cam, o);
        ASSERT_GT(a.hitCount(), 1000u);
        EXPECT_TRUE(sameBits(a.offsets(), b.offsets())) << traversalName(t);
        EXPECT_TRUE(sameBits(a.depth(), b.depth())) << traversalName(t);
        EXPECT_TRUE(sameBits(a.intensity(), b.intensity())) << traversalName(t);
        EXPECT_TRUE(sameBits(a.normal(), b.normal())) << traversalName(t);
        o.depth = true;
        const CastImage ia = castImage(tree, cam, o), ib = castImage(dense, cam, o);
        EXPECT_EQ(ia.colour, ib.colour) << traversalName(t);
        EXPECT_TRUE(sameBits(std::span<const float>(ia.depth.data), std::span<const float>(ib.depth.data)))
            << traversalName(t);
    }
}

// A volume that classifies its surfaces holds their union alone and the
// tracer tests a cube's corners for each surface: the union must then hold
// exactly the cubes whose corners straddle some threshold, read here
// straight from the grid, a brick's included.
TEST(RenderVolume, ClassifiedMasksHoldExactlyTheCubesWhoseCornersStraddle)
{
    const auto grid = makeDensityGrid(generate(parseGeneratorSpec("noise:res=40,seed=7,octaves=3")));
    const std::vector<float> Ts = {0.3f, 0.5f, 0.62f};
    const RenderVolume whole(grid, Ts);
    BrickRegion region;
    region.domain = grid->evalActiveVoxelBoundingBox();
    region.owned = CubeBox{{3, 5, 11}, {30, 38, 22}};
    const RenderVolume brick(grid, Ts, region);
    for (const RenderVolume* vol : {&whole, &brick}) {
        ASSERT_TRUE(vol->masksFollowCorners());
        // The cubes classified: the whole box, or a brick's own and one ghost
        // cube around them.
        CubeBox box = vol->cubeBox();
        if (vol->isBrick())
            for (int a = 0; a < 3; ++a) {
                box.lo[a] = std::max(box.lo[a], region.owned.lo[a] - 1);
                box.hi[a] = std::min(box.hi[a], region.owned.hi[a] + 1);
            }
        auto acc = grid->getConstAccessor();
        std::size_t checked = 0, onSome = 0;
        for (int z = box.lo[2]; z <= box.hi[2]; ++z)
            for (int y = box.lo[1]; y <= box.hi[1]; ++y)
                for (int x = box.lo[0]; x <= box.hi[0]; ++x) {
                    const openvdb::Coord c(x, y, z);
                    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                    for (int b = 0; b < 8; ++b) {
                        const float v = acc.getValue(c + openvdb::Coord(b & 1, (b >> 1) & 1, (b >> 2) & 1));
                        lo = std::min(lo, v);
                        hi = std::max(hi, v);
                    }
                    bool straddles = false;
                    for (float T : Ts) straddles |= hi > T && lo <= T;
                    ASSERT_EQ(vol->unionMask().tree().isValueOn(c), straddles) << c;
                    onSome += straddles;
                    ++checked;
                }
        EXPECT_GT(checked, 10000u);
        EXPECT_GT(onSome, 1000u);
        EXPECT_EQ(std::uint64_t(onSome), vol->unionMask().activeVoxelCount()) << "nothing outside the box";
    }
}

// Masks read from a converted file are the file's: a surface whose mask was
// emptied gets no hits, though its threshold crosses the cubes the other
// surface's mask holds (the corner rule would find them there).
TEST(RenderVolume, MasksFromAConvertedFileDecideWhichSurfacesACubeHolds)
{
    ConvertedVolume cv;
    cv.density = makeDensityGrid(generate(parseGeneratorSpec("sphere:res=32")));
    const std::vector<float> Ts = {0.5f, 0.52f};
    cv.masks = classifyTransverse(*cv.density, Ts);
    const RenderVolume classified(cv.density, Ts);
    EXPECT_TRUE(classified.masksFollowCorners());
    const RenderVolume fromFile(cv, Ts);
    EXPECT_FALSE(fromFile.masksFollowCorners());
    cv.masks[1] = openvdb::MaskGrid::create();
    cv.masks[1]->insertMeta("threshold", openvdb::FloatMetadata(Ts[1]));
    const RenderVolume edited(cv, Ts);
    EXPECT_FALSE(edited.masksFollowCorners());

    const Camera cam = framed(classified, 96);
    for (TraversalKind t : {TraversalKind::Flat, TraversalKind::Hierarchical}) {
        CastOptions o;
        o.traversal = t;
        const auto perSurface = [&](const RenderVolume& v) {
            const HitBuffer b = castBuffer(v, cam, o);
            std::array<std::size_t, 2> n{0, 0};
            for (std::uint8_t k : b.surfaceKind()) ++n[std::size_t(surfaceOf(k))];
            return n;
        };
        const auto a = perSurface(classified), f = perSurface(fromFile), e = perSurface(edited);
        EXPECT_EQ(f, a) << traversalName(t);
        EXPECT_GT(a[0], 100u) << traversalName(t);
        EXPECT_GT(a[1], 100u) << traversalName(t);
        EXPECT_EQ(e[0], a[0]) << traversalName(t);
        EXPECT_EQ(e[1], 0u) << traversalName(t);
    }
}
