#include "mpi/density_caps.h"

#include "mpi/contiguous_type.h"
#include "mpi/distributed_cast.h"
#include "mpi/int_counts.h"
#include "render/cast_buffer.h"
#include "render/density_cap_range.h"
#include "render/render_volume.h"
#include "util/error.h"

#include <mpi.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <span>
#include <vector>

namespace isocut {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::uint64_t sumOverRanks(std::uint64_t v)
{
    std::uint64_t out = 0;
    MPI_Allreduce(&v, &out, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    return out;
}

openvdb::CoordBBox domainOf(const RenderVolume& v)
{
    const TreeSamples& s = v.samples();
    if (s.empty()) return openvdb::CoordBBox();
    const auto& o = s.origin();
    const auto& d = s.dims();
    return openvdb::CoordBBox(openvdb::Coord(o[0], o[1], o[2]),
                              openvdb::Coord(o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1));
}

// A (value, weight) pair as it travels: no padding bytes left undefined.
struct PackedValue {
    std::uint32_t bits = 0;
    std::uint32_t zero = 0;
    std::uint64_t weight = 0;
};
static_assert(sizeof(PackedValue) == 16);

// A cap point as it travels and as its density is looked up: the bits of its
// three world coordinates.
struct PointBits {
    std::uint64_t x = 0, y = 0, z = 0;
    bool operator==(const PointBits&) const = default;
    auto operator<=>(const PointBits&) const = default;
};
static_assert(sizeof(PointBits) == 24);

PointBits bitsOf(const glm::dvec3& p)
{
    return {std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y),
            std::bit_cast<std::uint64_t>(p.z)};
}

glm::dvec3 pointOf(const PointBits& b)
{
    return {std::bit_cast<double>(b.x), std::bit_cast<double>(b.y), std::bit_cast<double>(b.z)};
}

// Each cap point's density by its bits: open addressing over a power-of-two
// table at most half full, probed linearly. Built once, then only read by
// the extraction's threads. With std::unordered_map (a node an entry, a
// cache miss or two a lookup) the second extraction took four times the
// first.
class PointDensities {
  public:
    PointDensities(std::span<const PointBits> points, std::span<const float> densities)
    {
        std::size_t size = 16;
        while (size < 2 * points.size()) size *= 2;
        mask_ = size - 1;
        slots_.resize(size);
        for (std::size_t i = 0; i < points.size(); ++i) {
            std::size_t h = hash(points[i]) & mask_;
            while (slots_[h].used && !(slots_[h].key == points[i])) h = (h + 1) & mask_;
            slots_[h] = Slot{points[i], densities[i], true};
        }
    }
    // The density of p, or null when p was not among the points.
    const float* find(const PointBits& p) const
    {
        for (std::size_t h = hash(p) & mask_;; h = (h + 1) & mask_) {
            const Slot& s = slots_[h];
            if (!s.used) return nullptr;
            if (s.key == p) return &s.density;
        }
    }

  private:
    struct Slot {
        PointBits key;
        float density = 0;
        bool used = false;
    };
    // splitmix64's finaliser over the three words.
    static std::size_t hash(const PointBits& b)
    {
        std::uint64_t h = b.x ^ std::rotl(b.y, 21) ^ std::rotl(b.z, 42);
        h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
        h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
        return std::size_t(h ^ (h >> 31));
    }
    std::vector<Slot> slots_;
    std::size_t mask_ = 0;
};

}  // namespace

DistributedCapRange distributedCapRange(const MpiSession& s, const DistributedCast& cast)
{
    const auto t = Clock::now();
    const RenderVolume& vol = *cast.prepared.volume;
    const openvdb::CoordBBox domain = domainOf(vol);
    DistributedCapRange out;
    // This rank's part of the lattice: the voxels it owns.
    std::vector<PackedValue> mine;
    int count = 0;
    together(s, [&] {
        const openvdb::CoordBBox own = cast.plan.ownedVoxels(s.rank(), domain);
        VoxelBounds box;
        if (!own.empty())
            box = VoxelBounds{{own.min().x(), own.min().y(), own.min().z()},
                              {own.max().x(), own.max().y(), own.max().z()}};
        for (const WeightedValue& v : densityCapValues(vol, box))
            mine.push_back({std::bit_cast<std::uint32_t>(v.value), 0u, v.weight});
        count = checkedCount(mine.size(), "density caps' range");
    });
    const std::size_t ranks = std::size_t(s.size());
    std::vector<int> counts(ranks), displs(ranks);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::vector<PackedValue> all;
    together(s, [&] { all.resize(displacementsOf(counts, displs, "density caps' range")); });
    const ContiguousType type(int(sizeof(PackedValue)), MPI_BYTE);
    MPI_Allgatherv(mine.data(), count, type.get(), all.data(), counts.data(), displs.data(), type.get(),
                   MPI_COMM_WORLD);
    std::vector<WeightedValue> values;
    values.reserve(all.size());
    for (const PackedValue& p : all) values.push_back({std::bit_cast<float>(p.bits), p.weight});
    out.gathered = all.size();
    out.range = densityCapRangeOf(mergeCapValues(std::move(values)), vol.surfaces().front().threshold);
    out.stride = domain.empty()
                     ? 1
                     : capLattice(VoxelBounds{{domain.min().x(), domain.min().y(), domain.min().z()},
                                              {domain.max().x(), domain.max().y(), domain.max().z()}})
                           .stride;
    out.seconds = maxOverRanks(s, since(t));
    return out;
}

