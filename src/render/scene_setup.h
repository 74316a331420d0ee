// From a scene file's plain specs to what the renderers run on: the volume
// opened (or generated) and classified for the scene's thresholds, the camera
// (framed on the volume where the scene leaves eye/target open), lights and
// material, the cast options. The one place the scene vocabulary meets the
// render vocabulary; the apps and the viewer all go through it.
#pragma once

#include "camera/camera.h"
#include "render/cast_image.h"
#include "render/tree_samples.h"
#include "scene/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace isocut {

class RenderVolume;
struct BrickRegion;

struct PreparedScene {
    std::shared_ptr<const RenderVolume> volume;
    std::vector<float> thresholds;  // per surface, resolved
    Camera camera;
    CastOptions cast;  // cast.texture points into textureSamples
    std::shared_ptr<const TreeSamples> textureSamples;
    std::string source;  // where the volume came from, for summaries
};

// Opens the scene's volume (file, converted .vdb or generator) and prepares
// everything. Throws isocut::Error naming the problem.
PreparedScene prepareScene(const Scene& scene);

// The voxels the scene's volume spans, from its header where it says
// (volumeDomain; a generator's dims), without reading the samples.
openvdb::CoordBBox sceneVolumeDomain(const Scene& scene);

// prepareScene for one brick of the volume (distrib/): only `voxels` are read
// where the format allows (VolumeRequest::clip), the RenderVolume is the
// brick of `region`, and the camera is framed on the whole volume
// (region.domain), so every brick's camera is the same. The thresholds must
// come from the scene (or a generator), as every brick must use the same.
// Throws isocut::Error for what bricks do not yet do (a texture).
PreparedScene prepareBrickScene(const Scene& scene, const BrickRegion& region,
                                const openvdb::CoordBBox& voxels);

// Sets every option the scene's specs decide (finder, traversal, normals,
// shading, lights — point lights "at the eye" placed at camera.eye —,
// material, looks, cuts, effects); leaves the texture, which needs the
// volume, as it is. prepareScene uses it; so does the viewer when the user
// changes the scene.
void applySceneOptions(CastOptions& options, const Scene& scene, const Camera& camera);

// The camera the scene asks for, framed on box where eye or target are open.
Camera sceneCamera(const CameraSpec& spec, const RenderVolume& volume);

// What a saved intersection buffer depends on: the camera and everything of
// the scene that changes the hits or their channels (not the cuts, not the
// outputs). A buffer whose fingerprint differs is refused on load.
std::uint64_t bufferFingerprint(const Scene& scene, const Camera& camera);

Lighting sceneLighting(const Scene& scene);
// Throws isocut::Error naming the plane when a normal is zero or not finite.
CutSet sceneCuts(const std::vector<CutPlaneSpec>& cuts);
Material sceneMaterial(const MaterialSpec& spec);

}  // namespace isocut
