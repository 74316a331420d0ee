#include "scene/scene_file.h"
#include "util/error.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace isocut;

namespace {

// A scene with every field away from its default, so the round trip and the
// reader are checked field by field.
const char* kFullScene = R"({
  "volume": {
    "path": "/data/head/CThead",
    "format": "stanford",
    "grid": "phi",
    "inside": "below",
    "raw": { "dims": [64, 32, 16], "type": "uint16", "endian": "big", "offset": 128,
             "spacing": [0.5, 0.5, 1.25], "gzip": true },
    "stanford": { "dims": [128, 64], "spacing": [1, 1, 3] },
    "replace_nonfinite": -1.5
  },
  "surfaces": [
    { "threshold": 600, "color": [0.9, 0.7, 0.6], "opacity": 0.4, "name": "skin" },
    { "threshold": 1250.5, "color": [1, 1, 0.9], "opacity": 1, "name": "bone" }
  ],
  "camera": { "type": "orthographic", "eye": [1, 2, 3], "target": [4, 5, 6.5], "up": [0, 0, -1],
              "fov": 45, "view_width": 300.25, "width": 640, "height": 480 },
  "lights": [
    { "type": "directional", "direction": [0, -1, -1], "color": [1, 0.9, 0.8], "intensity": 0.7 },
    { "type": "point", "position": [10, 20, 30], "color": [0.5, 0.5, 1], "intensity": 2 },
    { "type": "directional", "direction": null }
  ],
  "ambient": 0.2,
  "material": { "diffuse": 0.6, "specular": 0.5, "shininess": 12, "two_sided": false },
  "cuts": [
    { "point": [128, 100, 112], "normal": [0, 1, 0], "mode": "keep" },
    { "point": [0, 0, 0], "normal": [1, 1, 0], "mode": "carve", "region": 3, "surfaces": [0] }
  ],
  "cut_sets": [
    { "name": "front", "cuts": [ { "point": [1, 2, 3], "normal": [0, 0, 2], "surfaces": [1, 0] } ] },
    { "name": "none", "cuts": [] }
  ],
  "measurements": [
    { "a": [10, 20, 30], "b": [10, 20, 50.5], "name": "brow" },
    { "a": [0, 0, 0], "b": [1, 1, 1] }
  ],
  "hit_finder": "sampled:16",
  "normals": "analytic",
  "traversal": "hdda",
  "effects": {
    "shading": false,
    "texture": { "grid": "temperature", "path": "/data/temp.vdb", "colormap": "hot", "range": [-2, 7.5] },
    "caps": true, "cap_color": "density", "relight": true, "translucency": true, "max_hits_per_ray": 12
  },
  "output": { "image": "/out/a.png", "depth": "/out/a-depth.exr", "hits": "/out/a-hits.exr",
              "buffer": "/out/a.ibuf" }
})";

