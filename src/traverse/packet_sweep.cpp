// Compiled once per Highway target, as cut/row_kernels.cpp is: one slab of a
// packet's sweep (packet_sweep.h), every lane of a vector at once.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "traverse/packet_sweep.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "traverse/packet_sweep.h"

#include <limits>

HWY_BEFORE_NAMESPACE();
namespace isocut::sweep {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::CappedTag<double, PacketLanes::kMax>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

static_assert(PacketLanes::kMax <= 16, "lane masks are read and written as two bytes");

HWY_INLINE M bitsMask(D d, std::uint32_t bits)
{
    const std::uint8_t b[8] = {std::uint8_t(bits), std::uint8_t(bits >> 8)};
    return hn::LoadMaskBits(d, b);
}

HWY_INLINE std::uint32_t maskBits(D d, M m)
{
    std::uint8_t b[8] = {};
    hn::StoreMaskBits(d, m, b);
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8;
}

// AxisTimes::at: ((p) - o) * (1/d), p an exact integer as a double.
HWY_INLINE V at(V p, V o, V inv)
{
    return hn::Mul(hn::Sub(p, o), inv);
}

void SweepSlab(const PacketLanes& L, std::uint32_t active, int m, int s, const CubeBits& bits,
               const CubeBox& box, std::vector<LaneSpan>& out, std::uint64_t& cubesTested)
{
    const D d;
    const std::size_t N = hn::Lanes(d);
    const int u = (m + 1) % 3, v = (m + 2) % 3;
    const V inf = hn::Set(d, std::numeric_limits<double>::infinity());
    const V one = hn::Set(d, 1.0);

    // The lanes in this slab, and the cells of the other two axes they can
    // reach in it: their positions where they enter and leave the slab,
    // widened by each lane's margin. A lane that rests along an axis reaches
    // its resting cell alone.
    std::uint32_t here = 0;
    V uLo = inf, uHi = hn::Neg(inf), vLo = inf, vHi = hn::Neg(inf);
    const V sv = hn::Set(d, double(s));
    for (std::size_t g = 0; g < std::size_t(PacketLanes::kMax); g += N) {
        const std::uint32_t groupBits = (active >> g) & ((1u << N) - 1u);
        if (!groupBits) continue;
        const V om = hn::Load(d, L.o[m] + g), invm = hn::Load(d, L.inv[m] + g),
                upm = hn::Load(d, L.up[m] + g);
        const V tA = hn::Max(hn::Load(d, L.tEnter + g), at(hn::Sub(hn::Add(sv, one), upm), om, invm));
        const V tB = hn::Min(hn::Load(d, L.tExit + g), at(hn::Add(sv, upm), om, invm));
        const M in = hn::And(bitsMask(d, groupBits), hn::Lt(tA, tB));
        if (hn::AllFalse(d, in)) continue;
        here |= maskBits(d, in) << g;
        const V eps = hn::Load(d, L.eps + g);
        for (int k = 0; k < 2; ++k) {
            const int a = k == 0 ? u : v;
            const V o = hn::Load(d, L.o[a] + g), dir = hn::Load(d, L.d[a] + g);
            const V pA = hn::Add(o, hn::Mul(tA, dir)), pB = hn::Add(o, hn::Mul(tB, dir));
            const M moves = hn::Eq(hn::Load(d, L.moves[a] + g), one);
            const V rest = hn::Load(d, L.rest[a] + g);
            const V lo = hn::IfThenElse(moves, hn::Sub(hn::Min(pA, pB), eps), rest);
            const V hi = hn::IfThenElse(moves, hn::Add(hn::Max(pA, pB), eps), rest);
            V& rLo = k == 0 ? uLo : vLo;
            V& rHi = k == 0 ? uHi : vHi;
            rLo = hn::Min(rLo, hn::IfThenElse(in, lo, inf));
            rHi = hn::Max(rHi, hn::IfThenElse(in, hi, hn::Neg(inf)));
        }
    }
    if (!here) return;
    const auto cell = [&](double x, int a) { return floorWithin(x, box.lo[a], box.hi[a]); };
    const int u0 = std::max(cell(hn::GetLane(hn::MinOfLanes(d, uLo)), u), box.lo[u]);
    const int u1 = std::min(cell(hn::GetLane(hn::MaxOfLanes(d, uHi)), u), box.hi[u]);
    const int v0 = std::max(cell(hn::GetLane(hn::MinOfLanes(d, vLo)), v), box.lo[v]);
    const int v1 = std::min(cell(hn::GetLane(hn::MaxOfLanes(d, vHi)), v), box.hi[v]);

    const std::uint64_t* words = bits.words().data();
    const auto origin = bits.origin();
    const auto dims = bits.dims();
    alignas(64) double tIns[PacketLanes::kMax], tEnds[PacketLanes::kMax];
    for (int jv = v0; jv <= v1; ++jv)
        for (int ju = u0; ju <= u1; ++ju) {
            std::array<int, 3> c;
            c[m] = s;
            c[u] = ju;
            c[v] = jv;
            ++cubesTested;
            const std::uint64_t bit =
                (std::uint64_t(c[2] - origin[2]) * std::uint64_t(dims[1]) + std::uint64_t(c[1] - origin[1])) *
                    std::uint64_t(dims[0]) +
                std::uint64_t(c[0] - origin[0]);
            if (!((words[bit >> 6] >> (bit & 63)) & 1u)) continue;
            // The cube's span for each lane, as the single-ray DDA has it
            // (packet_sweep.h): tIn the latest entry (or the segment's
            // start), tOut std::min's of the leaves, then the segment's end.
            for (std::size_t g = 0; g < std::size_t(PacketLanes::kMax); g += N) {
                const std::uint32_t groupBits = (here >> g) & ((1u << N) - 1u);
                if (!groupBits) continue;
                M ok = bitsMask(d, groupBits);
                V enter = hn::Neg(inf), leave[3];
                for (int a = 0; a < 3; ++a) {
                    const V ca = hn::Set(d, double(c[a]));
                    const V o = hn::Load(d, L.o[a] + g), inv = hn::Load(d, L.inv[a] + g);
                    const V up = hn::Load(d, L.up[a] + g);
                    const M moves = hn::Eq(hn::Load(d, L.moves[a] + g), one);
                    enter = hn::IfThenElse(moves, hn::Max(enter, at(hn::Sub(hn::Add(ca, one), up), o, inv)),
                                           enter);
                    leave[a] = hn::IfThenElse(moves, at(hn::Add(ca, up), o, inv), inf);
                    ok = hn::And(ok, hn::Or(moves, hn::Eq(ca, hn::Load(d, L.rest[a] + g))));
                }
                const V tEnter = hn::Load(d, L.tEnter + g), tExit = hn::Load(d, L.tExit + g);
                const V tIn = hn::IfThenElse(hn::Gt(enter, tEnter), enter, tEnter);
                const V inner = hn::IfThenElse(hn::Lt(leave[2], leave[1]), leave[2], leave[1]);
                const V tOut = hn::IfThenElse(hn::Lt(inner, leave[0]), inner, leave[0]);
                const V tEnd = hn::IfThenElse(hn::Lt(tOut, tExit), tOut, tExit);
                const M visit = hn::And(ok, hn::Lt(tIn, tEnd));
                if (hn::AllFalse(d, visit)) continue;
                hn::Store(tIn, d, tIns + g);
                hn::Store(tEnd, d, tEnds + g);
                for (std::uint32_t b = maskBits(d, visit); b; b &= b - 1) {
                    const int i = __builtin_ctz(b);
                    out.push_back(LaneSpan{int(g) + i,
                                           CubeSpan{c, tIns[g + std::size_t(i)], tEnds[g + std::size_t(i)]}});
                }
            }
        }
}

}  // namespace HWY_NAMESPACE
}  // namespace isocut::sweep
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace isocut {
namespace sweep {
HWY_EXPORT(SweepSlab);
}  // namespace sweep

void sweepSlab(const PacketLanes& lanes, std::uint32_t active, int m, int s, const CubeBits& bits,
               const CubeBox& box, std::vector<LaneSpan>& out, std::uint64_t& cubesTested)
{
    HWY_DYNAMIC_DISPATCH(sweep::SweepSlab)(lanes, active, m, s, bits, box, out, cubesTested);
}
}  // namespace isocut
#endif
