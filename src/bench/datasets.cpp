#include "bench/datasets.h"

#include "camera/framing.h"
#include "render/render_volume.h"
#include "util/error.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"

#include <glm/trigonometric.hpp>

#include <cmath>
#include <cstdlib>

namespace isocut {

namespace {

struct Known {
    const char* name;
    const char* path;  // relative to the volumes directory
    const char* format;
    std::vector<float> thresholds;
    const char* standIn;  // generator spec when the file is absent
    glm::dvec3 viewFrom, up;
    PaperRow paper;
};

const std::vector<Known>& known()
{
    // Table 1 of the paper (DESIGN/PAPER.md): DEC Alpha 3000 model 400, 300².
    static const std::vector<Known> k{
        {"CThead",
         "CThead/CThead",
         "stanford",
         {600.f},
         "nested:res=128",
         {0.35, -1.0, -0.25},
         {0, 0, -1},
         PaperRow{21.35, 43.50, {0.057, 0.087, 0.093, 0.093}, 2.13, 29.28, 12.37}},
        {"MRbrain",
         "MRbrain/MRbrain",
         "stanford",
         {1400.f},
         "torus:res=128",
         {0.3, -0.2, 1.0},
         {0, -1, 0},
         PaperRow{18.98, 49.86, {0.06, 0.12, 0.15, 0.13}, 3.96, 39.20, 24.68}},
        {"hydrogen",
         "hydrogenAtom/hydrogen_atom_128x128x128_uint8.raw",
         "raw",
         {20.f},
         "hydrogen:res=128",
         {1.0, 0.6, 0.4},
         {0, 0, 1},
         PaperRow{12.35, 14.07, {0.03, 0.060, 0.056, 0.033}, 0.56, 0.80, 0.24}},
    };
    return k;
}

}  // namespace

Camera BenchDataset::camera(int size) const
{
    Camera c;
    c.fovYDegrees = 30.0;
    c.width = size;
    c.height = size;
    c.up = up;
    // frameBox fits the whole bounding sphere; narrowing the field of view
    // afterwards crops to the middle of it.
    Camera framed = frameBox(c, volume->worldBox(), viewFrom, 1.0);
    framed.fovYDegrees = 2.0 * glm::degrees(std::atan(0.75 * std::tan(glm::radians(0.5 * c.fovYDegrees))));
    return framed;
}

std::filesystem::path defaultVolumesDir()
{
    for (const char* var : {"ISOCUT_SHARED_VOLUMES", "ISOCUT_VOLUMES"})
        if (const char* env = std::getenv(var); env && *env) return env;
    if (std::filesystem::exists("../shared/volumes")) return "../shared/volumes";
    return "/work/shared/volumes";
}

std::vector<std::string> paperDatasetNames()
{
    std::vector<std::string> n;
    for (const auto& k : known()) n.push_back(k.name);
    return n;
}

namespace {

const Known& knownDataset(const std::string& name)
{
    for (const Known& k : known())
        if (name == k.name) return k;
    throw Error("unknown dataset '" + name + "': expected CThead, MRbrain or hydrogen");
}

}  // namespace

bool paperDatasetRequest(const std::string& name, const std::filesystem::path& volumesDir, VolumeRequest& out)
{
    const Known& k = knownDataset(name);
    const std::filesystem::path path = volumesDir / k.path;
    const bool present = std::filesystem::exists(
        k.format == std::string("stanford") ? std::filesystem::path(path.string() + ".1") : path);
    if (!present) return false;
    VolumeRequest req;
    req.path = path;
    req.format = k.format;
    if (req.format == "raw") {
        req.raw.dims = {128, 128, 128};
        req.raw.type = VoxelType::U8;
    } else {
        req.stanford.spacing = {1.0, 1.0, 2.0};
    }
    out = std::move(req);
    return true;
}

std::string paperDatasetStandIn(const std::string& name)
{
    return knownDataset(name).standIn;
}

BenchDataset paperDataset(const std::string& name, const std::filesystem::path& volumesDir, bool bothSurfaces)
{
    const Known& k = knownDataset(name);
    std::vector<float> Ts = k.thresholds;
    if (bothSurfaces && name == "CThead") Ts.push_back(1250.f);
    VolumeRequest req;
    BenchDataset d;
    if (!paperDatasetRequest(name, volumesDir, req)) {
        d = generatedDataset(k.standIn);
        d.name = k.name;
        d.source = std::string("generate:") + k.standIn + " (stand-in: " + (volumesDir / k.path).string() +
                   " absent)";
        return d;
    }
    initOpenVDB();
    d.name = k.name;
    d.source = req.path.string();
    d.real = true;
    d.thresholds = Ts;
    d.volume = std::make_shared<const RenderVolume>(openVolume(req), Ts);
    d.viewFrom = k.viewFrom;
    d.up = k.up;
    d.paper = k.paper;
    return d;
}

BenchDataset generatedDataset(const std::string& spec, std::optional<float> threshold)
{
    initOpenVDB();
    GeneratorSpec g = parseGeneratorSpec(spec);
    BenchDataset d;
    d.name = spec;
    d.source = g.source;
    d.thresholds = {threshold ? *threshold : float(g.threshold)};
    d.volume = std::make_shared<const RenderVolume>(makeDensityGrid(generate(g)), d.thresholds);
    d.viewFrom = {0.6, 0.45, 1.0};
    d.up = {0, 1, 0};
    d.generator = std::move(g);
    return d;
}

BenchDataset datasetFromVolume(const std::string& name, const DenseVolume& volume,
                               std::vector<float> thresholds, glm::dvec3 viewFrom, glm::dvec3 up)
{
    initOpenVDB();
    BenchDataset d;
    d.name = name;
    d.source = volume.source;
    d.thresholds = thresholds;
    d.volume = std::make_shared<const RenderVolume>(makeDensityGrid(volume), thresholds);
    d.viewFrom = viewFrom;
    d.up = up;
    return d;
}

}  // namespace isocut
