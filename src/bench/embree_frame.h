// One primary-ray frame of the mesh route: the camera's pixel rays — the same
// rays isocut casts, from the same RayGenerator (camera/camera.h), converted
// to float — traced through an Embree scene with rtcIntersect8, one packet per
// 4×2 block of pixels, the blocks of a 16×16 tile in turn, the tiles in
// parallel (TBB), as isocut's castImage tiles its image. Packets are flagged
// coherent (primary rays are), which is Embree's advice for them.
//
// Without shading a pixel is its hit or miss (the surface colour or the
// background) and, when asked, the hit's depth. With shading it is lit as
// isocut lights a hit: the same BlinnPhong headlight, material and
// intensity byte (shade/blinn_phong.h, shade/pixel.h), with the triangle's
// geometric normal — what Embree returns with each hit, so no per-vertex
// normals have to be made for the mesh (that would add to the mesh route's
// preparation) — and two-sided lighting as isocut's default material has.
#pragma once

#include "camera/camera.h"
#include "image/float_image.h"
#include "image/rgb8_image.h"
#include "shade/light.h"
#include "shade/rgb.h"

namespace isocut {

class EmbreeScene;

struct MeshFrameOptions {
    bool shading = true;
    bool depth = false;  // fill MeshFrame::depth (+inf for no hit)
    Lighting lighting;
    Material material;
    Rgb colour{0.9f, 0.85f, 0.75f};  // isocut's default SurfaceLook
    Rgb8 background{0, 0, 0};
};

struct MeshFrame {
    Rgb8Image colour;
    FloatImage depth;  // empty unless asked
};

// Into out, reusing its memory when the size is right (a frame loop).
void renderMeshFrame(const EmbreeScene& scene, const Camera& camera, const MeshFrameOptions& options,
                     MeshFrame& out);

}  // namespace isocut
