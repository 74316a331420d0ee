#include "scene/scene_file.h"

#include "scene/json_reader.h"
#include "util/atomic_file.h"
#include "util/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace isocut {

namespace fs = std::filesystem;
using nlohmann::json;
using ordered_json = nlohmann::ordered_json;

namespace {

// Enum spellings, indexed by the enum's value. One table serves reading and
// writing, so the two cannot drift apart.
constexpr std::string_view kCameraKinds[] = {"perspective", "orthographic"};
constexpr std::string_view kLightKinds[] = {"directional", "point"};
constexpr std::string_view kCutModes[] = {"keep", "carve"};
constexpr std::string_view kNormalMethods[] = {"paper", "analytic"};
constexpr std::string_view kTraversals[] = {"flat", "hdda", "auto"};
constexpr std::string_view kCapColors[] = {"surface", "density"};

// Names other modules implement: volume/ the formats and voxel types, shade/
// the colour maps. Checked here so that a typo is reported with its path.
constexpr std::string_view kFormats[] = {"",      "raw",   "stanford", "nrrd", "vdb", "tiff",
                                         "dicom", "nifti", "mha",      "vti",  "vtk"};
// "" = the type the file name states ("name_XxYxZ_uint16.raw"), else uint8.
constexpr std::string_view kRawTypes[] = {"",       "uint8", "int8",    "uint16", "int16",
                                          "uint32", "int32", "float32", "float64"};
constexpr std::string_view kInsides[] = {"", "above", "below"};
constexpr std::string_view kEndians[] = {"little", "big"};
constexpr std::string_view kColormaps[] = {"viridis", "gray", "hot", "coolwarm"};

template <class E, std::size_t N> E readEnum(const JsonReader& r, const std::string_view (&names)[N])
{
    return static_cast<E>(r.oneOf(names));
}

template <class E, std::size_t N> std::string enumName(E e, const std::string_view (&names)[N])
{
    return std::string(names[static_cast<std::size_t>(e)]);
}

// Reads key into out with read(member) when the key is present.
template <class T, class F> void field(const JsonReader& obj, std::string_view key, T& out, F read)
{
    if (obj.has(key)) out = read(obj.member(key));
}

// A key whose null means "not given".
template <class T, class F>
void optionalField(const JsonReader& obj, std::string_view key, std::optional<T>& out, F read)
{
    if (!obj.has(key)) return;
    const JsonReader v = obj.member(key);
    if (v.isNull())
        out.reset();
    else
        out = read(v);
}

glm::dvec3 unitColor(const JsonReader& r)
{
    const glm::dvec3 c = r.vec3();
    for (int i = 0; i < 3; ++i) r.element(std::size_t(i)).numberIn(0.0, 1.0);
    return c;
}

glm::dvec3 nonZeroVector(const JsonReader& r, const std::string& what)
{
    const glm::dvec3 v = r.vec3();
    if (v.x == 0.0 && v.y == 0.0 && v.z == 0.0) r.fail(what + " has zero length");
    return v;
}

template <std::size_t N> std::array<double, N> positiveArray(const JsonReader& r)
{
    if (r.arraySize() != N)
        r.fail("expected an array of " + std::to_string(N) + " numbers, got " +
               std::to_string(r.arraySize()) + " elements");
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = r.element(i).positive();
    return a;
}

template <std::size_t N> std::array<int, N> intArray(const JsonReader& r, long long lo, long long hi)
{
    if (r.arraySize() != N)
        r.fail("expected an array of " + std::to_string(N) + " integers, got " +
               std::to_string(r.arraySize()) + " elements");
    std::array<int, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = int(r.element(i).integer(lo, hi));
    return a;
}

std::string oneOfString(const JsonReader& r, std::span<const std::string_view> names)
{
    return std::string(names[r.oneOf(names)]);
}

fs::path resolve(const fs::path& p, const fs::path& base)
{
    if (p.empty() || p.is_absolute() || base.empty()) return p;
    return (base / p).lexically_normal();
}

// ---- reading ----------------------------------------------------------------

RawSpec readRaw(const JsonReader& r)
{
    r.expectObject({"dims", "type", "endian", "offset", "spacing", "gzip"});
    RawSpec raw;
    field(r, "dims", raw.dims, [](const JsonReader& v) { return intArray<3>(v, 0, 1 << 30); });
    field(r, "type", raw.type, [](const JsonReader& v) { return oneOfString(v, kRawTypes); });
    field(r, "endian", raw.endian, [](const JsonReader& v) { return oneOfString(v, kEndians); });
    field(r, "offset", raw.offset,
          [](const JsonReader& v) { return std::uint64_t(v.integer(0, 1ll << 62)); });
    field(r, "spacing", raw.spacing, positiveArray<3>);
    field(r, "gzip", raw.gzip, [](const JsonReader& v) { return v.boolean(); });
    return raw;
}

StanfordSpec readStanford(const JsonReader& r)
{
    r.expectObject({"dims", "spacing"});
    StanfordSpec s;
    field(r, "dims", s.dims, [](const JsonReader& v) { return intArray<2>(v, 1, 1 << 20); });
    field(r, "spacing", s.spacing, positiveArray<3>);
    return s;
}

VolumeSpec readVolume(const JsonReader& r, const fs::path& baseDir)
{
    r.expectObject({"path", "format", "grid", "inside", "raw", "stanford", "replace_nonfinite", "generate",
                    "series", "frame", "keep_tilt"});
    VolumeSpec v;
    field(r, "path", v.path, [](const JsonReader& x) { return fs::path(x.string()); });
    field(r, "format", v.format, [](const JsonReader& x) { return oneOfString(x, kFormats); });
    field(r, "grid", v.grid, [](const JsonReader& x) { return x.string(); });
    field(r, "inside", v.inside, [](const JsonReader& x) { return oneOfString(x, kInsides); });
    field(r, "raw", v.raw, readRaw);
    field(r, "stanford", v.stanford, readStanford);
    optionalField(r, "replace_nonfinite", v.replaceNonfinite, [](const JsonReader& x) { return x.number(); });
    field(r, "generate", v.generate, [](const JsonReader& x) { return x.string(); });
    field(r, "series", v.series, [](const JsonReader& x) { return x.string(); });
    optionalField(r, "frame", v.frame,
                  [](const JsonReader& x) { return (long long)x.integer(0, 1LL << 40); });
    field(r, "keep_tilt", v.keepTilt, [](const JsonReader& x) { return x.boolean(); });
    if (!v.path.empty() && !v.generate.empty()) r.fail("'path' and 'generate' are mutually exclusive");
    // Raw dims are all given or all 0 (taken from the file name).
    const auto zeros = std::count(v.raw.dims.begin(), v.raw.dims.end(), 0);
    if (zeros != 0 && zeros != 3)
        r.member("raw").member("dims").fail("give every dimension, or none (all 0)");
    v.path = resolve(v.path, baseDir);
    return v;
}

SurfaceSpec readSurface(const JsonReader& r, std::size_t index)
{
    r.expectObject({"threshold", "color", "opacity", "name"});
    SurfaceSpec s;
    s.color = surfaceColour(index);
    optionalField(r, "threshold", s.threshold, [](const JsonReader& x) { return x.number(); });
    field(r, "color", s.color, unitColor);
    field(r, "opacity", s.opacity, [](const JsonReader& x) { return x.numberIn(0.0, 1.0); });
    field(r, "name", s.name, [](const JsonReader& x) { return x.string(); });
    return s;
}

CameraSpec readCamera(const JsonReader& r)
{
    r.expectObject({"type", "eye", "target", "up", "fov", "view_width", "width", "height"});
    CameraSpec c;
    field(r, "type", c.type, [](const JsonReader& x) { return readEnum<CameraSpec::Type>(x, kCameraKinds); });
    optionalField(r, "eye", c.eye, [](const JsonReader& x) { return x.vec3(); });
    optionalField(r, "target", c.target, [](const JsonReader& x) { return x.vec3(); });
    field(r, "up", c.up, [](const JsonReader& x) { return nonZeroVector(x, "up vector"); });
    field(r, "fov", c.fov, [](const JsonReader& x) {
        const double f = x.number();
        if (!(f > 0.0 && f < 180.0))
            x.fail("must lie strictly between 0 and 180 degrees, got " + x.raw().dump());
        return f;
    });
    optionalField(r, "view_width", c.viewWidth, [](const JsonReader& x) { return x.positive(); });
    field(r, "width", c.width, [](const JsonReader& x) { return int(x.integer(1, 1 << 16)); });
    field(r, "height", c.height, [](const JsonReader& x) { return int(x.integer(1, 1 << 16)); });
    if (c.eye && c.target && *c.eye == *c.target) r.fail("eye and target are the same point");
    return c;
}

LightSpec readLight(const JsonReader& r)
{
    r.expectObject({"type", "direction", "position", "color", "intensity"});
    LightSpec l;
    field(r, "type", l.type, [](const JsonReader& x) { return readEnum<LightSpec::Type>(x, kLightKinds); });
    optionalField(r, "direction", l.direction,
                  [](const JsonReader& x) { return nonZeroVector(x, "direction"); });
    optionalField(r, "position", l.position, [](const JsonReader& x) { return x.vec3(); });
    field(r, "color", l.color, unitColor);
    field(r, "intensity", l.intensity, [](const JsonReader& x) { return x.nonNegative(); });
    if (l.type == LightSpec::Type::Directional && l.position)
        r.member("position").fail("a directional light has a direction, not a position");
    if (l.type == LightSpec::Type::Point && l.direction)
        r.member("direction").fail("a point light has a position, not a direction");
    return l;
}

MaterialSpec readMaterial(const JsonReader& r)
{
    r.expectObject({"diffuse", "specular", "shininess", "two_sided"});
    MaterialSpec m;
    field(r, "diffuse", m.diffuse, [](const JsonReader& x) { return x.nonNegative(); });
    field(r, "specular", m.specular, [](const JsonReader& x) { return x.nonNegative(); });
    field(r, "shininess", m.shininess, [](const JsonReader& x) { return x.positive(); });
    field(r, "two_sided", m.twoSided, [](const JsonReader& x) { return x.boolean(); });
    return m;
}

// what: how messages name this cut ("cut 2", "cut 1 of cut set 'front'").
CutPlaneSpec readCut(const JsonReader& r, const std::string& what, std::size_t surfaceCount)
{
    r.expectObject({"point", "normal", "mode", "region", "surfaces"});
    CutPlaneSpec c;
    field(r, "point", c.point, [](const JsonReader& x) { return x.vec3(); });
    field(r, "normal", c.normal, [&](const JsonReader& x) {
        const glm::dvec3 n = x.vec3();
        if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) x.fail(what + " has a zero-length normal");
        return n;
    });
    field(r, "mode", c.mode, [](const JsonReader& x) { return readEnum<CutPlaneSpec::Mode>(x, kCutModes); });
    field(r, "region", c.region, [](const JsonReader& x) { return int(x.integer(0, 1 << 30)); });
    optionalField(r, "surfaces", c.surfaces, [&](const JsonReader& x) {
        std::vector<int> ids;
        for (std::size_t i = 0; i < x.arraySize(); ++i) {
            const JsonReader e = x.element(i);
            if (!e.raw().is_number_integer()) e.integer(0, 0);  // reports the type
            const long long id = e.raw().get<long long>();
            if (id < 0 || std::uint64_t(id) >= surfaceCount)
                e.fail("surface index " + e.raw().dump() + " out of range (the scene has " +
                       std::to_string(surfaceCount) + " surface" + (surfaceCount == 1 ? "" : "s") + ")");
            ids.push_back(int(id));
        }
        return ids;
    });
    return c;
}