std::string errorOf(const std::string& json)
{
    try {
        parseScene(json, "scene.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

void writeFile(const fs::path& p, const std::string& text)
{
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
}

}  // namespace

TEST(SceneFile, EmptyObjectIsTheDefaultScene)
{
    const Scene s = parseScene("{}", "scene.json");
    EXPECT_EQ(s, Scene{});
    // The defaults docs/SCENE.md promises.
    ASSERT_EQ(s.surfaces.size(), 1u);
    EXPECT_FALSE(s.surfaces[0].threshold.has_value());
    EXPECT_EQ(s.surfaces[0].opacity, 1.0);
    EXPECT_FALSE(s.camera.eye.has_value());
    EXPECT_FALSE(s.camera.target.has_value());
    EXPECT_EQ(s.camera.type, CameraSpec::Type::Perspective);
    EXPECT_EQ(s.camera.fov, 30.0);
    EXPECT_EQ(s.camera.width, 512);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_FALSE(s.lights[0].direction.has_value());
    EXPECT_TRUE(s.cuts.empty());
    EXPECT_TRUE(s.cutSets.empty());
    EXPECT_EQ(s.hitFinder.kind, HitFinderSpec::Kind::Exact);
    EXPECT_EQ(s.traversal, Scene::Traversal::Auto);
    EXPECT_TRUE(s.effects.shading);
    EXPECT_FALSE(s.effects.texture.has_value());
    EXPECT_TRUE(s.volume.path.empty());
    EXPECT_TRUE(s.volume.generate.empty());
    EXPECT_EQ(s.output.image, fs::path("image.png"));
}

TEST(SceneFile, FullSceneReadsEveryField)
{
    const Scene s = parseScene(kFullScene, "full.json");
    EXPECT_EQ(s.volume.path, fs::path("/data/head/CThead"));
    EXPECT_EQ(s.volume.grid, "phi");
    EXPECT_EQ(s.volume.inside, "below");
    EXPECT_EQ(s.volume.raw.type, "uint16");
    EXPECT_EQ(s.volume.raw.dims, (std::array<int, 3>{64, 32, 16}));
    EXPECT_EQ(s.volume.raw.offset, 128u);
    EXPECT_TRUE(s.volume.raw.gzip);
    EXPECT_EQ(s.volume.stanford.spacing, (std::array<double, 3>{1, 1, 3}));
    EXPECT_EQ(s.volume.replaceNonfinite, -1.5);
    ASSERT_EQ(s.surfaces.size(), 2u);
    EXPECT_EQ(s.surfaces[1].threshold, 1250.5);
    EXPECT_EQ(s.surfaces[0].opacity, 0.4);
    EXPECT_EQ(s.surfaces[0].name, "skin");
    EXPECT_EQ(s.camera.type, CameraSpec::Type::Orthographic);
    EXPECT_EQ(s.camera.target, glm::dvec3(4, 5, 6.5));
    EXPECT_EQ(s.camera.viewWidth, 300.25);
    EXPECT_EQ(s.camera.height, 480);
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[1].type, LightSpec::Type::Point);
    EXPECT_EQ(s.lights[1].position, glm::dvec3(10, 20, 30));
    EXPECT_FALSE(s.lights[2].direction.has_value());
    EXPECT_FALSE(s.material.twoSided);
    ASSERT_EQ(s.cuts.size(), 2u);
    EXPECT_EQ(s.cuts[1].mode, CutPlaneSpec::Mode::Carve);
    EXPECT_EQ(s.cuts[1].region, 3);
    EXPECT_EQ(s.cuts[1].surfaces, std::vector<int>{0});
    EXPECT_FALSE(s.cuts[0].surfaces.has_value());
    ASSERT_EQ(s.cutSets.size(), 2u);
    EXPECT_EQ(s.cutSets[0].name, "front");
    EXPECT_EQ(s.cutSets[0].cuts[0].normal, glm::dvec3(0, 0, 2));
    EXPECT_TRUE(s.cutSets[1].cuts.empty());
    ASSERT_EQ(s.measurements.size(), 2u);
    EXPECT_EQ(s.measurements[0].b, glm::dvec3(10, 20, 50.5));
    EXPECT_EQ(s.measurements[0].name, "brow");
    EXPECT_EQ(s.measurements[1].a, glm::dvec3(0.0));
    EXPECT_EQ(s.measurements[1].name, "");
    EXPECT_EQ(s.hitFinder, (HitFinderSpec{HitFinderSpec::Kind::Sampled, 16}));
    EXPECT_EQ(s.normals, Scene::Normals::Analytic);
    EXPECT_EQ(s.traversal, Scene::Traversal::Hdda);
    ASSERT_TRUE(s.effects.texture.has_value());
    EXPECT_EQ(s.effects.texture->colormap, "hot");
    EXPECT_EQ(s.effects.texture->range, (std::array<double, 2>{-2, 7.5}));
    EXPECT_EQ(s.effects.capColor, EffectsSpec::CapColor::Density);
    EXPECT_EQ(s.effects.maxHitsPerRay, 12);
    EXPECT_EQ(s.output.buffer, fs::path("/out/a.ibuf"));
}

TEST(SceneFile, RoundTrips)
{
    const Scene full = parseScene(kFullScene, "full.json");
    EXPECT_EQ(parseScene(sceneToJson(full), "saved.json"), full);
    EXPECT_EQ(parseScene(sceneToJson(Scene{}), "saved.json"), Scene{});

    // Values that text formatting could round: the writer must keep every bit.
    Scene odd;
    odd.camera.eye = glm::dvec3(0.1, 1.0 / 3.0, -2e-17);
    odd.camera.fov = 29.999999999999996;
    odd.surfaces[0].threshold = 0.30000000000000004;
    odd.ambient = 0.0;
    const Scene back = parseScene(sceneToJson(odd), "saved.json");
    EXPECT_EQ(back, odd);
    EXPECT_NE(back, Scene{});
}

TEST(SceneFile, MeasurementsAreCheckedLikeEveryField)
{
    EXPECT_NE(errorOf(R"({"measurements": [{"a": [0, 0, 0], "c": [1, 1, 1]}]})")
                  .find("/measurements/0/c: unknown key"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"measurements": [{"a": [0, 0]}]})").find("/measurements/0/a"), std::string::npos);
    EXPECT_NE(errorOf(R"({"measurements": {"a": [0, 0, 0]}})").find("/measurements"), std::string::npos);
}

TEST(SceneFile, SaveAndLoadFile)
{
    const fs::path dir = isocut::testing::scratchDir();
    const Scene full = parseScene(kFullScene, "full.json");
    saveScene(full, dir / "saved.json");
    EXPECT_EQ(loadScene(dir / "saved.json"), full);
}

TEST(SceneFile, UnknownKeysAreReportedAtTheirPath)
{
    const std::string nested = errorOf(R"({"surfaces": [{}, {"colour": [1, 0, 0]}]})");
    EXPECT_NE(nested.find("scene.json: /surfaces/1/colour: unknown key (did you mean 'color'?)"),
              std::string::npos)
        << nested;

    const std::string top = errorOf(R"({"camra": {}})");
    EXPECT_NE(top.find("/camra: unknown key (did you mean 'camera'?)"), std::string::npos) << top;

    const std::string deep = errorOf(R"({"volume": {"raw": {"endianness": "big"}}})");
    EXPECT_NE(deep.find("/volume/raw/endianness: unknown key"), std::string::npos) << deep;

    // No close match: the allowed keys are listed instead of a guess.
    const std::string far = errorOf(R"({"effects": {"zzzzzz": 1}})");
    EXPECT_NE(far.find("/effects/zzzzzz: unknown key (expected one of"), std::string::npos) << far;
    EXPECT_NE(far.find("'max_hits_per_ray'"), std::string::npos) << far;

    const std::string inSet =
        errorOf(R"({"cut_sets": [{"name": "a", "cuts": [{"normal": [0,0,1], "pont": [0,0,0]}]}]})");
    EXPECT_NE(inSet.find("/cut_sets/0/cuts/0/pont: unknown key (did you mean 'point'?)"), std::string::npos)
        << inSet;
}

TEST(SceneFile, WrongTypesNameThePathAndTheType)
{
    EXPECT_NE(errorOf(R"({"camera": {"fov": "30"}})")
                  .find("scene.json: /camera/fov: expected a number, got string"),
              std::string::npos);
    EXPECT_NE(
        errorOf(R"({"camera": {"width": 10.5}})").find("/camera/width: expected an integer, got number"),
        std::string::npos);
    EXPECT_NE(errorOf(R"({"camera": {"eye": [1, 2]}})").find("/camera/eye: expected an array of 3 numbers"),
              std::string::npos);
    EXPECT_NE(
        errorOf(R"({"camera": {"eye": [1, "2", 3]}})").find("/camera/eye/1: expected a number, got string"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"effects": {"caps": 1}})").find("/effects/caps: expected true or false, got number"),
        std::string::npos);
    EXPECT_NE(errorOf(R"({"surfaces": {}})").find("/surfaces: expected an array, got object"),
              std::string::npos);
    EXPECT_NE(errorOf(R"([1, 2])").find("scene.json: (top level): expected an object, got array"),
              std::string::npos);
    // A null is only accepted where the field documents it.
    EXPECT_NE(errorOf(R"({"ambient": null})").find("/ambient: expected a number, got null"),
              std::string::npos);
}

