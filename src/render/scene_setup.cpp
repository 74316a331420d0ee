#include "render/scene_setup.h"

#include "camera/fingerprint.h"
#include "camera/framing.h"
#include "render/render_volume.h"
#include "scene/scene_file.h"
#include "transverse/converted_file.h"
#include "util/error.h"
#include "util/limits.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"
#include "volume/open_volume.h"
#include "volume/value_stats.h"
#include "volume/voxel_type.h"

#include <glm/geometric.hpp>

namespace isocut {

namespace {

struct OpenedVolume {
    openvdb::FloatGrid::Ptr density;
    std::vector<openvdb::MaskGrid::Ptr> masks;  // from a converted file
    std::optional<double> defaultThreshold;
    std::string source;
};

// A generated volume, or its voxels within clip (generated whole, then cropped:
// generators are the small test volumes).
openvdb::FloatGrid::Ptr generatedGrid(const GeneratorSpec& g, const openvdb::CoordBBox* clip)
{
    DenseVolume v = generate(g);
    if (!clip) return makeDensityGrid(v);
    const VoxelBox b = leafAlignedBox({clip->min().x(), clip->min().y(), clip->min().z()},
                                      {clip->max().x(), clip->max().y(), clip->max().z()},
                                      {v.dims[0], v.dims[1], v.dims[2]});
    return makeDensityGrid(cropVolume(v, b.lo, b.dims), openvdb::Coord(b.lo[0], b.lo[1], b.lo[2]));
}

VolumeRequest requestFor(const VolumeSpec& v)
{
    VolumeRequest req;
    req.path = v.path;
    req.format = v.format;
    req.gridName = v.grid;
    req.inside = v.inside;
    if (v.replaceNonfinite) req.replaceNonFinite = float(*v.replaceNonfinite);
    req.series = v.series;
    req.frame = v.frame;
    req.keepTilt = v.keepTilt;
    const std::string format = v.format.empty() ? volumeFormatFor(v.path) : v.format;
    if (format == "raw") {
        // What the scene states; the rest from the file name (openVolume's rule,
        // the one isocut-convert's flags follow too).
        req.raw.dims = {v.raw.dims[0], v.raw.dims[1], v.raw.dims[2]};
        if (!v.raw.type.empty()) req.rawType = parseVoxelType(v.raw.type);
        req.rawOrder = parseByteOrder(v.raw.endian);
        req.raw.headerBytes = v.raw.offset;
        req.raw.spacing = v.raw.spacing;
    } else if (format == "stanford") {
        req.stanford.width = v.stanford.dims[0];
        req.stanford.height = v.stanford.dims[1];
        req.stanford.spacing = v.stanford.spacing;
    }
    return req;
}

// clip: a brick's voxels only (VolumeRequest::clip); a converted file's masks
// are then not read (the brick classifies its own cubes).
OpenedVolume openSceneVolume(const VolumeSpec& v, const openvdb::CoordBBox* clip = nullptr)
{
    OpenedVolume out;
    if (!v.generate.empty() || v.path.empty()) {
        // With no path, the embedded default volume: the paper's nested spheres.
        const GeneratorSpec g = parseGeneratorSpec(v.generate.empty() ? "nested:res=128" : v.generate);
        out.density = generatedGrid(g, clip);
        if (!v.generate.empty()) applyInside(*out.density, v.inside);
        out.defaultThreshold = g.threshold;
        out.source = g.source;
        return out;
    }
    VolumeRequest req = requestFor(v);
    const std::string format = v.format.empty() ? volumeFormatFor(v.path) : v.format;
    if (format == "vdb" && clip) {
        // A brick: its part of the density; the masks' thresholds from the
        // file's metadata (the brick classifies its own cubes).
        req.clip = *clip;
        out.density = openVolume(req);
        const ConvertedHeader h = readConvertedHeader(v.path, v.grid);
        if (!h.thresholds.empty() && insideBelow(*out.density) == h.insideBelow)
            out.defaultThreshold = thresholdFor(*out.density, h.thresholds.front());
    } else if (format == "vdb") {
        // A converted file brings its masks along (with its "density" grid).
        ConvertedVolume cv = readConverted(v.path, v.grid, req.replaceNonFinite);
        const bool wasBelow = insideBelow(*cv.density);
        applyInside(*cv.density, v.inside);
        out.density = cv.density;
        // Masks classified on the other side of the field are not these surfaces.
        if (insideBelow(*cv.density) == wasBelow) out.masks = cv.masks;
        const auto Ts = ConvertedVolume{cv.density, out.masks}.thresholds();
        if (!Ts.empty()) out.defaultThreshold = thresholdFor(*out.density, Ts.front());
    } else {
        if (clip) req.clip = *clip;
        out.density = openVolume(req);
    }
    out.source = v.path.filename().string();
    return out;
}

glm::vec3 toVec3(const glm::dvec3& v)
{
    return glm::vec3(v);
}

}  // namespace

Camera sceneCamera(const CameraSpec& spec, const RenderVolume& volume)
{
    Camera cam;
    cam.projection =
        spec.type == CameraSpec::Type::Orthographic ? Projection::Orthographic : Projection::Perspective;
    cam.up = spec.up;
    cam.fovYDegrees = spec.fov;
    cam.width = spec.width;
    cam.height = spec.height;
    const WorldBox box = volume.worldBox();
    cam.target = spec.target ? *spec.target : box.centre();
    if (spec.eye) {
        cam.eye = *spec.eye;
        if (spec.viewWidth) {
            cam.viewWidth = *spec.viewWidth;
        } else {
            // Frame the box from where the eye is, keeping the eye's direction.
            const Camera framed = frameBox(cam, box, cam.eye - cam.target);
            cam.viewWidth = framed.viewWidth;
        }
    } else {
        cam.eye = cam.target + glm::dvec3(0, 0, 1);
        cam = frameBox(cam, box, glm::dvec3(0, 0, 1));
        if (spec.target) {
            const glm::dvec3 shift = *spec.target - cam.target;
            cam.eye += shift;
            cam.target += shift;
        }
        if (spec.viewWidth) cam.viewWidth = *spec.viewWidth;
    }
    validate(cam);
    return cam;
}

Lighting sceneLighting(const Scene& scene)
{
    Lighting l;
    l.ambient = float(scene.ambient);
    l.lights.clear();
    for (const LightSpec& s : scene.lights) {
        Light light;
        light.colour = Rgb{float(s.color.x), float(s.color.y), float(s.color.z)};
        light.intensity = float(s.intensity);
        if (s.type == LightSpec::Type::Point) {
            light.type = Light::Type::Point;
            // "At the eye" is resolved by the caller when it knows the camera.
            light.position = s.position ? toVec3(*s.position) : glm::vec3(0.f);
        } else if (s.direction) {
            light.direction = -toVec3(*s.direction);  // the scene says where the light travels
        }
        l.lights.push_back(light);
    }
    return l;
}

std::uint64_t bufferFingerprint(const Scene& scene, const Camera& camera)
{
    Scene s = scene;
    s.cuts.clear();
    s.cutSets.clear();
    s.measurements.clear();  // drawn over the image, no part of the hits
    s.output = OutputSpec{};
    const std::string text = sceneToJson(s);
    std::uint64_t h = 1469598103934665603ull ^ fingerprint(camera);
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
}

CutSet sceneCuts(const std::vector<CutPlaneSpec>& specs)
{
    std::vector<CutPlane> planes;
    for (const CutPlaneSpec& c : specs) {
        CutPlane p;
        p.point = c.point;
        p.normal = c.normal;
        p.mode = c.mode == CutPlaneSpec::Mode::Carve ? CutMode::Carve : CutMode::Keep;
        p.region = c.region;
        if (c.surfaces) p.surfaces = surfaceMask(*c.surfaces);
        planes.push_back(p);
    }
    return CutSet(std::move(planes));
}

Material sceneMaterial(const MaterialSpec& s)
{
    Material m;
    m.diffuse = float(s.diffuse);
    m.specular = float(s.specular);
    m.shininess = float(s.shininess);
    m.twoSided = s.twoSided;
    return m;
}

void applySceneOptions(CastOptions& o, const Scene& scene, const Camera& camera)
{
    o.finder = HitFinder::parse(toString(scene.hitFinder));
    o.traversal = scene.traversal == Scene::Traversal::Flat   ? TraversalKind::Flat
                  : scene.traversal == Scene::Traversal::Hdda ? TraversalKind::Hierarchical
                                                              : TraversalKind::Auto;
    o.normals = scene.normals == Scene::Normals::Paper ? NormalMethod::Paper : NormalMethod::Analytic;
    o.shading = scene.effects.shading;
    o.lighting = sceneLighting(scene);
    for (std::size_t i = 0; i < o.lighting.lights.size(); ++i)
        if (scene.lights[i].type == LightSpec::Type::Point && !scene.lights[i].position)
            o.lighting.lights[i].position = glm::vec3(camera.eye);
    o.material = sceneMaterial(scene.material);
    o.looks.clear();
    for (const SurfaceSpec& s : scene.surfaces)
        o.looks.push_back({Rgb{float(s.color.x), float(s.color.y), float(s.color.z)}, float(s.opacity)});
    o.cuts = sceneCuts(scene.cuts);
    o.caps = scene.effects.caps;
    o.capColour =
        scene.effects.capColor == EffectsSpec::CapColor::Density ? CapColour::Density : CapColour::Surface;
    o.translucency = scene.effects.translucency;
    o.relight = scene.effects.relight;
    o.maxHitsPerRay = scene.effects.maxHitsPerRay;
}

openvdb::CoordBBox sceneVolumeDomain(const Scene& scene)
{
    initOpenVDB();
    const VolumeSpec& v = scene.volume;
    if (!v.generate.empty() || v.path.empty()) {
        const GeneratorSpec g = parseGeneratorSpec(v.generate.empty() ? "nested:res=128" : v.generate);
        return openvdb::CoordBBox(openvdb::Coord(0),
                                  openvdb::Coord(g.grid.res[0] - 1, g.grid.res[1] - 1, g.grid.res[2] - 1));
    }
    return volumeDomain(requestFor(v));
}

namespace {

PreparedScene prepareOpened(const Scene& scene, OpenedVolume opened, const BrickRegion* brick);

}  // namespace

PreparedScene prepareScene(const Scene& scene)
{
    initOpenVDB();
    return prepareOpened(scene, openSceneVolume(scene.volume), nullptr);
}

PreparedScene prepareBrickScene(const Scene& scene, const BrickRegion& region,
                                const openvdb::CoordBBox& voxels)
{
    initOpenVDB();
    if (scene.effects.texture)
        throw Error("a texture is not yet cast over bricks (it would need bricks of its own volume): render "
                    "it in one process");
    // An empty brick still needs the volume's transform (its camera, its
    // merge order): it reads one voxel.
    const openvdb::CoordBBox read =
        voxels.empty() ? openvdb::CoordBBox(region.domain.min(), region.domain.min()) : voxels;
    return prepareOpened(scene, openSceneVolume(scene.volume, &read), &region);
}

namespace {

PreparedScene prepareOpened(const Scene& scene, OpenedVolume opened, const BrickRegion* brick)
{
    PreparedScene p;
    p.source = opened.source;
    for (std::size_t s = 0; s < scene.surfaces.size(); ++s) {
        const auto& t = scene.surfaces[s].threshold;
        if (t) {
            p.thresholds.push_back(float(*t));
        } else if (opened.defaultThreshold) {
            p.thresholds.push_back(float(*opened.defaultThreshold));
        } else {
            throw Error("surface " + std::to_string(s) + " has no threshold and the volume '" +
                        opened.source + "' has no default: set surfaces[" + std::to_string(s) +
                        "].threshold");
        }
    }
    checkSurfaceCount(p.thresholds.size(), "scene");
    // Thresholds are of the field as the file holds it; a level set is held
    // negated (volume/open_volume.h: applyInside), so its T is -T here.
    std::vector<float> held;
    for (float T : p.thresholds) held.push_back(thresholdFor(*opened.density, T));
    if (brick) {
        p.volume = std::make_shared<const RenderVolume>(opened.density, held, *brick);
    } else if (!opened.masks.empty()) {
        ConvertedVolume cv{opened.density, opened.masks};
        p.volume = std::make_shared<const RenderVolume>(cv, held);
    } else {
        p.volume = std::make_shared<const RenderVolume>(opened.density, held);
    }
    p.camera = sceneCamera(scene.camera, *p.volume);

    applySceneOptions(p.cast, scene, p.camera);
    CastOptions& o = p.cast;

    if (scene.effects.texture) {
        const TextureSpec& t = *scene.effects.texture;
        openvdb::FloatGrid::Ptr grid;
        if (!t.grid.empty()) {
            VolumeRequest req;
            req.path = scene.volume.path;
            req.format = "vdb";
            req.gridName = t.grid;
            grid = openVolume(req);
        } else {
            VolumeSpec spec = scene.volume;
            spec.path = t.path;
            spec.generate.clear();
            spec.format.clear();
            spec.inside = "above";  // a texture's values are coloured as the file holds them
            grid = openSceneVolume(spec).density;
        }
        auto samples = std::make_shared<const TreeSamples>(grid);
        TextureMap map;
        map.samples = samples.get();
        map.worldToIndex = glm::inverse(indexToWorldMatrix(*grid));
        map.map = parseColourMap(t.colormap);
        if (t.range) {
            map.lo = float((*t.range)[0]);
            map.hi = float((*t.range)[1]);
        } else {
            const ValueStats st = valueStats(*grid, 1);
            map.lo = st.min;
            map.hi = st.max;
        }
        o.texture = map;
        p.textureSamples = samples;
    }
    return p;
}

}  // namespace

}  // namespace isocut
