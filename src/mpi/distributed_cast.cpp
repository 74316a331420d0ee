#include "mpi/distributed_cast.h"

#include "distrib/brick_memory.h"
#include "distrib/brick_merge.h"
#include "mpi/contiguous_type.h"
#include "mpi/int_counts.h"
#include "render/cast_buffer.h"
#include "render/render_volume.h"
#include "scene/scene.h"
#include "util/error.h"
#include "util/failure.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"

#include <mpi.h>
#include <sched.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace isocut {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::uint64_t peakRss()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return std::uint64_t(u.ru_maxrss) * 1024u;
}

// Buffers travel in blocks of this many bytes (an MPI contiguous type), so
// MPI's int counts and displacements reach 2^31 blocks (8 TiB), not 2 GiB:
// a band of a 4K image's buffer passes 2 GiB. Each part is padded to whole
// blocks; its true length travels beside it.
constexpr std::size_t kBlock = 4096;

std::size_t blocksOf(std::size_t bytes)
{
    return (bytes + kBlock - 1) / kBlock;
}

int checkedBlocks(std::size_t blocks, const char* what)
{
    if (blocks > std::size_t(std::numeric_limits<int>::max()))
        throw Error(std::string(what) + ": " + std::to_string(blocks) + " blocks of " +
                    std::to_string(kBlock) + " bytes pass MPI's int counts; cast a smaller image per run");
    return int(blocks);
}

CubeBox toCubeBox(const openvdb::CoordBBox& b)
{
    if (b.empty()) return CubeBox{};
    return CubeBox{{b.min().x(), b.min().y(), b.min().z()}, {b.max().x(), b.max().y(), b.max().z()}};
}

// Dense files keep z slowest, so a z-slab is whole rows of the file; a VDB
// tree is cut across its longest axis (the smallest faces, the fewest ghosts).
int splitAxis(const Scene& scene, const CubeBox& cubes)
{
    if (!scene.volume.path.empty()) {
        const std::string format =
            scene.volume.format.empty() ? volumeFormatFor(scene.volume.path) : scene.volume.format;
        if (format == "vdb") return longestAxis(cubes);
    }
    return 2;
}

void gatherBands(const MpiSession& s, const HitBuffer& band, HitBuffer& whole);

// The whole volume's node rows along axis from every rank's census: the
// leaves' bytes summed, the internal nodes' keys gathered (each rank's are
// its own, a node above several bricks' leaves comes from each of them).
NodeRows gatherNodeRows(const MpiSession& s, const RenderVolume& volume, const CubeBox& cubes, int axis)
{
    const NodeCensus mine = together(s, [&] { return nodeCensus(volume, cubes, axis); });
    std::vector<std::uint64_t> leafRows(mine.leafRows.size(), 0);
    MPI_Allreduce(mine.leafRows.data(), leafRows.data(), int(leafRows.size()), MPI_UINT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
    // Counted in keys (a datatype of one key each).
    const int count = together(s, [&] { return checkedCount(mine.internal.size(), "the nodes' census"); });
    std::vector<int> counts(std::size_t(s.size())), displs(std::size_t(s.size()));
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::vector<NodeKey> all;
    together(s, [&] { all.resize(displacementsOf(counts, displs, "the nodes' census")); });
    const ContiguousType key(int(sizeof(NodeKey)), MPI_BYTE);
    MPI_Allgatherv(mine.internal.data(), count, key.get(), all.data(), counts.data(), displs.data(),
                   key.get(), MPI_COMM_WORLD);
    return together(s, [&] { return nodeRows(cubes, axis, leafRows, all); });
}

}  // namespace