TEST(SceneFile, ValuesOutOfRangeAreErrors)
{
    EXPECT_NE(errorOf(R"({"surfaces": [{"opacity": 1.5}]})").find("/surfaces/0/opacity: must be in [0, 1]"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"surfaces": [{"color": [1, -0.1, 0]}]})").find("/surfaces/0/color/1"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"camera": {"fov": 180}})").find("/camera/fov"), std::string::npos);
    EXPECT_NE(errorOf(R"({"camera": {"height": 0}})").find("/camera/height: must be in 1.."),
              std::string::npos);
    EXPECT_NE(
        errorOf(R"({"camera": {"eye": [1, 1, 1], "target": [1, 1, 1]}})").find("/camera: eye and target"),
        std::string::npos);
    EXPECT_NE(errorOf(R"({"camera": {"type": "orthografic"}})").find("(did you mean 'orthographic'?)"),
              std::string::npos);
    EXPECT_NE(
        errorOf(R"({"effects": {"texture": {"grid": "t", "range": [5, 1]}}})").find("/effects/texture/range"),
        std::string::npos);
    EXPECT_NE(errorOf(R"({"effects": {"texture": {}}})").find("/effects/texture: a texture needs"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"volume": {"raw": {"type": "uint12"}}})")
                  .find("/volume/raw/type: 'uint12' is not one of"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"volume": {"raw": {"dims": [4, 0, 4]}}})").find("/volume/raw/dims"),
              std::string::npos);
    EXPECT_NE(
        errorOf(R"({"lights": [{"type": "point", "direction": [0, 0, 1]}]})").find("/lights/0/direction"),
        std::string::npos);
}