CapExchange extractRowsWithDensityCaps(const MpiSession& s, const DistributedCast& cast, const CutSet& cuts,
                                       const CastOptions& options, ValueRange range, CutImage& out)
{
    const RenderVolume& vol = *cast.prepared.volume;
    const int N = s.size(), me = s.rank();
    const std::size_t ranks = std::size_t(N);
    CapExchange rep;
    double extract = 0;

    // 1. The band once, recording every cap point it asks about (per thread).
    auto t = Clock::now();
    std::vector<PointBits> asked;
    together(s, [&] {
        tbb::enumerable_thread_specific<std::vector<PointBits>> seen;
        const ExtractSettings recording(vol, options,
                                        CapDensity{range, [&seen, lo = range.lo](const glm::dvec3& p) {
                                                       seen.local().push_back(bitsOf(p));
                                                       return lo;
                                                   }});
        extractImageRows(cast.band, cast.bandFirstRow, cast.prepared.camera, cuts, recording, out);
        for (const auto& v : seen) asked.insert(asked.end(), v.begin(), v.end());
        std::sort(asked.begin(), asked.end());
        asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
    });
    extract += since(t);

    // 2. Each point to the rank owning the cube its lookup reads.
    MPI_Barrier(MPI_COMM_WORLD);  // the exchange's time is its own, not the wait for the slowest extraction
    t = Clock::now();
    std::vector<int> sendCounts(ranks, 0), sendDispls(ranks, 0), recvCounts(ranks, 0), recvDispls(ranks, 0);
    std::vector<PointBits> sendPoints, recvPoints;
    together(s, [&] {
        std::vector<int> owner(asked.size());
        for (std::size_t i = 0; i < asked.size(); ++i) {
            owner[i] = cast.plan.brickOf(vol.densityCellAt(pointOf(asked[i])));
            if (owner[i] < 0 || owner[i] >= N)
                throw Error("density caps: a cap point's cube lies in brick " + std::to_string(owner[i]) +
                            " of " + std::to_string(N));
            ++sendCounts[std::size_t(owner[i])];
        }
        displacementsOf(sendCounts, sendDispls, "density caps' exchange");
        // Grouped by owner: the answers come back in sendPoints' order.
        sendPoints.resize(asked.size());
        std::vector<int> at(sendDispls);
        for (std::size_t i = 0; i < asked.size(); ++i) {
            const int k = at[std::size_t(owner[i])]++;
            sendPoints[std::size_t(k)] = asked[i];
        }
        rep.remote = asked.size() - std::size_t(sendCounts[std::size_t(me)]);
    });
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    together(s,
             [&] { recvPoints.resize(displacementsOf(recvCounts, recvDispls, "density caps' exchange")); });
    const ContiguousType pointType(int(sizeof(PointBits)), MPI_BYTE);
    MPI_Alltoallv(sendPoints.data(), sendCounts.data(), sendDispls.data(), pointType.get(), recvPoints.data(),
                  recvCounts.data(), recvDispls.data(), pointType.get(), MPI_COMM_WORLD);

    // 3. The owners look their points up as one process would, and answer.
    std::vector<float> answers(recvPoints.size()), densities(sendPoints.size());
    together(s, [&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, recvPoints.size(), 256), [&](const auto& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                answers[i] = vol.densityAt(pointOf(recvPoints[i]));
        });
    });
    MPI_Alltoallv(answers.data(), recvCounts.data(), recvDispls.data(), MPI_FLOAT, densities.data(),
                  sendCounts.data(), sendDispls.data(), MPI_FLOAT, MPI_COMM_WORLD);
    std::uint64_t sent = 0;
    for (int r = 0; r < N; ++r)
        if (r != me)
            sent += std::uint64_t(sendCounts[std::size_t(r)]) * sizeof(PointBits) +
                    std::uint64_t(recvCounts[std::size_t(r)]) * sizeof(float);
    const PointDensities density(sendPoints, densities);
    const double exchange = since(t);

    // 4. The band again, each cap's density by its point's bits (the map is
    //    only read now). A rank whose band asked for no point has its rows.
    t = Clock::now();
    together(s, [&] {
        if (asked.empty()) return;
        std::atomic<bool> missing{false};
        const ExtractSettings lookup(
            vol, options, CapDensity{range, [&density, &missing, lo = range.lo](const glm::dvec3& p) {
                                         if (const float* d = density.find(bitsOf(p))) return *d;
                                         missing.store(true, std::memory_order_relaxed);
                                         return lo;
                                     }});
        extractImageRows(cast.band, cast.bandFirstRow, cast.prepared.camera, cuts, lookup, out);
        if (missing)
            throw Error("density caps: the second extraction asked for a cap point the first did not record");
    });
    extract += since(t);

    rep.points = sumOverRanks(asked.size());
    rep.remote = sumOverRanks(rep.remote);
    rep.bytesSent = sumOverRanks(sent);
    rep.seconds = maxOverRanks(s, exchange);
    rep.extract = maxOverRanks(s, extract);
    return rep;
}

}  // namespace isocut
