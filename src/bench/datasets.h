// The volumes the benchmarks run on: the paper's three datasets from
// ../shared/volumes (CThead and MRbrain through the Stanford reader with
// spacing 1:1:2, the 128³ u8 hydrogen atom), each with the threshold its
// README suggests and a camera that frames it; and generated volumes for
// sweeps. When a real dataset is absent (CI, --quick without the shared
// volumes) a generated stand-in of similar size takes its place, and the
// dataset's `source` says so, so no table passes a stand-in off as real data.
#pragma once

#include "camera/camera.h"
#include "volume/dense_volume.h"
#include "volume/generate_spec.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

class RenderVolume;
struct VolumeRequest;

// The paper's Table 1 row for a dataset (DEC Alpha 3000/400, 300² image).
struct PaperRow {
    double castImage = 0, castBuffer = 0;  // seconds
    double extract[4] = {0, 0, 0, 0};      // uncut, then the three cuts
    double bufferMB = 0, mcSeconds = 0, meshMB = 0;
};

struct BenchDataset {
    std::string name;    // "CThead", "MRbrain", "hydrogen", or a generator spec
    std::string source;  // file prefix/path, or "generate:..." for a stand-in
    bool real = false;   // read from ../shared/volumes
    std::vector<float> thresholds;
    std::shared_ptr<const RenderVolume> volume;
    glm::dvec3 viewFrom{0, 0, 1};  // direction from the centre to the eye
    glm::dvec3 up{0, 1, 0};
    std::optional<PaperRow> paper;
    std::optional<GeneratorSpec> generator;  // generated volumes: the analytic field

    // A perspective camera framing the volume, size × size pixels: the
    // volume's bounding sphere at 0.75 of the image, so a head fills the
    // frame much as in the paper's figures (its box's corners may be cut).
    Camera camera(int size) const;
};

// The default shared volumes directory: $ISOCUT_SHARED_VOLUMES or
// $ISOCUT_VOLUMES, else ../shared/volumes (from the repository root), else
// /work/shared/volumes.
std::filesystem::path defaultVolumesDir();

// "CThead" (skin 600; bone 1250 as well when bothSurfaces), "MRbrain" (1400),
// "hydrogen" (20; the 128³ generated orbital when the file is absent).
BenchDataset paperDataset(const std::string& name, const std::filesystem::path& volumesDir,
                          bool bothSurfaces = false);
std::vector<std::string> paperDatasetNames();

// How paperDataset reads the named dataset from volumesDir (format, spacing,
// raw layout), so a suite can time reading the file itself (the mesh route's
// first image). False, out untouched, when the file is absent. Throws
// isocut::Error for an unknown name. The caller includes volume/open_volume.h.
bool paperDatasetRequest(const std::string& name, const std::filesystem::path& volumesDir,
                         VolumeRequest& out);
// The generator spec paperDataset stands in with when the file is absent.
std::string paperDatasetStandIn(const std::string& name);

// A generated volume from a spec ("torus:res=128"); threshold: the field's own
// unless given.
BenchDataset generatedDataset(const std::string& spec, std::optional<float> threshold = std::nullopt);

// A dataset built from a dense volume the caller made (e.g. resampled).
BenchDataset datasetFromVolume(const std::string& name, const DenseVolume& volume,
                               std::vector<float> thresholds, glm::dvec3 viewFrom, glm::dvec3 up);

}  // namespace isocut