std::vector<CutPlaneSpec> readCuts(const JsonReader& r, const std::string& suffix, std::size_t surfaceCount)
{
    std::vector<CutPlaneSpec> cuts;
    for (std::size_t i = 0; i < r.arraySize(); ++i)
        cuts.push_back(readCut(r.element(i), "cut " + std::to_string(i) + suffix, surfaceCount));
    return cuts;
}

TextureSpec readTexture(const JsonReader& r, const fs::path& baseDir)
{
    r.expectObject({"grid", "path", "colormap", "range"});
    TextureSpec t;
    field(r, "grid", t.grid, [](const JsonReader& x) { return x.string(); });
    field(r, "path", t.path, [](const JsonReader& x) { return fs::path(x.string()); });
    field(r, "colormap", t.colormap, [](const JsonReader& x) { return oneOfString(x, kColormaps); });
    optionalField(r, "range", t.range, [](const JsonReader& x) {
        if (x.arraySize() != 2)
            x.fail("expected [lo, hi], got " + std::to_string(x.arraySize()) + " elements");
        const std::array<double, 2> range{x.element(0).number(), x.element(1).number()};
        if (!(range[0] < range[1])) x.fail("lo must be below hi, got " + x.raw().dump());
        return range;
    });
    if (t.grid.empty() && t.path.empty()) r.fail("a texture needs a 'grid' or a 'path'");
    t.path = resolve(t.path, baseDir);
    return t;
}

