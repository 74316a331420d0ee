// The cast over bricks on MPI (issue 18): `mpirun -np N isocut-render ...`.
// Each rank reads only its brick of the volume (distrib/brick_plan.h), casts
// every pixel's ray through the cubes it owns into a partial intersection
// buffer, and the ranks merge those by bands of rows — rank r merges band r
// from every brick (distrib/brick_merge.h) — so that neither the merge nor its
// memory is serial. Each rank keeps its merged band, the rows of the buffer
// one process would have cast, bit for bit, and every cut, cap and
// relighting is an extraction from those rows (cut/extract.h extractRows);
// rank 0 gathers the whole buffer only when asked (to save it).
//
// Opening: with more than one rank, each first reads an even brick, counts
// its transverse cubes (or, balancing memory, its leaves) per layer of each
// cut axis, and the plan cuts each axis mid-leaf so that each run of layers
// holds about its share of them; then each reads its balanced brick
// (keeping the even one where it is the same).
// That reads about twice a rank's share of the file, never the whole.
//
// The only module that includes mpi.h; built when CMake finds MPI.
#pragma once

#include "distrib/brick_plan.h"
#include "hitbuffer/hit_buffer.h"
#include "render/scene_setup.h"
#include "util/failure.h"

#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace isocut {

struct Scene;

// Whether this process was started by an MPI launcher (mpirun / mpiexec of
// Open MPI, or any PMIx or PMI launcher), so the apps take the distributed path
// only then and stay plain processes otherwise.
bool launchedByMpi();

// MPI_Init on construction, MPI_Finalize on destruction (one per process).
// While it lives, TBB runs this rank's share of the node's cores: the
// hardware threads divided by the ranks on this node (Open MPI's
// OMPI_COMM_WORLD_LOCAL_SIZE), at least one — ranks sharing a node would
// otherwise each start a thread per core and fight over them — and no more
// than the cores mpirun bound it to (Open MPI binds each rank to one core
// when there are two ranks or fewer: `--bind-to none` lifts that).
class MpiSession {
  public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    int rank() const { return rank_; }
    int size() const { return size_; }
    int threads() const { return threads_; }  // TBB threads of this rank
    // Every core this rank may run on (its binding), for a one-process
    // reference cast while the other ranks wait (the distributed bench).
    int boundCores() const { return bound_; }
    // Changes the rank's TBB thread limit (0: back to its share).
    void setThreads(int threads);
    // A barrier the ranks that arrive first sleep through (polling every
    // millisecond) instead of spinning on a core another rank is timing.
    void idleBarrier() const;

  private:
    int rank_ = 0, size_ = 1, threads_ = 1, share_ = 1, bound_ = 1;
    std::shared_ptr<void> threadLimit_;
};

// What one rank did, in seconds and bytes.
struct RankReport {
    int rank = 0;
    CubeBox owned;                   // its brick's cubes
    std::uint64_t voxelsHeld = 0;    // active voxels of its brick's grid
    std::uint64_t heldBytes = 0;     // its brick's grid, masks and flat bits (RenderMemory)
    double open = 0;                 // reading and classifying (both passes)
    double cast = 0;                 // its partial buffer
    double exchange = 0;             // sending every band to its rank (all-to-all)
    double merge = 0;                // merging its band
    double gather = 0;               // its merged band to rank 0
    std::uint64_t hits = 0;          // in its partial buffer
    std::uint64_t bandHits = 0;      // in its merged band (after the per-ray cap)
    std::uint64_t bandDropped = 0;   // hits the cap dropped from its band
    std::uint64_t bandBytes = 0;     // its merged band's size
    std::uint64_t bytesSent = 0;     // of its partial buffer, to the other ranks
    std::uint64_t peakRssBytes = 0;  // getrusage's maximum resident set
};

struct DistributedCast {
    PreparedScene prepared;  // this rank's brick; the camera and options are every rank's
    BrickPlan plan;
    HitBuffer band;                   // every rank: its rows of the merged buffer
    int bandFirstRow = 0;             // the image row band's first row is
    HitBuffer buffer;                 // rank 0, when gathered: the merged buffer (empty elsewhere)
    std::vector<RankReport> reports;  // rank 0: every rank's, by rank
};

// Collective: every rank calls it with the same scene. An error on any rank
// (a brick it cannot read) reaches every rank as isocut::Error, on rank 0
// with each failing rank's message. progress: rank 0 prints each phase.
// balance: what the bricks share evenly (distrib/brick_plan.h): the cast's
// work (transverse cubes) or the ranks' memory (the density's leaves).
// shape: the grid of bricks with the smallest cut faces, or slabs along one
// axis (z for a dense file, whose slabs are whole runs of its bytes; a VDB
// tree's longest axis). gatherBuffer: rank 0 also gathers the whole merged
// buffer (to save it); without it no rank holds more than its band, and the
// images are extracted band by band (mpi/gather_image.h).
DistributedCast castDistributed(const MpiSession& session, const Scene& scene, bool progress,
                                BrickBalance balance = BrickBalance::Work,
                                BrickShape shape = BrickShape::Grid, bool gatherBuffer = true);

// True on every rank when all pass `ok`, else throws on every rank (with the
// failing ranks' messages on rank 0): how an app fails together.
void agree(const MpiSession& session, bool ok, const std::string& message);

// Collective: runs f on every rank and returns its result; an exception on
// any rank becomes one on all (agree, with each failing rank's message on
// rank 0). Every step that can fail on one rank runs through it, so that the
// others never wait in a collective it will not reach.
template <class F> auto together(const MpiSession& s, F&& f) -> decltype(f())
{
    using R = decltype(f());
    std::string message;
    bool ok = true;
    if constexpr (std::is_void_v<R>) {
        try {
            f();
        } catch (const std::exception& e) {
            ok = false;
            message = failureMessage(e);
        }
        agree(s, ok, message);
    } else {
        std::optional<R> r;
        try {
            r.emplace(f());
        } catch (const std::exception& e) {
            ok = false;
            message = failureMessage(e);
        }
        agree(s, ok, message);
        return std::move(*r);
    }
}

// Collective: the largest of every rank's value (a phase's slowest rank).
double maxOverRanks(const MpiSession& session, double value);

// Collective: every rank's peak RSS so far (getrusage), by rank, on rank 0
// (empty elsewhere). The rank table's column is taken after the merge; this
// is for the end of a run, when the images have been extracted and written.
std::vector<std::uint64_t> peakRssByRank(const MpiSession& session);

}  // namespace isocut