TEST(SceneFile, ZeroNormalNamesTheCut)
{
    const std::string top = errorOf(R"({"cuts": [{"normal": [0, 1, 0]}, {"normal": [0, 0, 0]}]})");
    EXPECT_NE(top.find("/cuts/1/normal: cut 1 has a zero-length normal"), std::string::npos) << top;
    const std::string inSet =
        errorOf(R"({"cut_sets": [{"name": "x"}, {"name": "front", "cuts": [{"normal": [0.0, -0.0, 0]}]}]})");
    EXPECT_NE(inSet.find("/cut_sets/1/cuts/0/normal: cut 0 of cut set 'front' has a zero-length normal"),
              std::string::npos)
        << inSet;
}

TEST(SceneFile, CutsAreCheckedAgainstTheSurfaces)
{
    const std::string e = errorOf(R"({"surfaces": [{}, {}], "cuts": [{"surfaces": [1, 2]}]})");
    EXPECT_NE(e.find("/cuts/0/surfaces/1: surface index 2 out of range (the scene has 2 surfaces)"),
              std::string::npos)
        << e;
    EXPECT_NO_THROW(parseScene(R"({"surfaces": [{}, {}], "cuts": [{"surfaces": [1, 0]}]})", "s.json"));
    EXPECT_NE(
        errorOf(R"({"cut_sets": [{"name": "a"}, {"name": "a"}]})").find("/cut_sets/1/name: cut set name 'a'"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"cuts": [{"mode": "cut"}]})").find("/cuts/0/mode: 'cut' is not one of 'keep', 'carve'"),
        std::string::npos);
}

