// Everything a renderer reads about a volume, built once per volume and
// threshold set and shared read-only by every thread: the density, read
// straight from the grid's tree (render/tree_samples.h), per surface its
// threshold and transverse mask, the union of all surfaces' cubes (one
// traversal finds every surface's hits), and the transforms between world
// and index space — the one place where OpenVDB's transform becomes GLM
// matrices for the camera side.
//
// Memory follows the data, not its bounding box: nothing is dense except the
// flat traversal's bit volume, the paper's comparison, which is built on the
// first flat cast and only within a budget (flatBitsBudget).
#pragma once

#include "render/auto_traversal.h"
#include "render/leaf_octants.h"
#include "render/render_settings.h"
#include "render/tree_samples.h"
#include "shade/colour_map.h"
#include "transverse/cube_bits.h"
#include "traverse/cube_box.h"
#include "traverse/flat_dda.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <openvdb/openvdb.h>

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace isocut {

struct ConvertedVolume;
struct WorldBox;
class HierarchicalDda;

// What a RenderVolume holds, in bytes, by part.
struct RenderMemory {
    std::size_t grid = 0;          // the density grid (its memUsage)
    std::size_t masks = 0;         // transverse MaskGrids, per surface and their union, and its leaf boxes
    std::size_t flatBits = 0;      // the flat traversal's CubeBits, once built (0 before)
    std::size_t denseSamples = 0;  // SampleStorage::DenseCopy's array (measurements only)
    std::size_t total() const { return grid + masks + flatBits + denseSamples; }
};

// A brick of a larger volume (distrib/brick_plan.h): a RenderVolume built
// from part of the density, which must still see the whole volume's geometry
// (its domain closes the faces, frames the camera, ends the normals) and
// reports only the hits of the cubes it owns.
struct BrickRegion {
    openvdb::CoordBBox domain;  // the whole volume's voxels
    CubeBox owned;              // the cubes whose hits this brick reports
};

struct RenderSurface {
    float threshold = 0;
    // The surface's transverse cubes: held only where they need not follow
    // the corners (masks read from a converted file) or where it is the one
    // surface (then also the union). A volume that classified several
    // surfaces itself holds their union alone (unionMask): the tracer tests
    // the corners, and a tree per surface would cost memory it never reads.
    openvdb::MaskGrid::Ptr mask;
};

// What the flat traversal's bits may take unless told otherwise: 1 GiB.
constexpr std::size_t kDefaultFlatBitsBudget = std::size_t(1) << 30;

// The budget volumes built from now on take (a process-wide setting, like
// the thread count: the apps set it from --flat-budget before opening).
void setFlatBitsBudget(std::size_t bytes);

// The grid's linear transform as a GLM matrix: world = M * index.
glm::dmat4 indexToWorldMatrix(const openvdb::GridBase& grid);

class RenderVolume {
  public:
    // Classifies the density for each threshold (in parallel, one pass).
    RenderVolume(openvdb::FloatGrid::Ptr density, const std::vector<float>& thresholds);
    // Uses the masks a converted file holds for the thresholds it has, and
    // classifies any other threshold asked for.
    RenderVolume(const ConvertedVolume& converted, const std::vector<float>& thresholds);
    // A brick: density need hold only the voxels the owned cubes read, with
    // one cube more on every side (region.owned grown by one, within the
    // domain: the ghost cubes). Those are classified too and walked like any
    // other, so a finder carrying values from cube to cube (the linear one)
    // arrives at the first owned cube in the state one process would have;
    // their hits are dropped (RayTracer). Each hit is therefore reported by
    // exactly one brick, bit for bit as the whole volume reports it.
    RenderVolume(openvdb::FloatGrid::Ptr density, const std::vector<float>& thresholds,
                 const BrickRegion& region);

    const openvdb::FloatGrid& density() const { return *density_; }
    // The density as the hit finders and normals read it (one SampleReader per thread).
    const TreeSamples& samples() const { return *samples_; }
    // The same volume (its masks, bits and transforms shared) with the density
    // read through the given storage. SampleStorage::DenseCopy is the
    // yardstick measurements hold the tree reads to (tree_samples.h): the
    // same hits and images, the bounding box's memory. Throws isocut::Error
    // for a domain too large to copy.
    RenderVolume withSampleStorage(SampleStorage storage) const;
    const std::vector<RenderSurface>& surfaces() const { return surfaces_; }
    std::size_t surfaceCount() const { return surfaces_.size(); }

    // Union of every surface's transverse cubes: what the traversals walk.
    const openvdb::MaskGrid& unionMask() const { return *unionMask_; }
    // The box of cubes the masks were classified over (cubeDomain): both
    // traversals close its faces.
    const CubeBox& cubeBox() const { return cubeBox_; }
    // A brick's own cubes (the only ones whose hits it reports); the whole
    // cube box for a volume that is not a brick.
    const CubeBox& ownedCubes() const { return owned_; }
    bool isBrick() const { return brick_; }
    // True when every surface's mask is the classification of this density
    // (classify.h), so that a cube the traversal reports is in surface s's
    // mask exactly when its corners straddle s's threshold (cube_flag.h):
    // the tracer then tests the corners it has already read instead of
    // looking the cube up in each mask. False for masks read from a
    // converted file, which need not follow the rule.
    bool masksFollowCorners() const { return masksFollowCorners_; }

    // The union as the flat traversal's dense bit volume over flatBox(),
    // built on first use (thread-safe). Throws isocut::Error, saying why and
    // what to do instead, when it would take more than flatBitsBudget() bytes.
    const CubeBits& flatBits() const;
    // The box the flat bits cover: the union mask's active box, not the
    // domain's (cubeBox()), so that a brick's bits cover its own part of the
    // domain and a sparse volume's its surfaces' reach. Empty with no cube.
    CubeBox flatBox() const;
    // The flat traversal: flatBits() walked in this volume's domain.
    FlatDda flatTraversal() const { return FlatDda(flatBits(), cubeBox_); }
    // Bytes the flat bits take (or would take once built).
    std::size_t flatBitsBytes() const;
    std::size_t flatBitsBudget() const { return flat_->budget; }
    // The boxes of cubes the union mask's leaves and active tiles occupy
    // (each leaf's active box): where any transverse cube can be, for
    // culling before a ray is traced (render/ray_bounds.h).
    const std::vector<CubeBox>& occupiedBoxes() const { return occupied_; }
    // The occupied octants of the leaves among those boxes: entry i belongs
    // to occupiedBoxes()[i], for the first size() of them (the rest are tiles).
    const std::vector<LeafOctants>& occupiedOctants() const { return octants_; }
    // A hierarchical traversal over the union mask, to copy once per thread.
    const HierarchicalDda& hierarchical() const { return *hierarchical_; }

    // world = indexToWorld * index (column vectors); t along a world ray equals
    // t along its image in index space (the direction is not renormalised).
    const glm::dmat4& worldToIndex() const { return worldToIndex_; }
    const glm::dmat4& indexToWorld() const { return indexToWorld_; }
    // Index-space gradient → world-space gradient: ∂F/∂world = M^T ∂F/∂index,
    // M the linear part of worldToIndex.
    const glm::dmat3& gradientToWorld() const { return gradientToWorld_; }

    // What TraversalKind::Auto means for this volume (render/auto_traversal.h)
    // for a cast that wants each ray's first hits or all of them, decided
    // once, on first use (thread-safe): the probe builds the flat bits, which
    // a volume cast only with the hierarchical traversal never needs (under
    // mpirun they were a third of a level-set brick's memory).
    TraversalKind autoTraversal(RayHits w = RayHits::First) const;

    // The world box of the voxel domain (for framing a default view).
    WorldBox worldBox() const;

    // What density-coloured caps map to the ends of the colour map: surface
    // 0's threshold up to the 99th percentile of the values above it over a
    // lattice of the domain (render/density_cap_range.h: the values at
    // positions, whatever the tree's layout). A property of the volume, found
    // by one pass over the tree's leaves and tiles on first use (never over
    // the domain voxel by voxel) and kept: an extraction (a frame of a
    // dragged cut) never pays it. Thread-safe. A brick throws isocut::Error:
    // the range is the whole volume's, which the ranks find together
    // (mpi/density_caps.h).
    ValueRange densityCapRange() const;

    // The density at a world point as density-coloured caps read it:
    // trilinear in the samples, clamped to the domain (thread-safe; any
    // thread). densityCellAt: the cube whose corners that lookup reads
    // (TreeSamples::trilinearCell), which a brick can answer when it owns it.
    float densityAt(const glm::dvec3& world) const;
    std::array<int, 3> densityCellAt(const glm::dvec3& world) const;

    // The least (lo) and greatest (hi) value the density holds (every leaf voxel,
    // active or not, every tile and the background): bounds on any corner a
    // finder reads (the finders' setValueBounds). Found by one pass over
    // the leaves on first use and kept. Thread-safe.
    ValueRange valueBounds() const;

    // Bytes held, by part; bytes() is their total.
    RenderMemory memory() const;
    std::size_t bytes() const { return memory().total(); }

  private:
    // The surfaces' masks for these thresholds over `cubes`, classified from
    // the density (so they follow the corners): one mask for one surface,
    // only the union for several.
    void classify(const std::vector<float>& thresholds, const openvdb::CoordBBox& cubes);
    void finish(const openvdb::CoordBBox& domain);

    openvdb::FloatGrid::Ptr density_;
    std::shared_ptr<const TreeSamples> samples_;
    std::vector<RenderSurface> surfaces_;
    openvdb::MaskGrid::Ptr unionMask_;
    CubeBox cubeBox_;
    CubeBox owned_;
    bool brick_ = false;
    bool masksFollowCorners_ = true;
    std::vector<CubeBox> occupied_;
    std::vector<LeafOctants> octants_;
    struct LazyBits {
        std::once_flag once;
        CubeBits bits;
        std::atomic<std::size_t> builtBytes{0};  // memory() may ask while another thread builds
        std::size_t budget = 0;
    };
    std::shared_ptr<LazyBits> flat_ = std::make_shared<LazyBits>();
    std::shared_ptr<const HierarchicalDda> hierarchical_;
    glm::dmat4 worldToIndex_{1.0}, indexToWorld_{1.0};
    glm::dmat3 gradientToWorld_{1.0};
    struct LazyChoice {
        std::once_flag once;
        TraversalChoice choice;
    };
    std::shared_ptr<LazyChoice> autoTraversal_ = std::make_shared<LazyChoice>();
    struct LazyRange {
        std::once_flag once;
        ValueRange range;
    };
    std::shared_ptr<LazyRange> valueBounds_ = std::make_shared<LazyRange>();
    std::shared_ptr<LazyRange> capRange_ = std::make_shared<LazyRange>();
};

}  // namespace isocut
