#include "volume/noise_field.h"

#include <cmath>
#include <cstring>

namespace isocut {

namespace {

std::uint64_t splitmix64(std::uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// Per (seed, octave), so each octave is an independent lattice.
std::uint64_t octaveKey(std::uint64_t seed, int octave)
{
    return splitmix64(seed ^ splitmix64(std::uint64_t(octave)));
}

// One strong mix of the key and the coordinates, each spread by a distinct
// odd constant: cheap enough for 8 corners x octaves per sample, and
// splitmix64's avalanche hides the linear combination. [0, 1), 53 bits.
double hashedValue(std::uint64_t key, std::int64_t i, std::int64_t j, std::int64_t k)
{
    const std::uint64_t h =
        splitmix64(key ^ (std::uint64_t(i) * 0x9e3779b97f4a7c15ull) ^
                   (std::uint64_t(j) * 0xc2b2ae3d27d4eb4full) ^ (std::uint64_t(k) * 0x165667b19e3779f9ull));
    return double(h >> 11) * 0x1.0p-53;
}

// floor without the libm call baseline x86-64 makes of std::floor (no
// SSE4.1 roundsd); exact for |x| < 2^63, far beyond any lattice used.
double floorFast(double x)
{
    const double t = double(std::int64_t(x));
    return t > x ? t - 1.0 : t;
}

double fade(double u)
{
    return u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
}
double fadeDerivative(double u)
{
    return 30.0 * u * u * (u * (u - 2.0) + 1.0);
}
double lerp(double a, double b, double t)
{
    return a + t * (b - a);
}

struct Octave {
    double c[2][2][2];  // lattice values around the point, [dz][dy][dx]
    double fx, fy, fz;  // position inside the cell, [0, 1)
    double scale;       // lattice cells per world unit
};

Octave octaveAt(const NoiseField& f, int k, Vec3d p)
{
    Octave o;
    o.scale = f.frequency * double(std::uint64_t(1) << k);  // exact: a power of two
    const Vec3d q = p * o.scale;
    const double x0 = floorFast(q.x()), y0 = floorFast(q.y()), z0 = floorFast(q.z());
    o.fx = q.x() - x0;
    o.fy = q.y() - y0;
    o.fz = q.z() - z0;
    const auto i = std::int64_t(x0), j = std::int64_t(y0), l = std::int64_t(z0);
    // Neighbouring samples (a generator's row, a ray's march) mostly fall in
    // the cell of the previous one: remember its corners, per thread and
    // octave. The values are the same hashes, so results do not change.
    // Trivially constructible, so the thread_local needs no init guard.
    struct Cell {
        std::uint64_t seed;
        std::int64_t i, j, l;
        int octave;
        bool valid;
        double c[2][2][2];
    };
    thread_local Cell cache[16];
    Cell& cell = cache[k & 15];
    if (!(cell.valid && cell.octave == k && cell.seed == f.seed && cell.i == i && cell.j == j &&
          cell.l == l)) {
        const std::uint64_t key = octaveKey(f.seed, k);
        for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) cell.c[dz][dy][dx] = hashedValue(key, i + dx, j + dy, l + dz);
        cell.seed = f.seed;
        cell.i = i;
        cell.j = j;
        cell.l = l;
        cell.octave = k;
        cell.valid = true;
    }
    std::memcpy(o.c, cell.c, sizeof o.c);
    return o;
}

}  // namespace

double NoiseField::latticeValue(int octave, std::int64_t i, std::int64_t j, std::int64_t k) const
{
    return hashedValue(octaveKey(seed, octave), i, j, k);
}

double NoiseField::value(Vec3d p) const
{
    double sum = 0.0, weight = 0.0;
    for (int k = 0; k < octaves; ++k) {
        const Octave o = octaveAt(*this, k, p);
        const double u = fade(o.fx), v = fade(o.fy), w = fade(o.fz);
        double yz[2];
        for (int dz = 0; dz < 2; ++dz)
            yz[dz] = lerp(lerp(o.c[dz][0][0], o.c[dz][0][1], u), lerp(o.c[dz][1][0], o.c[dz][1][1], u), v);
        const double wk = 1.0 / double(std::uint64_t(1) << k);
        sum += wk * lerp(yz[0], yz[1], w);
        weight += wk;
    }
    return sum / weight;
}

Vec3d NoiseField::gradient(Vec3d p) const
{
    Vec3d grad(0.0);
    double weight = 0.0;
    for (int k = 0; k < octaves; ++k) {
        const Octave o = octaveAt(*this, k, p);
        const double u = fade(o.fx), v = fade(o.fy), w = fade(o.fz);
        const auto& c = o.c;
        // The blend as a polynomial in (u, v, w); differentiate each term.
        const double k1 = c[0][0][1] - c[0][0][0];
        const double k2 = c[0][1][0] - c[0][0][0];
        const double k3 = c[1][0][0] - c[0][0][0];
        const double k4 = c[0][0][0] - c[0][0][1] - c[0][1][0] + c[0][1][1];  // uv
        const double k5 = c[0][0][0] - c[0][1][0] - c[1][0][0] + c[1][1][0];  // vw
        const double k6 = c[0][0][0] - c[0][0][1] - c[1][0][0] + c[1][0][1];  // uw
        const double k7 = -c[0][0][0] + c[0][0][1] + c[0][1][0] - c[0][1][1] + c[1][0][0] - c[1][0][1] -
                          c[1][1][0] + c[1][1][1];  // uvw
        const Vec3d g(fadeDerivative(o.fx) * (k1 + k4 * v + k6 * w + k7 * v * w),
                      fadeDerivative(o.fy) * (k2 + k4 * u + k5 * w + k7 * u * w),
                      fadeDerivative(o.fz) * (k3 + k5 * v + k6 * u + k7 * u * v));
        const double wk = 1.0 / double(std::uint64_t(1) << k);
        grad += g * (wk * o.scale);
        weight += wk;
    }
    return grad * (1.0 / weight);
}

double NoiseField::crossingStep() const
{
    return 1.0 / (frequency * double(std::uint64_t(1) << (octaves - 1))) / 16.0;
}

}  // namespace isocut
