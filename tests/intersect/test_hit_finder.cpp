// Parsing the hit-finder selection and dispatching on it.
#include "intersect/hit_finder.h"
#include "intersect_test_util.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace isocut {
namespace {

TEST(HitFinder, ParsesValidForms)
{
    EXPECT_EQ(HitFinder::parse("linear").method, HitMethod::Linear);
    EXPECT_EQ(HitFinder::parse("exact").method, HitMethod::Exact);
    for (int n : {1, 2, 7, 10, 64}) {
        const HitFinder f = HitFinder::parse("sampled:" + std::to_string(n));
        EXPECT_EQ(f.method, HitMethod::Sampled);
        EXPECT_EQ(f.samples, n);
        EXPECT_EQ(f.name(), "sampled:" + std::to_string(n));
        EXPECT_EQ(HitFinder::parse(f.name()), f);
    }
    EXPECT_EQ(HitFinder::parse("linear").name(), "linear");
    EXPECT_EQ(HitFinder::parse("exact").name(), "exact");
}

TEST(HitFinder, RejectsBadStringsNamingThemAndTheValidForms)
{
    for (const char* bad :
         {"", "Linear", "exact ", "cubic", "sampled", "sampled:", "sampled:0", "sampled:65", "sampled:-1",
          "sampled:+3", "sampled: 3", "sampled:3x", "sampled:1000", "sampled:8.0"}) {
        try {
            HitFinder::parse(bad);
            ADD_FAILURE() << "accepted \"" << bad << "\"";
        } catch (const Error& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find("\"" + std::string(bad) + "\""), std::string::npos) << msg;
            EXPECT_NE(msg.find("linear"), std::string::npos) << msg;
            EXPECT_NE(msg.find("exact"), std::string::npos) << msg;
            EXPECT_NE(msg.find("sampled:N"), std::string::npos) << msg;
            EXPECT_NE(msg.find("1..64"), std::string::npos) << msg;
        }
    }
}

TEST(HitFinder, DispatchesToTheConcreteFinder)
{
    auto kindOf = [](const HitFinder& f) {
        return withFinder(f, [](auto& finder) {
            using F = std::decay_t<decltype(finder)>;
            if constexpr (std::is_same_v<F, LinearFinder>) return 0;
            if constexpr (std::is_same_v<F, ExactFinder>) return 1;
            if constexpr (std::is_same_v<F, SampledFinder>) return 100 + finder.samples;
        });
    };
    EXPECT_EQ(kindOf(HitFinder::parse("linear")), 0);
    EXPECT_EQ(kindOf(HitFinder::parse("exact")), 1);
    EXPECT_EQ(kindOf(HitFinder::parse("sampled:5")), 105);

    // withFinder's finders and findHits agree hit for hit on random cubes.
    std::mt19937_64 rng(2);
    for (const char* name : {"linear", "exact", "sampled:3"}) {
        const HitFinder f = HitFinder::parse(name);
        for (int i = 0; i < 2000; ++i) {
            const testing::Case k = testing::randomCase(rng, testing::Field::SmallIntegers);
            const CubeHits viaLoop = withFinder(f, [&](auto& finder) {
                finder.beginRay();
                return finder.find(k.c, k.r, k.T);
            });
            const CubeHits direct = findHits(f, k.c, k.r, k.T);
            ASSERT_EQ(viaLoop.size(), direct.size()) << name << " " << testing::describe(k);
            for (int j = 0; j < direct.size(); ++j) {
                EXPECT_EQ(viaLoop[j].t, direct[j].t) << name;
                EXPECT_EQ(viaLoop[j].kind, direct[j].kind) << name;
            }
        }
    }
}

}  // namespace
}  // namespace isocut
