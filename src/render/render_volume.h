// Everything a renderer reads about a volume, built once per volume and
// threshold set and shared read-only by every thread: the density as dense
// samples, per surface its threshold, transverse mask and CubeBits, the union
// of all surfaces' cubes (one traversal finds every surface's hits), and the
// transforms between world and index space — the one place where OpenVDB's
// transform becomes GLM matrices for the camera side.
#pragma once

#include "render/dense_samples.h"
#include "render/render_settings.h"
#include "shade/colour_map.h"
#include "transverse/cube_bits.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <openvdb/openvdb.h>

#include <memory>
#include <mutex>
#include <vector>

namespace isocut {

struct ConvertedVolume;
struct WorldBox;
class HierarchicalDda;

// What a RenderVolume holds, in bytes, by part.
struct RenderMemory {
    std::size_t samples = 0;  // the dense float copy of the domain
    std::size_t bits = 0;     // CubeBits, per surface and their union
    std::size_t masks = 0;    // transverse MaskGrids, per surface and their union
    std::size_t grid = 0;     // the density grid (its memUsage)
    std::size_t total() const { return samples + bits + masks + grid; }
};

struct RenderSurface {
    float threshold = 0;
    openvdb::MaskGrid::Ptr mask;
    CubeBits bits;
};

// The grid's active voxel box as dense samples (throws isocut::Error when it
// is too large to hold densely).
DenseSamples denseSamples(const openvdb::FloatGrid& grid);

// The grid's linear transform as a GLM matrix: world = M * index.
glm::dmat4 indexToWorldMatrix(const openvdb::GridBase& grid);

class RenderVolume {
  public:
    // Classifies the density for each threshold (in parallel, one pass).
    RenderVolume(openvdb::FloatGrid::Ptr density, const std::vector<float>& thresholds);
    // Uses the masks a converted file holds for the thresholds it has, and
    // classifies any other threshold asked for.
    RenderVolume(const ConvertedVolume& converted, const std::vector<float>& thresholds);

    const openvdb::FloatGrid& density() const { return *density_; }
    const DenseSamples& samples() const { return samples_; }
    const std::vector<RenderSurface>& surfaces() const { return surfaces_; }
    std::size_t surfaceCount() const { return surfaces_.size(); }

    // Union of every surface's transverse cubes: what the traversals walk.
    const CubeBits& unionBits() const { return unionBits_; }
    const openvdb::MaskGrid& unionMask() const { return *unionMask_; }
    // A hierarchical traversal over the union mask, to copy once per thread.
    const HierarchicalDda& hierarchical() const { return *hierarchical_; }

    // world = indexToWorld * index (column vectors); t along a world ray equals
    // t along its image in index space (the direction is not renormalised).
    const glm::dmat4& worldToIndex() const { return worldToIndex_; }
    const glm::dmat4& indexToWorld() const { return indexToWorld_; }
    // Index-space gradient → world-space gradient: ∂F/∂world = M^T ∂F/∂index,
    // M the linear part of worldToIndex.
    const glm::dmat3& gradientToWorld() const { return gradientToWorld_; }

    // What TraversalKind::Auto means for this volume (render/auto_traversal.h),
    // decided once when the volume is built.
    TraversalKind autoTraversal() const { return autoTraversal_; }

    // The world box of the voxel domain (for framing a default view).
    WorldBox worldBox() const;

    // What density-coloured caps map to the ends of the colour map: surface
    // 0's threshold up to the 99th percentile of the values above it (so a
    // few bright outliers do not darken the whole face). A property of the
    // volume, found by one scan of the samples on first use and kept: an
    // extraction (a frame of a dragged cut) never pays it. Thread-safe.
    ValueRange densityCapRange() const;

    // Bytes held, by part; bytes() is their total.
    RenderMemory memory() const;
    std::size_t bytes() const { return memory().total(); }

  private:
    void finish();

    openvdb::FloatGrid::Ptr density_;
    DenseSamples samples_;
    std::vector<RenderSurface> surfaces_;
    CubeBits unionBits_;
    openvdb::MaskGrid::Ptr unionMask_;
    std::shared_ptr<const HierarchicalDda> hierarchical_;
    glm::dmat4 worldToIndex_{1.0}, indexToWorld_{1.0};
    glm::dmat3 gradientToWorld_{1.0};
    TraversalKind autoTraversal_ = TraversalKind::Flat;
    struct LazyRange {
        std::once_flag once;
        ValueRange range;
    };
    std::shared_ptr<LazyRange> capRange_ = std::make_shared<LazyRange>();
};

}  // namespace isocut
