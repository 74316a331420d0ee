#include "hard_fields.h"

#include "volume/generate_spec.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>

namespace isocut::robustness {
namespace {

DenseVolume blank(std::array<int, 3> dims, const std::string& name)
{
    DenseVolume v;
    v.dims = dims;
    v.values.assign(v.voxelCount(), 0.0f);
    v.source = "robustness:" + name;
    return v;
}

template <class Fn> void fill(DenseVolume& v, Fn&& fn)
{
    for (int k = 0; k < v.dims[2]; ++k)
        for (int j = 0; j < v.dims[1]; ++j)
            for (int i = 0; i < v.dims[0]; ++i) v.at(i, j, k) = fn(i, j, k);
}

HardField make(const std::string& name, int n, std::mt19937_64& rng)
{
    std::uniform_int_distribution<int> pick3(-1, 1);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    HardField f;
    f.name = name;
    f.volume = blank({n, n, n}, name);
    DenseVolume& v = f.volume;
    if (name == "corners-at-T") {
        // A third of the corners exactly at T = 0.
        fill(v, [&](int, int, int) { return float(pick3(rng)); });
        f.thresholds = {0.0f};
    } else if (name == "cubes-equal-T") {
        // Random ±1 with whole 2x2x2-voxel blocks (so whole cubes) equal to T.
        fill(v, [&](int, int, int) { return pick3(rng) >= 0 ? 1.0f : -1.0f; });
        std::uniform_int_distribution<int> at(0, n - 3);
        for (int b = 0; b < n; ++b) {
            const int x = at(rng), y = at(rng), z = at(rng);
            for (int k = 0; k < 3; ++k)
                for (int j = 0; j < 3; ++j)
                    for (int i = 0; i < 3; ++i) v.at(x + i, y + j, z + k) = 0.5f;
        }
        f.thresholds = {0.5f};
    } else if (name == "double-crossing") {
        // A perturbed checkerboard: most cubes hold saddles, and rays along
        // diagonals cross the surface twice inside one cube.
        fill(v, [&](int i, int j, int k) {
            return ((i + j + k) & 1 ? 1.0f : -1.0f) + 0.3f * (u01(rng) - 0.5f);
        });
        f.thresholds = {0.0f};
    } else if (name == "tangent") {
        // -|x - c|^2 on the lattice with T attained: rays along lattice lines
        // touch the level set tangentially at lattice points.
        const int c = n / 2;
        fill(v, [&](int i, int j, int k) {
            return -float((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        });
        f.thresholds = {-9.0f, -4.0f};
    } else if (name == "u16-huge") {
        // 16-bit CT-like data: 0 and 65535 next to values one step from T.
        const float vals[] = {0.0f, 999.0f, 1000.0f, 1001.0f, 65535.0f, 32768.0f};
        std::uniform_int_distribution<int> p(0, 5);
        fill(v, [&](int, int, int) { return vals[p(rng)]; });
        f.thresholds = {1000.0f, 32767.5f};
    } else if (name == "tiny-range") {
        // Values differing in the 7th digit: float steps of 2^-14 around 1000.
        std::uniform_int_distribution<int> p(-2, 2);
        fill(v, [&](int, int, int) { return 1000.0f + float(p(rng)) * 0x1p-14f; });
        f.thresholds = {1000.0f, 1000.0f + 0x1p-14f};
    } else if (name == "plateau-012") {
        // Integer data at an integer threshold: values in {0, 1, 2} with
        // 2^3-voxel plateaus of each, T = 1. Rays through lattice corners
        // touch T there from outside (1 among 0s and 1s) and from inside (1
        // among 2s), and whole faces and cubes are exactly at T.
        std::uniform_int_distribution<int> p(0, 2);
        fill(v, [&](int, int, int) { return float(p(rng)); });
        std::uniform_int_distribution<int> at(0, n - 2);
        for (int b = 0; b < n; ++b) {
            const int x = at(rng), y = at(rng), z = at(rng);
            const float value = float(p(rng));
            for (int k = 0; k < 2; ++k)
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) v.at(x + i, y + j, z + k) = value;
        }
        f.thresholds = {1.0f};
    } else if (name == "negative") {
        fill(v, [&](int, int, int) { return -5.0f + 4.0f * u01(rng); });
        f.thresholds = {-3.0f};
    } else if (name == "denormal-values") {
        const float vals[] = {-1e-44f, -1e-40f, 0.0f, 1e-40f, 1e-44f, 0x1p-149f};
        std::uniform_int_distribution<int> p(0, 5);
        fill(v, [&](int, int, int) { return vals[p(rng)]; });
        f.thresholds = {0.0f};
    } else if (name == "extreme-range") {
        const float vals[] = {-1e37f, 0.0f, 1e37f, 1.0f};
        std::uniform_int_distribution<int> p(0, 3);
        fill(v, [&](int, int, int) { return vals[p(rng)]; });
        f.thresholds = {0.5f};
    } else if (name == "blobs") {
        // A smooth random field: a few Gaussian bumps.
        struct Bump {
            float x, y, z, r, a;
        };
        std::vector<Bump> bumps;
        for (int b = 0; b < 4; ++b)
            bumps.push_back(
                {u01(rng) * n, u01(rng) * n, u01(rng) * n, 1.0f + 2.0f * u01(rng), u01(rng) + 0.5f});
        fill(v, [&](int i, int j, int k) {
            float s = 0;
            for (const Bump& b : bumps) {
                const float d2 = (i - b.x) * (i - b.x) + (j - b.y) * (j - b.y) + (k - b.z) * (k - b.z);
                s += b.a * std::exp(-d2 / (b.r * b.r));
            }
            return s;
        });
        f.thresholds = {0.3f, 0.6f};
    } else {
        // "uniform": plain random values in [0, 1).
        fill(v, [&](int, int, int) { return u01(rng); });
        f.thresholds = {0.5f};
    }
    return f;
}

}  // namespace

bool HardField::closed() const
{
    const float T = *std::min_element(thresholds.begin(), thresholds.end());
    const auto& d = volume.dims;
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) {
                const bool boundary =
                    i == 0 || j == 0 || k == 0 || i == d[0] - 1 || j == d[1] - 1 || k == d[2] - 1;
                if (boundary && !(volume.at(i, j, k) <= T)) return false;
            }
    return true;
}

void closeBoundary(HardField& f)
{
    const float T = *std::min_element(f.thresholds.begin(), f.thresholds.end());
    const auto& d = f.volume.dims;
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) {
                const bool boundary =
                    i == 0 || j == 0 || k == 0 || i == d[0] - 1 || j == d[1] - 1 || k == d[2] - 1;
                if (!boundary) continue;
                float& x = f.volume.at(i, j, k);
                x = ((i + j + k) & 1) ? T : std::min(x, T);
            }
    f.name += "-closed";
}