EffectsSpec readEffects(const JsonReader& r, const fs::path& baseDir)
{
    r.expectObject(
        {"shading", "texture", "caps", "cap_color", "relight", "translucency", "max_hits_per_ray"});
    EffectsSpec e;
    field(r, "shading", e.shading, [](const JsonReader& x) { return x.boolean(); });
    optionalField(r, "texture", e.texture, [&](const JsonReader& x) { return readTexture(x, baseDir); });
    field(r, "caps", e.caps, [](const JsonReader& x) { return x.boolean(); });
    field(r, "cap_color", e.capColor,
          [](const JsonReader& x) { return readEnum<EffectsSpec::CapColor>(x, kCapColors); });
    field(r, "relight", e.relight, [](const JsonReader& x) { return x.boolean(); });
    field(r, "translucency", e.translucency, [](const JsonReader& x) { return x.boolean(); });
    field(r, "max_hits_per_ray", e.maxHitsPerRay,
          [](const JsonReader& x) { return int(x.integer(0, 1 << 20)); });
    return e;
}

OutputSpec readOutput(const JsonReader& r)
{
    r.expectObject({"image", "depth", "hits", "buffer"});
    OutputSpec o;
    const auto path = [](const JsonReader& x) { return fs::path(x.string()); };
    field(r, "image", o.image, path);
    field(r, "depth", o.depth, path);
    field(r, "hits", o.hits, path);
    field(r, "buffer", o.buffer, path);
    return o;
}

