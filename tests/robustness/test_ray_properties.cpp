// The robustness properties (ray_properties.h) over the hard fields and the
// hard rays, through RenderVolume and RayTracer with both traversals and all
// three finders, and through probeRays. Each failure prints a replay text.
#include "hard_fields.h"
#include "hard_rays.h"
#include "ray_budget.h"
#include "ray_properties.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

namespace isocut::robustness {
namespace {

constexpr std::uint64_t kSeed = 20240607;

std::string summary(const RayChecker& c)
{
    const PropertyStats& s = c.stats();
    char buf[800];
    std::snprintf(
        buf, sizeof buf,
        "%-22s %8llu rays, %9llu cubes, hits exact/linear/sampled %llu/%llu/%llu, %llu touches, "
        "%llu reference pairs, %llu parity rays, %llu end attributions, %llu brute samples, "
        "%llu touch pairs at one t, %llu a few ulps apart, %llu linear hits in lanes, "
        "rays in packets exact/linear/sampled %llu/%llu/%llu with %llu/%llu/%llu hits, %llu of the linear "
        "ones' and the lanes' past the first surface",
        c.field().name.c_str(), (unsigned long long)s.rays, (unsigned long long)s.cubes,
        (unsigned long long)s.hits[0], (unsigned long long)s.hits[1], (unsigned long long)s.hits[2],
        (unsigned long long)s.touches, (unsigned long long)s.referencePairs, (unsigned long long)s.parityRays,
        (unsigned long long)s.endAttributions, (unsigned long long)s.bruteSamples,
        (unsigned long long)s.touchPairs, (unsigned long long)s.ulpPairs, (unsigned long long)s.laneHits,
        (unsigned long long)s.packetRays[0], (unsigned long long)s.packetRays[1],
        (unsigned long long)s.packetRays[2], (unsigned long long)s.packetHits[0],
        (unsigned long long)s.packetHits[1], (unsigned long long)s.packetHits[2],
        (unsigned long long)s.laterSurfaceHits);
    return buf;
}

// Runs n rays of every kind in turn; stops after a few failures.
void runRays(RayChecker& checker, std::uint64_t n, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const auto dims = checker.field().volume.dims;
    int failures = 0;
    for (std::uint64_t i = 0; i < n && failures < 3; ++i) {
        const HardRay r = hardRay(rng, dims, RayKind(i % std::uint64_t(RayKind::Count)));
        const std::string e = checker.check(r);
        if (!e.empty()) {
            ADD_FAILURE() << "field " << checker.field().name << ", ray " << i << ": " << e;
            ++failures;
        }
    }
}

class HardFieldRays : public ::testing::TestWithParam<int> {};

TEST_P(HardFieldRays, EveryPropertyOnEveryRay)
{
    const auto fields = hardFields(kSeed);
    ASSERT_LT(GetParam(), int(fields.size()));
    const HardField& f = fields[std::size_t(GetParam())];
    ASSERT_EQ(f.name, hardFieldNames()[std::size_t(GetParam())]);
    const bool isLong = f.name == "long";
    RayChecker checker(f);
    runRays(checker, isLong ? 1500 / kRayDivisor : kRaysPerField, kSeed + std::uint64_t(GetParam()));
    std::printf("%s\n", summary(checker).c_str());
    const PropertyStats& s = checker.stats();
    // The generators reach what they are for: every kind ran, rays met
    // surfaces, closed fields saw parity rays.
    for (int k = 0; k < int(RayKind::Count); ++k) EXPECT_GT(s.kinds[k], 0u) << rayKindName(RayKind(k));
    EXPECT_GT(s.hits[0], 0u);
    EXPECT_GT(s.referencePairs, 0u);
    // The lanes' batches ran and met surfaces, on every field; so did the
    // packets' sweeps (property 11), with every finder; and on fields of
    // several surfaces, surfaces past the first.
    EXPECT_GT(s.laneHits, 0u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_GT(s.packetRays[k], 0u) << k;
        EXPECT_GT(s.packetHits[k], 0u) << k;
    }
    EXPECT_EQ(s.laterSurfaceHits > 0, f.thresholds.size() > 1) << f.thresholds.size() << " surfaces";
    EXPECT_EQ(s.parityRays > 0, f.closed()) << "closed: " << f.closed();
    if (f.name.find("closed") != std::string::npos) {
        EXPECT_TRUE(f.closed());
    }
}

INSTANTIATE_TEST_SUITE_P(Robustness, HardFieldRays, ::testing::Range(0, int(hardFieldNames().size())),
                         [](const auto& info) {
                             std::string n = hardFieldNames()[std::size_t(info.param)];
                             for (char& c : n)
                                 if (!std::isalnum((unsigned char)c)) c = '_';
                             return n;
                         });
TEST(RayProperties, LongRayEndsInTheLastCube)
{
    // 4097 cubes along x, slabs at x % 3 != 0 (hard_fields.cpp): a ray along
    // the axis crosses at 3m + 0.5 and 3m + 2.5 up to 4095.5, 2731 times, in
    // the 2731 cubes i % 3 != 1 (the others lie inside a slab). A drifting
    // tMax or a skipped cube changes either count.
    for (const HardField& f : hardFields(kSeed)) {
        if (f.name != "long") continue;
        RayChecker checker(f);
        for (double dy : {0.0, -0.0, 1e-30, 1e-12}) {
            const HardRay r{IndexRay{{-0.5, 1.25, 1.5}, {1.0, dy, 0.0}}, 0.0, INFINITY,
                            RayKind::AxisParallel};
            EXPECT_EQ(checker.check(r), "");
        }
        EXPECT_EQ(checker.stats().hits[0], 4u * 2731u);
        EXPECT_EQ(checker.stats().hits[1], 4u * 2731u);
        EXPECT_EQ(checker.stats().cubes, 4u * 2731u);
        return;
    }
    FAIL() << "no long field";
}

TEST(RayProperties, ExactFinderFindsEveryReferenceRootInSmallRandomVolumes)
{
    // Many small random volumes (4^3 .. 7^3), rays of every kind.
    std::uint64_t pairs = 0, rays = 0;
    const int volumes = int(400 / kRayDivisor) + 4;
    for (int v = 0; v < volumes; ++v) {
        HardField f = randomSmallField(kSeed + std::uint64_t(v), 4 + v % 4);
        if (v % 3 == 0) closeBoundary(f);
        RayChecker checker(f);
        runRays(checker, 400, kSeed * 3 + std::uint64_t(v));
        pairs += checker.stats().referencePairs;
        rays += checker.stats().rays;
        if (HasFailure()) return;
    }
    std::printf("%llu rays through %d random volumes, %llu reference pairs\n", (unsigned long long)rays,
                volumes, (unsigned long long)pairs);
    EXPECT_GT(pairs, rays);
}

// Issue 13's classes, 10^5 rays each in Release (ray_budget.h): rays lying
// in the domain's upper faces and edges on open fields (they must see the
// surface crossing the face, as rays in the lower faces do: property 6), and
// rays through lattice corners of the {0, 1, 2}, T = 1 plateau field, open
// and closed, where integer data touches T from outside and from inside
// (properties 6 and 7, absolute parity on the closed one).
TEST(RayProperties, UpperFacesAndLatticeTouchesOnIntegerPlateaus)
{
    const auto fields = hardFields(kSeed);
    auto field = [&](const std::string& name) -> const HardField& {
        for (const HardField& f : fields)
            if (f.name == name) return f;
        throw std::runtime_error("no field " + name);
    };
    struct Class {
        RayKind kind;
        std::vector<std::string> fields;
    };
    const Class classes[] = {
        {RayKind::UpperFace, {"plateau-012", "saddle", "corners-at-T", "blobs"}},
        {RayKind::ThroughLattice, {"plateau-012", "plateau-012-closed"}},
    };
    for (const Class& c : classes) {
        const std::uint64_t perField = kRaysPerClass / c.fields.size();
        std::uint64_t rays = 0, samples = 0, pairs = 0;
        for (const std::string& name : c.fields) {
            RayChecker checker(field(name));
            std::mt19937_64 rng(kSeed + std::uint64_t(c.kind) * 7919);
            int failures = 0;
            for (std::uint64_t i = 0; i < perField && failures < 3; ++i) {
                const HardRay r = hardRay(rng, checker.field().volume.dims, c.kind);
                const std::string e = checker.check(r);
                if (!e.empty()) {
                    ADD_FAILURE() << "field " << name << ", " << rayKindName(c.kind) << " ray " << i << ": "
                                  << e;
                    ++failures;
                }
            }
            const PropertyStats& s = checker.stats();
            std::printf("%s %s\n", rayKindName(c.kind).data(), summary(checker).c_str());
            EXPECT_GT(s.hits[0], 0u) << name;
            rays += s.rays;
            samples += s.bruteSamples;
            pairs += s.touchPairs;
            if (name == "plateau-012-closed") {
                EXPECT_GT(s.parityRays, perField / 2);
            }
        }
        EXPECT_GE(rays, kRaysPerClass - c.fields.size()) << rayKindName(c.kind);
        EXPECT_GT(samples, rays) << rayKindName(c.kind);
        if (c.kind == RayKind::ThroughLattice) {
            EXPECT_GT(pairs, 0u) << "touches from inside at one t";
        }
    }
}

TEST(RayProperties, ProbeRaysAgreeAndStayFinite)
{
    for (const HardField& f : hardFields(kSeed)) {
        if (f.name == "long") continue;
        RayChecker checker(f);
        std::mt19937_64 rng(kSeed + 99);
        std::vector<HardRay> batch;
        for (std::uint64_t i = 0; i < 3000 / kRayDivisor; ++i) {
            HardRay r = hardRay(rng, f.volume.dims, RayKind(i % std::uint64_t(RayKind::Count)));
            batch.push_back(r);
        }
        EXPECT_EQ(checker.checkProbe(batch), "") << f.name;
    }
}

}  // namespace
}  // namespace isocut::robustness
