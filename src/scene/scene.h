// The scene: everything one rendering needs, as loaded from a JSON scene file
// (docs/SCENE.md documents every field, its default and an example). These are
// plain values: Scene{} is the scene "{}" describes, and == compares every
// field, which is what the round trip loadScene(sceneToJson(s)) == s means.
//
// The structs mirror the file one to one and say nothing about how a field is
// realised; each module reads what it owns (volume/ the source, cut/ the cut
// lists, shade/ lights and material). Units are world units unless a name says
// otherwise. Paths have already been resolved when a Scene comes out of
// loadScene: volume and texture paths against the scene file's directory,
// output paths against the output directory given at load.
#pragma once

#include "scene/hit_finder_spec.h"
#include "scene/palette.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

// Layout of a headerless raw file (format "raw"); mirrors volume/raw_reader.h's
// RawLayout, which the scene module cannot include (it pulls in OpenVDB).
struct RawSpec {
    std::array<int, 3> dims{0, 0, 0};  // x fastest; all 0 = from a "name_XxYxZ_type.raw" file name
    std::string type;                  // a voxel type name volume/voxel_type.h knows; "" = the
                                       // file name's ("name_XxYxZ_uint16.raw"), else uint8
    std::string endian = "little";     // little | big
    std::uint64_t offset = 0;          // bytes skipped before the first voxel
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    bool gzip = false;

    bool operator==(const RawSpec&) const = default;
};

// A Stanford slice set (format "stanford"): files <path>.1 ... <path>.N, each a
// 16-bit big-endian dims[0] x dims[1] slice (volume/stanford_reader.h).
struct StanfordSpec {
    std::array<int, 2> dims{256, 256};
    std::array<double, 3> spacing{1.0, 1.0, 2.0};  // the archive's CThead and MRbrain

    bool operator==(const StanfordSpec&) const = default;
};

// Where the density comes from: a file (path) or a generator (generate), never
// both. A scene with neither parses (the viewer may supply a volume) but cannot
// be rendered on its own.
struct VolumeSpec {
    std::filesystem::path path;
    std::string format;  // "" = infer from the file; raw stanford nrrd vdb tiff dicom nifti mha vti vtk
    std::string grid;    // VDB grid name; "" = "density", else the first float grid
    // Which side of T is the solid: "above" (value > T, fog volumes and CT),
    // "below" (value < T, as in a level set), "" = below for a VDB level set,
    // above for everything else. "below" is read as the negated field.
    std::string inside;
    RawSpec raw;
    StanfordSpec stanford;
    std::optional<double> replaceNonfinite;  // nothing = NaN/Inf voxels are an error
    std::string generate;                    // generator spec, e.g. "torus:res=128"
    std::string series;              // DICOM: SeriesInstanceUID or index; "" = the file's, else the largest
    std::optional<long long> frame;  // NIfTI 4-D: the volume to read (0-based)
    bool keepTilt = false;           // DICOM: keep a gantry tilt as a sheared grid (else refused)

    bool operator==(const VolumeSpec&) const = default;
};

struct SurfaceSpec {
    std::optional<double> threshold;      // nothing = the volume's default threshold
    glm::dvec3 color = surfaceColour(0);  // a scene's surface i without one: surfaceColour(i)
    double opacity = 1.0;                 // 1 = opaque
    std::string name;

    bool operator==(const SurfaceSpec&) const = default;
};

// Eye or target left out = framed automatically around the volume's box.
struct CameraSpec {
    enum class Type { Perspective, Orthographic };
    Type type = Type::Perspective;
    std::optional<glm::dvec3> eye;
    std::optional<glm::dvec3> target;
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fov = 30.0;                // degrees, vertical (perspective)
    std::optional<double> viewWidth;  // world units (orthographic); nothing = fit the volume
    int width = 512;                  // pixels
    int height = 512;

    bool operator==(const CameraSpec&) const = default;
};

struct LightSpec {
    enum class Type { Directional, Point };
    Type type = Type::Directional;
    std::optional<glm::dvec3> direction;  // directional: the way the light travels; nothing = from the eye
    std::optional<glm::dvec3> position;   // point: nothing = at the eye
    glm::dvec3 color{1.0, 1.0, 1.0};
    double intensity = 1.0;

    bool operator==(const LightSpec&) const = default;
};

struct MaterialSpec {
    double diffuse = 0.8;
    double specular = 0.3;
    double shininess = 32.0;
    bool twoSided = true;  // light back faces too (cut-open surfaces show their inside)

    bool operator==(const MaterialSpec&) const = default;
};

// keep: the plane's positive half-space (normal side) is kept, a point on the
// plane included (paper §4). carve: the planes of one region, together, remove
// the intersection of their negative half-spaces, a convex region; several
// regions remove their union.
struct CutPlaneSpec {
    enum class Mode { Keep, Carve };
    glm::dvec3 point{0.0, 0.0, 0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};  // need not be unit length; never zero
    Mode mode = Mode::Keep;
    int region = 0;                            // carve: planes with the same id form one region
    std::optional<std::vector<int>> surfaces;  // nothing = every surface

    bool operator==(const CutPlaneSpec&) const = default;
};

// A named cut list; the renderer extracts one image per set from one cast.
struct CutSetSpec {
    std::string name;
    std::vector<CutPlaneSpec> cuts;

    bool operator==(const CutSetSpec&) const = default;
};

// A distance measured between two world points (the viewer places them on
// surfaces or caps; renderers draw the segment and its ends into the image).
struct MeasurementSpec {
    glm::dvec3 a{0.0, 0.0, 0.0};
    glm::dvec3 b{0.0, 0.0, 0.0};
    std::string name;

    bool operator==(const MeasurementSpec&) const = default;
};

struct TextureSpec {
    std::string grid;                            // a grid of the volume's VDB file, or
    std::filesystem::path path;                  // a second volume file
    std::string colormap = "viridis";            // viridis gray hot coolwarm
    std::optional<std::array<double, 2>> range;  // nothing = the field's value range

    bool operator==(const TextureSpec&) const = default;
};

struct EffectsSpec {
    enum class CapColor { Surface, Density };

    bool shading = true;  // false = depth and hit counts only
    std::optional<TextureSpec> texture;
    bool caps = false;  // draw the cut face where it lies inside a solid
    CapColor capColor = CapColor::Surface;
    bool relight = false;       // store normals so light changes need no cast
    bool translucency = false;  // blend hits by opacity instead of first hit only
    int maxHitsPerRay = 0;      // 0 = unlimited

    bool operator==(const EffectsSpec&) const = default;
};

// Empty = not written.
struct OutputSpec {
    std::filesystem::path image = "image.png";
    std::filesystem::path depth;
    std::filesystem::path hits;
    std::filesystem::path buffer;

    bool operator==(const OutputSpec&) const = default;
};

struct Scene {
    enum class Normals { Paper, Analytic };
    enum class Traversal { Flat, Hdda, Auto };

    VolumeSpec volume;
    std::vector<SurfaceSpec> surfaces{SurfaceSpec{}};
    CameraSpec camera;
    std::vector<LightSpec> lights{LightSpec{}};
    double ambient = 0.1;
    MaterialSpec material;
    std::vector<CutPlaneSpec> cuts;
    std::vector<CutSetSpec> cutSets;
    std::vector<MeasurementSpec> measurements;
    HitFinderSpec hitFinder;
    Normals normals = Normals::Paper;
    Traversal traversal = Traversal::Auto;
    EffectsSpec effects;
    OutputSpec output;

    bool operator==(const Scene&) const = default;
};

}  // namespace isocut