TEST(SceneFile, HitFinderForms)
{
    EXPECT_EQ(parseScene(R"({"hit_finder": "linear"})", "s").hitFinder.kind, HitFinderSpec::Kind::Linear);
    EXPECT_EQ(parseScene(R"({"hit_finder": "sampled:64"})", "s").hitFinder.samples, 64);
    EXPECT_EQ(parseScene(R"({"hit_finder": "sampled:1"})", "s").hitFinder.samples, 1);
    for (const char* bad :
         {"sampled:0", "sampled:65", "sampled:", "sampled", "sampled:8x", "sampled:-3", "cubic", "Linear"}) {
        const std::string e = errorOf(std::string(R"({"hit_finder": ")") + bad + "\"}");
        EXPECT_NE(e.find("scene.json: /hit_finder: "), std::string::npos) << e;
        EXPECT_NE(e.find(bad), std::string::npos) << e;
    }
    EXPECT_NE(errorOf(R"({"hit_finder": "sampled:0"})").find("1..64"), std::string::npos);
    for (const HitFinderSpec f :
         {HitFinderSpec{HitFinderSpec::Kind::Linear, 0}, HitFinderSpec{HitFinderSpec::Kind::Exact, 0},
          HitFinderSpec{HitFinderSpec::Kind::Sampled, 7}})
        EXPECT_EQ(parseHitFinderSpec(toString(f)), f);
}

TEST(SceneFile, SurfacesMayNotBeEmpty)
{
    EXPECT_NE(errorOf(R"({"surfaces": []})").find("scene.json: /surfaces: at least one surface is required"),
              std::string::npos);
}

TEST(SceneFile, PathAndGenerateAreExclusive)
{
    EXPECT_NE(errorOf(R"({"volume": {"path": "a.raw", "generate": "torus"}})")
                  .find("/volume: 'path' and 'generate'"),
              std::string::npos);
}

TEST(SceneFile, SyntaxErrorNamesLineAndColumn)
{
    // Line 4 holds the '}' that follows a trailing comma, in column 3.
    const std::string e = errorOf("{\n  \"camera\": {\n    \"fov\": 30,\n  }\n}\n");
    EXPECT_NE(e.find("scene.json: JSON syntax error at line 4, column 3"), std::string::npos) << e;
    const std::string first = errorOf("nope");
    EXPECT_NE(first.find("line 1, column"), std::string::npos) << first;
    const std::string empty = errorOf("");
    EXPECT_NE(empty.find("scene.json: JSON syntax error at line 1"), std::string::npos) << empty;
}

TEST(SceneFile, RelativePathsResolveAgainstTheSceneDirectory)
{
    const fs::path dir = isocut::testing::scratchDir();
    writeFile(dir / "scenes" / "a.json",
              R"({"volume": {"path": "../data/head.raw"},
                  "effects": {"texture": {"path": "tex/t.vdb"}},
                  "output": {"depth": "d.exr", "hits": "/abs/h.exr"}})");
    const Scene s = loadScene(dir / "scenes" / "a.json", dir / "out");
    EXPECT_EQ(s.volume.path, (dir / "data" / "head.raw").lexically_normal());
    EXPECT_EQ(s.effects.texture->path, (dir / "scenes" / "tex" / "t.vdb").lexically_normal());
    // Output paths go to the output directory, the default image included.
    EXPECT_EQ(s.output.depth, (dir / "out" / "d.exr").lexically_normal());
    EXPECT_EQ(s.output.image, (dir / "out" / "image.png").lexically_normal());
    EXPECT_EQ(s.output.hits, fs::path("/abs/h.exr"));
    EXPECT_TRUE(s.output.buffer.empty());

    // Absolute volume paths are kept; a loaded scene saved and loaded again is
    // the same scene.
    writeFile(dir / "b.json", R"({"volume": {"path": "/abs/vol.vdb"}})");
    EXPECT_EQ(loadScene(dir / "b.json").volume.path, fs::path("/abs/vol.vdb"));
    saveScene(s, dir / "scenes" / "saved.json");
    EXPECT_EQ(loadScene(dir / "scenes" / "saved.json", dir / "out"), s);
}

