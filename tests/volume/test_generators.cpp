// generate() and the --generate spec: voxels are the field's values at the
// lattice points the spec describes; bad specs are errors naming the key.
#include "volume/generate_spec.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <string>

namespace isocut {
namespace {

// Every voxel equals the field at origin + spacing * (i,j,k), bit for bit.
void expectVoxelsAreFieldValues(const DenseVolume& v, const Field& f)
{
    ASSERT_EQ(v.values.size(), v.voxelCount());
    for (int k = 0; k < v.dims[2]; ++k)
        for (int j = 0; j < v.dims[1]; ++j)
            for (int i = 0; i < v.dims[0]; ++i) {
                const Vec3d p(v.origin[0] + v.spacing[0] * i, v.origin[1] + v.spacing[1] * j,
                              v.origin[2] + v.spacing[2] * k);
                ASSERT_EQ(v.at(i, j, k), float(fieldValue(f, p)))
                    << fieldName(f) << " voxel (" << i << "," << j << "," << k << ")";
            }
}

TEST(Generate, VoxelsAreTheFieldAtTheirWorldPoints)
{
    for (const auto& name : generatorNames()) {
        const GeneratorSpec spec = parseGeneratorSpec(name + ":res=19x17x23");
        const DenseVolume v = generate(spec);
        EXPECT_EQ(v.dims, (std::array<int, 3>{19, 17, 23})) << name;
        const Bounds b = defaultBounds(spec.field);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(v.origin[a], b.min[a]) << name;
            // The last voxel sits on the bounds' max.
            EXPECT_NEAR(v.origin[a] + v.spacing[a] * (v.dims[a] - 1), b.max[a], 1e-12) << name;
        }
        expectVoxelsAreFieldValues(v, spec.field);
        EXPECT_EQ(v.source, "generate:" + name + ":res=19x17x23");
    }
}

TEST(Generate, AnisotropicSpacingPutsVoxelsWhereItSays)
{
    // From bounds and res: (max - min) / (n - 1) per axis.
    GeneratorSpec spec = parseGeneratorSpec("sphere:res=11x21x5");
    DenseVolume v = generate(spec);
    EXPECT_NEAR(v.spacing[0], 0.2, 1e-15);
    EXPECT_NEAR(v.spacing[1], 0.1, 1e-15);
    EXPECT_NEAR(v.spacing[2], 0.5, 1e-15);
    const SphereField s;
    // Voxel (10, 10, 2) is the world point (1, 0, 0); (5, 10, 2) the centre.
    EXPECT_FLOAT_EQ(v.at(10, 10, 2), float(s.radius - 1.0));
    EXPECT_FLOAT_EQ(v.at(5, 10, 2), float(s.radius));
    expectVoxelsAreFieldValues(v, spec.field);

    // Explicit spacing: the lattice starts at the bounds' min corner.
    spec = parseGeneratorSpec("sphere:res=4x5x6,bounds=-1,-2,-3,1,2,3,spacing=0.1,0.2,0.3");
    v = generate(spec);
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.1, 0.2, 0.3}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{-1.0, -2.0, -3.0}));
    // Voxel (3, 4, 5) is at (-1 + 0.3, -2 + 0.8, -3 + 1.5).
    EXPECT_FLOAT_EQ(v.at(3, 4, 5), float(s.radius - Vec3d(-0.7, -1.2, -1.5).length()));
    expectVoxelsAreFieldValues(v, spec.field);
}

TEST(Generate, LargerVolumesMatchTheField)
{
    // Enough slices that TBB splits the work across threads.
    const GeneratorSpec spec = parseGeneratorSpec("noise:res=96,seed=3");
    expectVoxelsAreFieldValues(generate(spec), spec.field);
}

