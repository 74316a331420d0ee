// Density-coloured caps under mpirun (issue 18). One process colours a cap
// point by the density there, a trilinear lookup in the volume
// (RenderVolume::densityAt), mapped over the volume's cap range
// (render/density_cap_range.h). A rank holds only its brick and extracts
// only its band of rows, so neither is its own to find:
//
//  - The range. Each rank counts the lattice points of the voxels it owns
//    (BrickPlan::ownedVoxels: the bricks partition the domain's voxels), the
//    counts reach every rank (MPI_Allgatherv), and every rank merges them
//    into the whole domain's multiset and takes its percentile: one
//    process's range, bit for bit, since the multiset is the same whatever
//    boxes it was counted in.
//  - The density at a cap point, which may lie in another rank's brick. A
//    rank extracts its band once with a cap colour that records the points
//    asked for, and sends each point to the rank owning the cube whose
//    corners the lookup reads (TreeSamples::trilinearCell; that brick holds
//    them all, its ghost layer included) in one MPI_Alltoallv. The owners
//    look the points up as one process would, the same floats from the same
//    voxels, and send them back; the rank then extracts its band again, each
//    cap point's density found by the bits of its three coordinates. The
//    second extraction asks for exactly the points the first recorded (the
//    cap colour never decides which points are asked), so a point missing
//    from the answers is an error, not a guess.
//
// The extraction runs twice, and the exchange moves 24 bytes out and 4 back
// a cap point that another rank owns: at most a few bytes a pixel of the
// band, against the 5-20 bytes a hit the cast's exchange moved.
#pragma once

#include "cut/extract.h"
#include "render/cast_image.h"
#include "shade/colour_map.h"

#include <cstdint>

namespace isocut {

class CutSet;
class MpiSession;
struct DistributedCast;

// The whole volume's density cap range, and what finding it cost.
struct DistributedCapRange {
    ValueRange range;
    int stride = 1;              // the lattice's (capLattice)
    std::uint64_t gathered = 0;  // (value, weight) pairs every rank received, its own included
    double seconds = 0;          // the slowest rank's count, gather and percentile
};

// Collective. Every rank returns the same range, RenderVolume::densityCapRange
// of the whole volume in one process, bit for bit. Throws isocut::Error on
// every rank when any fails.
DistributedCapRange distributedCapRange(const MpiSession& session, const DistributedCast& cast);

// What one image's cap exchange did, over every rank.
struct CapExchange {
    std::uint64_t points = 0;     // distinct cap points the bands asked for
    std::uint64_t remote = 0;     // of them, points another rank owns
    std::uint64_t bytesSent = 0;  // between ranks: points out, densities back
    double seconds = 0;           // the slowest rank's exchange (routing, both all-to-alls, lookups)
    double extract = 0;           // the slowest rank's two extractions
};

// Collective: this rank's rows of the image of `cuts` (extractImageRows of
// cast.band) with caps coloured by density over `range`, byte for byte the
// rows one process extracts. options: the extraction's (caps with
// CapColour::Density). Throws isocut::Error on every rank when any fails.
CapExchange extractRowsWithDensityCaps(const MpiSession& session, const DistributedCast& cast,
                                       const CutSet& cuts, const CastOptions& options, ValueRange range,
                                       CutImage& out);

}  // namespace isocut
