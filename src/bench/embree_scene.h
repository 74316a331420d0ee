// The mesh route's acceleration structure: an Embree 3 scene holding one
// triangle mesh, its BVH built by rtcCommitScene with Embree's defaults
// (build quality MEDIUM, no scene flags: what a user takes without tuning).
// Building one is the "BVH build" the mesh route pays for a first image and
// again after every cut. Embree's headers stay in the .cpp: the scene is
// handed around as an opaque handle.
//
// One Embree device serves the process (rtcNewDevice is a one-off start-up
// cost of the application, not of a frame or a cut: it is made on first use
// and never timed). Debian's Embree runs its builder on TBB, so the build
// shares the cores with everything else here, as isocut's classification does.
#pragma once

#include "bench/isosurface_mesh.h"

namespace isocut {

class EmbreeScene {
  public:
    // Copies the mesh into Embree's buffers and commits (builds the BVH).
    // Throws isocut::Error with Embree's message on failure.
    explicit EmbreeScene(const TriangleMesh& mesh);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // The RTCScene, for the frame renderer (embree_frame.cpp).
    void* handle() const { return scene_; }
    std::size_t triangles() const { return triangles_; }

  private:
    void* scene_ = nullptr;
    std::size_t triangles_ = 0;
};

}  // namespace isocut