TEST(GeneratorSpec, AcceptsTheDocumentedForms)
{
    GeneratorSpec s = parseGeneratorSpec("sphere");
    EXPECT_TRUE(std::holds_alternative<SphereField>(s.field));
    EXPECT_EQ(s.grid.res, (std::array<int, 3>{64, 64, 64}));
    EXPECT_EQ(s.source, "generate:sphere");

    s = parseGeneratorSpec("sphere:res=64");
    EXPECT_EQ(s.grid.res, (std::array<int, 3>{64, 64, 64}));

    s = parseGeneratorSpec("torus:res=128,R=0.7,r=0.2");
    ASSERT_TRUE(std::holds_alternative<TorusField>(s.field));
    EXPECT_EQ(std::get<TorusField>(s.field).R, 0.7);
    EXPECT_EQ(std::get<TorusField>(s.field).r, 0.2);
    EXPECT_EQ(s.grid.res[2], 128);
    EXPECT_EQ(s.threshold, 0.0);

    s = parseGeneratorSpec("noise:seed=7,res=64");
    EXPECT_EQ(std::get<NoiseField>(s.field).seed, 7u);
    EXPECT_EQ(s.threshold, NoiseField{}.defaultThreshold());

    s = parseGeneratorSpec("saddle:res=33,c=0.25");
    EXPECT_EQ(std::get<SaddleField>(s.field).c, 0.25);
    EXPECT_EQ(s.grid.res, (std::array<int, 3>{33, 33, 33}));

    s = parseGeneratorSpec("ml:res=41");
    EXPECT_TRUE(std::holds_alternative<MarschnerLobbField>(s.field));
    EXPECT_EQ(s.threshold, 0.5);
    EXPECT_EQ(parseGeneratorSpec("ml").grid.res[0], 41);  // the classic sampling by default

    s = parseGeneratorSpec("hydrogen:res=128");
    EXPECT_EQ(s.threshold, HydrogenField{}.defaultThreshold());
    s = parseGeneratorSpec("nested:res=96");
    EXPECT_TRUE(std::holds_alternative<NestedSpheresField>(s.field));

    s = parseGeneratorSpec("generate:torus:res=64x64x32");  // prefix accepted, not doubled
    EXPECT_EQ(s.grid.res, (std::array<int, 3>{64, 64, 32}));
    EXPECT_EQ(s.source, "generate:torus:res=64x64x32");

    s = parseGeneratorSpec("sphere:bounds=2");
    EXPECT_EQ(s.grid.bounds.min, Vec3d(-2.0));
    EXPECT_EQ(s.grid.bounds.max, Vec3d(2.0));
    s = parseGeneratorSpec("sphere:bounds=-1,3,r=0.5");
    EXPECT_EQ(s.grid.bounds.min, Vec3d(-1.0));
    EXPECT_EQ(s.grid.bounds.max, Vec3d(3.0));
    EXPECT_EQ(std::get<SphereField>(s.field).radius, 0.5);
    s = parseGeneratorSpec("sphere:centre=0.1,0.2,0.3,spacing=0.5");
    EXPECT_EQ(std::get<SphereField>(s.field).centre, Vec3d(0.1, 0.2, 0.3));
    EXPECT_EQ(s.grid.spacing, (std::array<double, 3>{0.5, 0.5, 0.5}));
    s = parseGeneratorSpec("nested:inner=0.2,shell=0.5,outer=0.9");
    EXPECT_EQ(std::get<NestedSpheresField>(s.field).shellInner, 0.5);
    s = parseGeneratorSpec("noise:freq=2.5,octaves=5,seed=18446744073709551615");
    EXPECT_EQ(std::get<NoiseField>(s.field).octaves, 5);
    EXPECT_EQ(std::get<NoiseField>(s.field).frequency, 2.5);
    EXPECT_EQ(std::get<NoiseField>(s.field).seed, 18446744073709551615ull);
    s = parseGeneratorSpec("ml:alpha=0.5,fm=3");
    EXPECT_EQ(std::get<MarschnerLobbField>(s.field).fM, 3.0);
    s = parseGeneratorSpec("hydrogen:scale=0.04");
    EXPECT_EQ(std::get<HydrogenField>(s.field).scale, 0.04);

    // Every generator alone, with its natural threshold.
    const auto names = generatorNames();
    EXPECT_EQ(names.size(), 7u);
    for (const auto& name : names) {
        s = parseGeneratorSpec(name);
        EXPECT_EQ(fieldName(s.field), name);
        EXPECT_EQ(s.threshold, defaultThreshold(s.field));
    }
}

// The spec fails with an isocut::Error whose message holds every `needle`.
void expectRejected(const std::string& spec, std::initializer_list<std::string> needles)
{
    try {
        parseGeneratorSpec(spec);
        ADD_FAILURE() << "accepted " << spec;
    } catch (const Error& e) {
        const std::string msg = e.what();
        for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << spec << " -> " << msg;
    }
}

TEST(GeneratorSpec, RejectsBadSpecsNamingTheProblem)
{
    expectRejected("blob", {"'blob'", "sphere", "torus", "noise", "ml"});
    expectRejected("", {"unknown generator", "sphere"});
    expectRejected("torus:q=1", {"'q'", "res", "bounds", "spacing", "R", "r"});
    expectRejected("sphere:R=1", {"'R'", "centre"});  // field keys are per generator
    expectRejected("torus:R=abc", {"'R'", "abc"});
    expectRejected("torus:R=1.5x", {"'R'", "1.5x"});
    expectRejected("torus:R=", {"'R'"});
    expectRejected("torus:R=nan", {"'R'", "nan"});
    expectRejected("sphere:r=-1", {"'r'", "positive"});
    expectRejected("torus:res=0", {"'res'"});
    expectRejected("torus:res=64x64", {"'res'", "64x64"});
    expectRejected("torus:res=6.5", {"'res'", "6.5"});
    expectRejected("torus:res=1", {"res", "at least 2"});
    expectRejected("torus:res=100000", {"overflow"});
    expectRejected("sphere:res=64,res=32", {"'res'", "twice"});
    expectRejected("sphere:bounds=1,2,3", {"'bounds'"});
    expectRejected("sphere:bounds=-1", {"'bounds'", "positive"});
    expectRejected("sphere:bounds=1,-1", {"bounds", "max > min"});
    expectRejected("sphere:spacing=0", {"'spacing'", "positive"});
    expectRejected("sphere:spacing=1,2", {"'spacing'"});
    expectRejected("sphere:centre=1,2", {"'centre'", "three"});
    expectRejected("sphere:64", {"'64'", "key=value"});
    expectRejected("sphere:res=8,,r=1", {"empty"});
    expectRejected("sphere:=3", {"no key"});
    expectRejected("noise:seed=-3", {"'seed'", "-3"});
    expectRejected("noise:octaves=0", {"'octaves'"});
    expectRejected("noise:octaves=17", {"'octaves'"});
    expectRejected("nested:inner=0.7", {"inner < shell < outer"});
    expectRejected("ml:alpha=-2", {"'alpha'"});
}

TEST(GeneratorSpec, HelpListsEveryGeneratorAndKey)
{
    const std::string help = generatorHelp();
    for (const auto& name : generatorNames())
        EXPECT_NE(help.find("\n" + name + ": "), std::string::npos) << name;
    for (const char* key : {"res=", "bounds=", "spacing=", "R=", "r=", "seed=", "octaves=", "freq=", "c=",
                            "alpha=", "fm=", "scale=", "inner=", "shell=", "outer=", "centre="})
        EXPECT_NE(help.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace isocut