Scene readScene(const JsonReader& r, const fs::path& baseDir, const fs::path& outputDir)
{
    r.expectObject({"volume", "surfaces", "camera", "lights", "ambient", "material", "cuts", "cut_sets",
                    "measurements", "hit_finder", "normals", "traversal", "effects", "output"});
    Scene s;
    field(r, "volume", s.volume, [&](const JsonReader& x) { return readVolume(x, baseDir); });
    field(r, "surfaces", s.surfaces, [](const JsonReader& x) {
        if (x.arraySize() == 0) x.fail("at least one surface is required");
        if (x.arraySize() > std::size_t(kMaxSurfaces))
            x.fail(std::to_string(x.arraySize()) + " surfaces, at most " + std::to_string(kMaxSurfaces) +
                   " (surface ids are 6 bits)");
        std::vector<SurfaceSpec> out;
        for (std::size_t i = 0; i < x.arraySize(); ++i) out.push_back(readSurface(x.element(i), i));
        return out;
    });
    field(r, "camera", s.camera, readCamera);
    field(r, "lights", s.lights, [](const JsonReader& x) {
        std::vector<LightSpec> out;
        for (std::size_t i = 0; i < x.arraySize(); ++i) out.push_back(readLight(x.element(i)));
        return out;
    });
    field(r, "ambient", s.ambient, [](const JsonReader& x) { return x.nonNegative(); });
    field(r, "material", s.material, readMaterial);
    // Cuts name surfaces by index, so they are read after the surfaces.
    const std::size_t surfaceCount = s.surfaces.size();
    field(r, "cuts", s.cuts, [&](const JsonReader& x) { return readCuts(x, "", surfaceCount); });
    field(r, "cut_sets", s.cutSets, [&](const JsonReader& x) {
        std::vector<CutSetSpec> sets;
        std::set<std::string> names;
        for (std::size_t i = 0; i < x.arraySize(); ++i) {
            const JsonReader e = x.element(i);
            e.expectObject({"name", "cuts"});
            CutSetSpec set;
            field(e, "name", set.name, [](const JsonReader& n) { return n.string(); });
            if (!set.name.empty() && !names.insert(set.name).second)
                e.member("name").fail("cut set name '" + set.name + "' is used twice");
            const std::string suffix =
                " of cut set " + (set.name.empty() ? std::to_string(i) : "'" + set.name + "'");
            field(e, "cuts", set.cuts,
                  [&](const JsonReader& c) { return readCuts(c, suffix, surfaceCount); });
            sets.push_back(std::move(set));
        }
        return sets;
    });
    field(r, "measurements", s.measurements, [](const JsonReader& x) {
        std::vector<MeasurementSpec> out;
        for (std::size_t i = 0; i < x.arraySize(); ++i) {
            const JsonReader e = x.element(i);
            e.expectObject({"a", "b", "name"});
            MeasurementSpec m;
            field(e, "a", m.a, [](const JsonReader& v) { return v.vec3(); });
            field(e, "b", m.b, [](const JsonReader& v) { return v.vec3(); });
            field(e, "name", m.name, [](const JsonReader& n) { return n.string(); });
            out.push_back(std::move(m));
        }
        return out;
    });
    field(r, "hit_finder", s.hitFinder, [](const JsonReader& x) {
        try {
            return parseHitFinderSpec(x.string());
        } catch (const Error& e) {
            x.fail(e.what());
        }
    });
    field(r, "normals", s.normals,
          [](const JsonReader& x) { return readEnum<Scene::Normals>(x, kNormalMethods); });
    field(r, "traversal", s.traversal,
          [](const JsonReader& x) { return readEnum<Scene::Traversal>(x, kTraversals); });
    field(r, "effects", s.effects, [&](const JsonReader& x) { return readEffects(x, baseDir); });
    field(r, "output", s.output, readOutput);
    // Defaults too: the default image lands in the output directory.
    for (fs::path* p : {&s.output.image, &s.output.depth, &s.output.hits, &s.output.buffer})
        *p = resolve(*p, outputDir);
    return s;
}