TEST(SceneFile, MissingFileIsAnError)
{
    const fs::path p = isocut::testing::scratchDir() / "missing.json";
    try {
        loadScene(p);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
    }
}

TEST(SceneFile, SurfacesWithoutColourTakeThePaletteInOrder)
{
    const Scene s = parseScene(R"({"surfaces": [{"threshold": 1}, {"threshold": 2}, {"color": [1, 0, 0]},
                                                {"threshold": 4}]})",
                               "scene.json");
    ASSERT_EQ(s.surfaces.size(), 4u);
    EXPECT_EQ(s.surfaces[0].color, kSurfacePalette[0]);
    EXPECT_EQ(s.surfaces[1].color, kSurfacePalette[1]);
    EXPECT_EQ(s.surfaces[2].color, glm::dvec3(1, 0, 0));
    EXPECT_EQ(s.surfaces[3].color, kSurfacePalette[3]);
    EXPECT_NE(s.surfaces[0].color, s.surfaces[1].color);
    // Saved, the colours are written out and come back the same.
    EXPECT_EQ(parseScene(sceneToJson(s), "saved.json"), s);
    // Every id below the limit has its own colour.
    for (std::size_t a = 0; a < std::size_t(kMaxSurfaces); ++a)
        for (std::size_t b = 0; b < a; ++b) EXPECT_NE(surfaceColour(a), surfaceColour(b)) << a << " " << b;
}

TEST(SceneFile, MoreSurfacesThanTheLimitAreRefused)
{
    std::string surfaces;
    for (int i = 0; i < kMaxSurfaces; ++i) surfaces += std::string(i ? "," : "") + "{}";
    EXPECT_EQ(parseScene("{\"surfaces\": [" + surfaces + "]}", "s.json").surfaces.size(),
              std::size_t(kMaxSurfaces));
    EXPECT_EQ(errorOf("{\"surfaces\": [" + surfaces + ",{}]}"),
              "scene.json: /surfaces: 65 surfaces, at most 64 (surface ids are 6 bits)");
}

TEST(SceneFile, RawTypeDefaultsToTheFileNameAndInsideIsChecked)
{
    EXPECT_EQ(Scene{}.volume.raw.type, "");
    EXPECT_EQ(Scene{}.volume.inside, "");
    EXPECT_EQ(parseScene(R"({"volume": {"raw": {"type": ""}}})", "s.json").volume.raw.type, "");
    EXPECT_NE(errorOf(R"({"volume": {"inside": "outside"}})").find("/volume/inside"), std::string::npos);
}

TEST(SceneFile, VolumeFormatSeriesAndFrame)
{
    const Scene s = parseScene(
        R"({"volume": {"path": "/data/ct", "format": "dicom", "series": "1.2.840.1", "frame": 3,
                       "keep_tilt": true}})",
        "s.json");
    EXPECT_TRUE(s.volume.keepTilt);
    EXPECT_FALSE(Scene{}.volume.keepTilt);
    EXPECT_NE(errorOf(R"({"volume": {"keep_tilt": 1}})").find("/volume/keep_tilt"), std::string::npos);
    EXPECT_EQ(s.volume.format, "dicom");
    EXPECT_EQ(s.volume.series, "1.2.840.1");
    EXPECT_EQ(s.volume.frame, 3);
    EXPECT_EQ(parseScene(sceneToJson(s), "saved.json"), s);
    EXPECT_EQ(Scene{}.volume.frame, std::nullopt);
    for (const char* f : {"nifti", "mha", "vti", "vtk"})
        EXPECT_EQ(
            parseScene(std::string(R"({"volume": {"format": ")") + f + R"("}})", "s.json").volume.format, f);
    EXPECT_NE(errorOf(R"({"volume": {"format": "dcm4"}})").find("/volume/format"), std::string::npos);
    EXPECT_NE(errorOf(R"({"volume": {"frame": -1}})").find("/volume/frame"), std::string::npos);
}