HardField randomSmallField(std::uint64_t seed, int n)
{
    static const char* kinds[] = {"corners-at-T", "cubes-equal-T", "double-crossing",
                                  "negative",     "tiny-range",    "u16-huge",
                                  "uniform",      "blobs",         "plateau-012"};
    std::mt19937_64 rng(seed);
    return make(kinds[seed % 9], n, rng);
}

namespace {
const char* const kOpen[] = {"corners-at-T",  "cubes-equal-T", "double-crossing", "tangent",
                             "u16-huge",      "tiny-range",    "negative",        "denormal-values",
                             "extreme-range", "blobs",         "uniform",         "plateau-012"};
// Closed variants for the parity property (the tangent field is closed already).
const char* const kClosed[] = {"corners-at-T", "double-crossing", "blobs",
                               "u16-huge",     "tiny-range",      "plateau-012"};
}  // namespace

std::vector<std::string> hardFieldNames()
{
    std::vector<std::string> names(std::begin(kOpen), std::end(kOpen));
    for (const char* n : kClosed) names.push_back(std::string(n) + "-closed");
    names.push_back("saddle");
    names.push_back("long");
    return names;
}

std::vector<HardField> hardFields(std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::vector<HardField> out;
    for (const char* name : kOpen) out.push_back(make(name, 10, rng));
    for (const char* name : kClosed) {
        HardField f = make(name, 9, rng);
        closeBoundary(f);
        out.push_back(std::move(f));
    }
    {
        HardField f;
        f.name = "saddle";
        const GeneratorSpec g = parseGeneratorSpec("saddle:res=9");
        f.volume = generate(g);
        f.thresholds = {float(g.threshold)};
        out.push_back(std::move(f));
    }
    {
        // 4097 cubes along x, slabs of value 1 at x % 3 != 0: a ray along x
        // crosses T = 0.5 at x = 3m + 0.5 and 3m + 2.5, 2731 times in all.
        HardField f;
        f.name = "long";
        f.volume = blank({4098, 3, 3}, f.name);
        fill(f.volume, [](int i, int, int) { return i % 3 != 0 ? 1.0f : 0.0f; });
        f.thresholds = {0.5f};
        out.push_back(std::move(f));
    }
    return out;
}

}  // namespace isocut::robustness