bool launchedByMpi()
{
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

MpiSession::MpiSession(int& argc, char**& argv)
{
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    int local = 1;
    if (const char* v = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) local = std::max(1, std::atoi(v));
    const int cores = std::max(1, int(std::thread::hardware_concurrency()));
    // mpirun may have bound the rank to fewer cores (Open MPI binds to one
    // core when there are two ranks or fewer): TBB stays within them.
    cpu_set_t set;
    CPU_ZERO(&set);
    bound_ = std::max(1, sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : cores);
    share_ = std::max(1, std::min(bound_, cores / local));
    setThreads(0);
}

void MpiSession::setThreads(int threads)
{
    threads_ = threads > 0 ? threads : share_;
    threadLimit_.reset();  // limits combine by minimum: the old one goes first
    threadLimit_ = std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         std::size_t(threads_));
}

void MpiSession::idleBarrier() const
{
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

MpiSession::~MpiSession()
{
    MPI_Finalize();
}

void agree(const MpiSession& s, bool ok, const std::string& message)
{
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (all) return;
    // The failing ranks' messages, to rank 0.
    const std::string text = ok ? std::string() : message;
    int len = int(text.size());
    const std::size_t ranks = std::size_t(s.size());
    std::vector<int> lens(ranks);
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> displs(ranks, 0);
    int total = 0;
    for (int r = 0; r < s.size(); ++r) {
        displs[std::size_t(r)] = total;
        total += lens[std::size_t(r)];
    }
    std::string all_(std::size_t(s.rank() == 0 ? total : 0), '\0');
    MPI_Gatherv(text.data(), len, MPI_CHAR, all_.data(), lens.data(), displs.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    if (s.rank() != 0)
        throw Error("rank " + std::to_string(s.rank()) + ": " + (ok ? "stopped with the others" : message));
    // Each distinct message once, after the ranks that gave it: a refusal
    // every rank reaches (a flag that needs one process) reads as one line.
    std::vector<std::pair<std::string, std::vector<int>>> said;
    for (int r = 0; r < s.size(); ++r) {
        if (!lens[std::size_t(r)]) continue;
        const std::string m =
            all_.substr(std::size_t(displs[std::size_t(r)]), std::size_t(lens[std::size_t(r)]));
        auto it = std::find_if(said.begin(), said.end(), [&](const auto& x) { return x.first == m; });
        if (it == said.end())
            said.push_back({m, {r}});
        else
            it->second.push_back(r);
    }
    std::string out;
    for (const auto& [m, ranks] : said) {
        std::string who = ranks.size() == 1 ? "rank " : "ranks ";
        for (std::size_t i = 0; i < ranks.size(); ++i) {
            // Runs of consecutive ranks as first-last.
            std::size_t j = i;
            while (j + 1 < ranks.size() && ranks[j + 1] == ranks[j] + 1) ++j;
            if (i) who += ',';
            who += std::to_string(ranks[i]);
            if (j > i) {
                who += '-';
                who += std::to_string(ranks[j]);
            }
            i = j;
        }
        if (!out.empty()) out += "; ";
        out += who;
        out += ": ";
        out += m;
    }
    throw Error(out);
}

DistributedCast castDistributed(const MpiSession& s, const Scene& scene, bool progress, BrickBalance balance,
                                BrickShape shape, bool gatherBuffer)
{
    const int N = s.size(), me = s.rank();
    const auto say = [&](const char* fmt, auto... args) {
        if (progress && me == 0) {
            std::printf(fmt, args...);
            std::fflush(stdout);
        }
    };
    DistributedCast out;
    RankReport rep;
    rep.rank = me;

    auto t = Clock::now();
    const openvdb::CoordBBox domain = together(s, [&] { return sceneVolumeDomain(scene); });
    const CubeBox cubes = toCubeBox(cubesOf(domain));
    if (cubes.empty()) agree(s, false, "the volume has no cubes (fewer than 2 voxels along an axis)");
    const int axis = together(s, [&] { return splitAxis(scene, cubes); });
    std::array<int, 3> grid{1, 1, 1};
    if (shape == BrickShape::Grid)
        grid = gridShape(cubes, N);
    else
        grid[std::size_t(axis)] = N;
    const auto boxText = [](const CubeBox& b) {
        return "(" + std::to_string(b.lo[0]) + "," + std::to_string(b.lo[1]) + "," + std::to_string(b.lo[2]) +
               ")..(" + std::to_string(b.hi[0]) + "," + std::to_string(b.hi[1]) + "," +
               std::to_string(b.hi[2]) + ")";
    };
    // Collective (together agrees on a failure): every rank takes part, the
    // ranks whose brick is already read (kept) too. Only some of them calling
    // it left the others waiting for ever once a balanced plan kept one
    // rank's even brick.
    const auto open = [&](const BrickPlan& plan, PreparedScene kept) {
        return together(s, [&]() -> PreparedScene {
            if (kept.volume) return std::move(kept);
            try {
                return prepareBrickScene(scene, BrickRegion{domain, plan.owned(me, cubes)},
                                         plan.voxels(me, domain));
            } catch (const std::exception& e) {
                throw Error("cannot read its brick (cubes " + boxText(plan.owned(me, cubes)) +
                            "): " + failureMessage(e));
            }
        });
    };
    // The first read's bricks: even, but cut mid-leaf as the balanced ones
    // are (uniform weights), so that this read holds no more ghost leaves
    // than the second: cut on leaf faces it held two layers a cut, and was
    // the open's peak.
    std::array<std::vector<std::uint64_t>, 3> uniform;
    for (int a = 0; a < 3; ++a)
        uniform[std::size_t(a)].assign(std::size_t(cubes.hi[std::size_t(a)] - cubes.lo[std::size_t(a)] + 1),
                                       1);
    BrickPlan plan = balancedBricks(cubes, uniform, grid);
    PreparedScene prepared = open(plan, PreparedScene{});
    if (N > 1) {
        // Each cut axis's weights over every brick: the whole volume's.
        std::array<std::vector<std::uint64_t>, 3> all;
        for (int a = 0; a < 3; ++a) {
            if (grid[std::size_t(a)] == 1) continue;
            const std::vector<std::uint64_t> w = layerWeights(*prepared.volume, cubes, a, balance);
            all[std::size_t(a)].assign(w.size(), 0);
            MPI_Allreduce(w.data(), all[std::size_t(a)].data(), int(w.size()), MPI_UINT64_T, MPI_SUM,
                          MPI_COMM_WORLD);
        }
        BrickPlan balanced = balancedBricks(cubes, all, grid);
        // Slabs by memory: by the nodes each slab would hold whole
        // (distrib/brick_memory.h), not the leaves alone.
        const int cutAxes = int(std::count_if(grid.begin(), grid.end(), [](int n) { return n > 1; }));
        if (balance == BrickBalance::Memory && cutAxes == 1) {
            const int a =
                int(std::find_if(grid.begin(), grid.end(), [](int n) { return n > 1; }) - grid.begin());
            const NodeRows rows = gatherNodeRows(s, *prepared.volume, cubes, a);
            const std::vector<int> cuts = memoryCuts(cubes, rows, N, 4);
            // No second read for cuts that hold no less than the first's
            // (a small level set: the top nodes decide, wherever the cut).
            const std::vector<int>& first = plan.cuts[std::size_t(a)];
            balanced.cuts[std::size_t(a)] = largestSlab(rows, cuts) < largestSlab(rows, first) ? cuts : first;
        }
        const bool same = balanced.owned(me, cubes).lo == plan.owned(me, cubes).lo &&
                          balanced.owned(me, cubes).hi == plan.owned(me, cubes).hi;
        plan = balanced;
        if (!same)
            prepared = PreparedScene{};  // the even brick's memory goes before the balanced one is read
        prepared = open(plan, std::move(prepared));
    }
    // The flat traversal's bits are built here, in the open, not inside the
    // first cast (and a brick over their budget is refused on every rank).
    together(s, [&] {
        if (resolveTraversal(*prepared.volume, prepared.cast.traversal, RayHits::All) == TraversalKind::Flat)
            (void)prepared.volume->flatBits();
    });
    rep.owned = plan.owned(me, cubes);
    rep.voxelsHeld = prepared.volume->density().activeVoxelCount();
    rep.open = since(t);
    say("bricks     %d as %dx%dx%d by %s, cuts", N, grid[0], grid[1], grid[2], brickBalanceName(balance));
    for (int a = 0; a < 3; ++a) {
        if (grid[std::size_t(a)] == 1) continue;
        say(" %c", "xyz"[a]);
        for (std::size_t c = 1; c + 1 < plan.cuts[std::size_t(a)].size(); ++c)
            say(" %d", plan.cuts[std::size_t(a)][c]);
    }
    say(" (%d thread%s a rank; opened in %.3f s)\n", s.threads(), s.threads() > 1 ? "s" : "", rep.open);

    // The partial buffer: this brick's hits of every pixel, uncapped.
    t = Clock::now();
    CastOptions opts = prepared.cast;
    opts.maxHitsPerRay = 0;
    // The caps' colour is the extraction's business: a density range found
    // from one brick's values would be wrong and costs a pass over its tree.
    opts.capColour = CapColour::Surface;
    const HitBuffer partial =
        together(s, [&] { return castBuffer(*prepared.volume, prepared.camera, opts); });
    rep.cast = since(t);
    rep.hits = partial.hitCount();
    MPI_Barrier(MPI_COMM_WORLD);
    say("cast       every rank's partial buffer in %.3f s\n", since(t));

    // Bands of rows: band r to rank r, from every brick.
    t = Clock::now();
    const int H = prepared.camera.height;
    const auto bandStart = [&](int r) { return int(std::int64_t(H) * r / N); };
    const std::size_t ranks = std::size_t(N);
    const ContiguousType block(int(kBlock), MPI_BYTE);
    // Counts and displacements in blocks; sendBytes/recvBytes the true lengths.
    std::vector<int> sendCounts(ranks), sendDispls(ranks), recvCounts(ranks), recvDispls(ranks);
    std::vector<std::uint64_t> sendBytes(ranks), recvBytes(ranks);
    // Every step that can fail on one rank runs through together(), so the
    // others never wait in a collective it will not reach.
    std::vector<std::uint8_t> sendBuf, recvBuf;
    together(s, [&] {
        for (int r = 0; r < N; ++r) {
            const std::vector<std::uint8_t> bytes =
                packBuffer(bufferRows(partial, bandStart(r), bandStart(r + 1)));
            sendDispls[std::size_t(r)] = checkedBlocks(sendBuf.size() / kBlock, "exchange");
            sendCounts[std::size_t(r)] = checkedBlocks(blocksOf(bytes.size()), "exchange");
            sendBytes[std::size_t(r)] = bytes.size();
            sendBuf.insert(sendBuf.end(), bytes.begin(), bytes.end());
            sendBuf.resize(blocksOf(sendBuf.size()) * kBlock);
            if (r != me) rep.bytesSent += bytes.size();
        }
        checkedBlocks(sendBuf.size() / kBlock, "exchange");
    });
    MPI_Alltoall(sendBytes.data(), 1, MPI_UINT64_T, recvBytes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
    together(s, [&] {
        std::size_t recvTotal = 0;  // blocks
        for (int r = 0; r < N; ++r) {
            recvDispls[std::size_t(r)] = checkedBlocks(recvTotal, "exchange");
            recvCounts[std::size_t(r)] = checkedBlocks(blocksOf(recvBytes[std::size_t(r)]), "exchange");
            recvTotal += std::size_t(recvCounts[std::size_t(r)]);
        }
        checkedBlocks(recvTotal, "exchange");
        recvBuf.resize(recvTotal * kBlock);
    });
    MPI_Alltoallv(sendBuf.data(), sendCounts.data(), sendDispls.data(), block.get(), recvBuf.data(),
                  recvCounts.data(), recvDispls.data(), block.get(), MPI_COMM_WORLD);
    sendBuf = {};
    rep.exchange = since(t);

    // Merge this rank's band (brick b's part came from rank b).
    t = Clock::now();
    HitBuffer band = together(s, [&] {
        std::vector<HitBuffer> parts;
        for (int r = 0; r < N; ++r)
            parts.push_back(unpackBuffer(std::span<const std::uint8_t>(
                recvBuf.data() + std::size_t(recvDispls[std::size_t(r)]) * kBlock,
                std::size_t(recvBytes[std::size_t(r)]))));
        const auto signs = raySigns(*prepared.volume, prepared.camera, bandStart(me), bandStart(me + 1));
        return mergeBricks(parts, signs, brickOrders(plan), prepared.cast.maxHitsPerRay);
    });
    recvBuf = {};
    rep.merge = since(t);
    rep.bandHits = band.hitCount();
    rep.bandDropped = band.droppedHits();
    rep.bandBytes = band.size();

    // The merged bands to rank 0, when it is to hold the whole buffer.
    t = Clock::now();
    if (gatherBuffer) gatherBands(s, band, out.buffer);
    rep.gather = since(t);
    rep.peakRssBytes = peakRss();
    rep.heldBytes = prepared.volume->bytes();  // after the cast: the bits a flat cast built

    out.reports.resize(me == 0 ? std::size_t(N) : 0);
    MPI_Gather(&rep, int(sizeof rep), MPI_BYTE, out.reports.data(), int(sizeof rep), MPI_BYTE, 0,
               MPI_COMM_WORLD);
    out.band = std::move(band);
    out.bandFirstRow = bandStart(me);
    out.prepared = std::move(prepared);
    out.plan = std::move(plan);
    return out;
}

namespace {

// Every rank's merged band into rank 0's whole buffer, stacked in rank order.
void gatherBands(const MpiSession& s, const HitBuffer& band, HitBuffer& whole)
{
    const int N = s.size(), me = s.rank();
    const std::size_t ranks = std::size_t(N);
    const ContiguousType block(int(kBlock), MPI_BYTE);
    std::vector<std::uint8_t> mine, gathered;
    int myCount = 0;  // blocks
    std::uint64_t myBytes = 0;
    together(s, [&] {
        mine = packBuffer(band);
        myBytes = mine.size();
        myCount = checkedBlocks(blocksOf(mine.size()), "gather");
        mine.resize(std::size_t(myCount) * kBlock);
    });
    std::vector<int> counts(ranks), displs(ranks);
    std::vector<std::uint64_t> bytes(ranks);
    MPI_Gather(&myBytes, 1, MPI_UINT64_T, bytes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    together(s, [&] {
        std::size_t total = 0;  // blocks
        if (me == 0)
            for (int r = 0; r < N; ++r) {
                displs[std::size_t(r)] = checkedBlocks(total, "gather");
                counts[std::size_t(r)] = checkedBlocks(blocksOf(bytes[std::size_t(r)]), "gather");
                total += std::size_t(counts[std::size_t(r)]);
            }
        checkedBlocks(total, "gather");
        gathered.resize(me == 0 ? total * kBlock : 0);
    });
    MPI_Gatherv(mine.data(), myCount, block.get(), gathered.data(), counts.data(), displs.data(), block.get(),
                0, MPI_COMM_WORLD);
    together(s, [&] {
        if (me != 0) return;
        std::vector<HitBuffer> bands;
        for (int r = 0; r < N; ++r)
            bands.push_back(unpackBuffer(
                std::span<const std::uint8_t>(gathered.data() + std::size_t(displs[std::size_t(r)]) * kBlock,
                                              std::size_t(bytes[std::size_t(r)]))));
        whole = stackRows(bands);
    });
}

}  // namespace

std::vector<std::uint64_t> peakRssByRank(const MpiSession& s)
{
    const std::uint64_t mine = peakRss();
    std::vector<std::uint64_t> all(s.rank() == 0 ? std::size_t(s.size()) : 0);
    MPI_Gather(&mine, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    return all;
}

double maxOverRanks(const MpiSession&, double value)
{
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return out;
}

}  // namespace isocut