// nlohmann reports the byte offset of the failing character; line and column
// are what a person editing the file needs.
[[noreturn]] void syntaxError(std::string_view text, const std::string& name, const json::parse_error& e)
{
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + at, '\n'));
    const std::size_t lineStart = text.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t column = lineStart == std::string_view::npos || at == 0 ? at + 1 : at - lineStart;
    // Keep nlohmann's explanation, drop its own position prefix.
    std::string detail = e.what();
    const std::size_t colon = detail.find(": ", detail.find("parse error"));
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    throw Error(name + ": JSON syntax error at line " + std::to_string(line) + ", column " +
                std::to_string(column) + ": " + detail);
}

// ---- writing ----------------------------------------------------------------

ordered_json vec(const glm::dvec3& v)
{
    return ordered_json::array({v.x, v.y, v.z});
}

template <class T, class F> ordered_json orNull(const std::optional<T>& v, F write)
{
    return v ? write(*v) : ordered_json(nullptr);
}

ordered_json cutsJson(const std::vector<CutPlaneSpec>& cuts)
{
    ordered_json a = ordered_json::array();
    for (const CutPlaneSpec& c : cuts) {
        ordered_json j;
        j["point"] = vec(c.point);
        j["normal"] = vec(c.normal);
        j["mode"] = enumName(c.mode, kCutModes);
        j["region"] = c.region;
        j["surfaces"] = orNull(c.surfaces, [](const std::vector<int>& s) { return ordered_json(s); });
        a.push_back(std::move(j));
    }
    return a;
}

// nlohmann's dump(2) puts every array element on its own line; a scene reads
// better with vectors on one line ("eye": [0.0, -3.2, 2.4]), so arrays of
// scalars stay inline and only objects and arrays of objects are broken.
void pretty(const ordered_json& j, std::string& out, int indent)
{
    const auto scalarArray = [](const ordered_json& a) {
        return std::all_of(a.begin(), a.end(), [](const ordered_json& e) { return e.is_primitive(); });
    };
    const std::string pad(std::size_t(indent + 2), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        std::size_t i = 0;
        for (const auto& [key, value] : j.items()) {
            out += pad + ordered_json(key).dump() + ": ";
            pretty(value, out, indent + 2);
            out += ++i < j.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + "}";
    } else if (j.is_array() && !j.empty() && !scalarArray(j)) {
        out += "[\n";
        for (std::size_t i = 0; i < j.size(); ++i) {
            out += pad;
            pretty(j[i], out, indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + "]";
    } else if (j.is_array()) {
        out += "[";
        for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
        out += "]";
    } else {
        out += j.dump();
    }
}

fs::path absoluteDir(const fs::path& dir)
{
    return dir.empty() ? dir : fs::absolute(dir).lexically_normal();
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& name, const fs::path& baseDir,
                 const fs::path& outputDir)
{
    json doc;
    try {
        doc = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        syntaxError(text, name, e);
    } catch (const json::exception& e) {
        // Not a syntax error but still bad input, e.g. out_of_range 406 for a
        // number beyond double ("1e400"); found by fuzz_scene.
        throw Error(name + ": invalid JSON: " + e.what());
    }
    return readScene(JsonReader(doc, name), absoluteDir(baseDir), absoluteDir(outputDir));
}

Scene loadScene(const fs::path& file, const fs::path& outputDir)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string() + ": cannot open scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(file.string() + ": read error");
    fs::path dir = file.parent_path();
    if (dir.empty()) dir = ".";
    return parseScene(text.str(), file.string(), dir, outputDir);
}

std::string sceneToJson(const Scene& s)
{
    ordered_json j;

    const VolumeSpec& v = s.volume;
    ordered_json vol;
    vol["path"] = v.path.string();
    vol["format"] = v.format;
    vol["grid"] = v.grid;
    vol["inside"] = v.inside;
    vol["raw"] = {{"dims", v.raw.dims},     {"type", v.raw.type},       {"endian", v.raw.endian},
                  {"offset", v.raw.offset}, {"spacing", v.raw.spacing}, {"gzip", v.raw.gzip}};
    vol["stanford"] = {{"dims", v.stanford.dims}, {"spacing", v.stanford.spacing}};
    vol["replace_nonfinite"] = orNull(v.replaceNonfinite, [](double x) { return ordered_json(x); });
    vol["generate"] = v.generate;
    vol["series"] = v.series;
    vol["frame"] = orNull(v.frame, [](long long x) { return ordered_json(x); });
    vol["keep_tilt"] = v.keepTilt;
    j["volume"] = std::move(vol);

    j["surfaces"] = ordered_json::array();
    for (const SurfaceSpec& sf : s.surfaces)
        j["surfaces"].push_back(
            {{"threshold", orNull(sf.threshold, [](double x) { return ordered_json(x); })},
             {"color", vec(sf.color)},
             {"opacity", sf.opacity},
             {"name", sf.name}});

    const CameraSpec& c = s.camera;
    j["camera"] = {{"type", enumName(c.type, kCameraKinds)},
                   {"eye", orNull(c.eye, vec)},
                   {"target", orNull(c.target, vec)},
                   {"up", vec(c.up)},
                   {"fov", c.fov},
                   {"view_width", orNull(c.viewWidth, [](double x) { return ordered_json(x); })},
                   {"width", c.width},
                   {"height", c.height}};

    j["lights"] = ordered_json::array();
    for (const LightSpec& l : s.lights) {
        ordered_json lj;
        lj["type"] = enumName(l.type, kLightKinds);
        if (l.type == LightSpec::Type::Directional)
            lj["direction"] = orNull(l.direction, vec);
        else
            lj["position"] = orNull(l.position, vec);
        lj["color"] = vec(l.color);
        lj["intensity"] = l.intensity;
        j["lights"].push_back(std::move(lj));
    }
    j["ambient"] = s.ambient;
    j["material"] = {{"diffuse", s.material.diffuse},
                     {"specular", s.material.specular},
                     {"shininess", s.material.shininess},
                     {"two_sided", s.material.twoSided}};
    j["cuts"] = cutsJson(s.cuts);
    j["cut_sets"] = ordered_json::array();
    for (const CutSetSpec& set : s.cutSets)
        j["cut_sets"].push_back({{"name", set.name}, {"cuts", cutsJson(set.cuts)}});
    j["measurements"] = ordered_json::array();
    for (const MeasurementSpec& m : s.measurements)
        j["measurements"].push_back({{"a", vec(m.a)}, {"b", vec(m.b)}, {"name", m.name}});
    j["hit_finder"] = toString(s.hitFinder);
    j["normals"] = enumName(s.normals, kNormalMethods);
    j["traversal"] = enumName(s.traversal, kTraversals);

    const EffectsSpec& e = s.effects;
    j["effects"] = {{"shading", e.shading},
                    {"texture", orNull(e.texture,
                                       [](const TextureSpec& t) {
                                           return ordered_json{
                                               {"grid", t.grid},
                                               {"path", t.path.string()},
                                               {"colormap", t.colormap},
                                               {"range", orNull(t.range, [](const std::array<double, 2>& r) {
                                                    return ordered_json(r);
                                                })}};
                                       })},
                    {"caps", e.caps},
                    {"cap_color", enumName(e.capColor, kCapColors)},
                    {"relight", e.relight},
                    {"translucency", e.translucency},
                    {"max_hits_per_ray", e.maxHitsPerRay}};
    j["output"] = {{"image", s.output.image.string()},
                   {"depth", s.output.depth.string()},
                   {"hits", s.output.hits.string()},
                   {"buffer", s.output.buffer.string()}};
    std::string text;
    pretty(j, text, 0);
    return text + "\n";
}

void saveScene(const Scene& scene, const fs::path& file)
{
    const std::string text = sceneToJson(scene);
    writeAtomically(file, [&](const fs::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw Error(file.string() + ": cannot write scene file");
    });
}

}  // namespace isocut
