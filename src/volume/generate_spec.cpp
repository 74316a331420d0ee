#include "volume/generate_spec.h"

#include "util/error.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace isocut {

namespace {

using Tokens = std::vector<std::string>;

// Reports problems as "generator 'NAME': ..." so the user sees which spec.
struct Context {
    std::string generator;
    [[noreturn]] void fail(const std::string& msg) const
    {
        throw Error("generator '" + generator + "': " + msg);
    }
    [[noreturn]] void failKey(const std::string& key, const std::string& msg) const
    {
        fail("key '" + key + "': " + msg);
    }
};

double parseDouble(const Context& cx, const std::string& key, const std::string& s)
{
    double v = 0.0;
    const char* end = s.data() + s.size();
    // from_chars rejects a leading '+'; accept it as people write it.
    const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
        cx.failKey(key, "'" + s + "' is not a finite number");
    return v;
}

template <class Int> Int parseInt(const Context& cx, const std::string& key, const std::string& s)
{
    Int v = 0;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, v);
    if (s.empty() || ec != std::errc() || ptr != end) cx.failKey(key, "'" + s + "' is not an integer");
    return v;
}

void requireCount(const Context& cx, const std::string& key, const Tokens& t, std::initializer_list<int> ok,
                  const char* forms)
{
    for (int n : ok)
        if (int(t.size()) == n) return;
    cx.failKey(key, "takes " + std::string(forms) + ", got " + std::to_string(t.size()) + " value(s)");
}

Vec3d parseVec3(const Context& cx, const std::string& key, const Tokens& t)
{
    requireCount(cx, key, t, {3}, "three numbers x,y,z");
    return Vec3d(parseDouble(cx, key, t[0]), parseDouble(cx, key, t[1]), parseDouble(cx, key, t[2]));
}

double positive(const Context& cx, const std::string& key, const Tokens& t)
{
    requireCount(cx, key, t, {1}, "one number");
    const double v = parseDouble(cx, key, t[0]);
    if (!(v > 0.0)) cx.failKey(key, "must be positive, got " + t[0]);
    return v;
}

double number(const Context& cx, const std::string& key, const Tokens& t)
{
    requireCount(cx, key, t, {1}, "one number");
    return parseDouble(cx, key, t[0]);
}

// A field-specific key: its help, its default as text, and how it sets the field.
struct KeyDef {
    std::string key;
    std::string help;
    std::function<std::string(const Field&)> current;
    std::function<void(Field&, const Context&, const Tokens&)> set;
};

struct GeneratorDef {
    std::string name;
    std::string summary;
    int defaultRes;
    Field defaults;
    std::vector<KeyDef> keys;
    std::function<void(const Field&, const Context&)> validate;
};

std::string fmt(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}
std::string fmt(Vec3d v)
{
    return fmt(v.x()) + "," + fmt(v.y()) + "," + fmt(v.z());
}

// Key definitions on a member of field type F.
template <class F, class M>
KeyDef scalarKey(std::string key, std::string help, M F::*member,
                 double (*parse)(const Context&, const std::string&, const Tokens&))
{
    KeyDef d;
    d.key = key;
    d.help = std::move(help);
    d.current = [member](const Field& f) { return fmt(double(std::get<F>(f).*member)); };
    d.set = [member, parse, key](Field& f, const Context& cx, const Tokens& t) {
        std::get<F>(f).*member = parse(cx, key, t);
    };
    return d;
}

template <class F> KeyDef centreKey()
{
    KeyDef d;
    d.key = "centre";
    d.help = "centre x,y,z";
    d.current = [](const Field& f) { return fmt(std::get<F>(f).centre); };
    d.set = [](Field& f, const Context& cx, const Tokens& t) {
        std::get<F>(f).centre = parseVec3(cx, "centre", t);
    };
    return d;
}

const std::vector<GeneratorDef>& generators()
{
    static const std::vector<GeneratorDef> defs = [] {
        std::vector<GeneratorDef> g;
        g.push_back({"sphere",
                     "signed distance to a sphere, value = r - |p - centre| (T = 0 gives radius r)",
                     64,
                     SphereField{},
                     {scalarKey<SphereField>("r", "radius", &SphereField::radius, positive),
                      centreKey<SphereField>()},
                     {}});
        g.push_back({"nested",
                     "the paper's Fig. 4: a solid inner sphere inside a spherical shell, as a signed "
                     "distance (T = 0 gives spheres at inner, shell and outer)",
                     64,
                     NestedSpheresField{},
                     {scalarKey<NestedSpheresField>("inner", "radius of the inner sphere",
                                                    &NestedSpheresField::inner, positive),
                      scalarKey<NestedSpheresField>("shell", "inner radius of the shell",
                                                    &NestedSpheresField::shellInner, positive),
                      scalarKey<NestedSpheresField>("outer", "outer radius of the shell",
                                                    &NestedSpheresField::outer, positive),
                      centreKey<NestedSpheresField>()},
                     [](const Field& f, const Context& cx) {
                         const auto& n = std::get<NestedSpheresField>(f);
                         if (!(n.inner < n.shellInner && n.shellInner < n.outer))
                             cx.fail("needs inner < shell < outer, got inner=" + fmt(n.inner) +
                                     ", shell=" + fmt(n.shellInner) + ", outer=" + fmt(n.outer));
                     }});
        g.push_back(
            {"torus",
             "signed distance to a torus about z, value = r - dist(p, core circle of radius R)",
             64,
             TorusField{},
             {scalarKey<TorusField>("R", "core circle radius", &TorusField::R, positive),
              scalarKey<TorusField>("r", "tube radius", &TorusField::r, positive), centreKey<TorusField>()},
             {}});
        g.push_back({"hydrogen",
                     "|psi_320|^2 (3d_z^2 orbital) normalised to peak 1: two lobes along z and a ring",
                     64,
                     HydrogenField{},
                     {scalarKey<HydrogenField>("scale", "Bohr radius in world units", &HydrogenField::scale,
                                               positive),
                      centreKey<HydrogenField>()},
                     {}});
        g.push_back({"ml",
                     "Marschner-Lobb 1994 test signal on [-1,1]^3, rendered at T = 0.5",
                     41,
                     MarschnerLobbField{},
                     {scalarKey<MarschnerLobbField>("alpha", "alpha", &MarschnerLobbField::alpha, number),
                      scalarKey<MarschnerLobbField>("fm", "f_M, the radial frequency",
                                                    &MarschnerLobbField::fM, positive)},
                     [](const Field& f, const Context& cx) {
                         if (!(std::get<MarschnerLobbField>(f).alpha > -1.0))
                             cx.failKey("alpha", "must be greater than -1");
                     }});
        g.push_back({"saddle",
                     "x*y - c*z, T = 0: at res 33 over [-16,16]^3 lattice points are integers and many "
                     "corners equal T exactly",
                     33,
                     SaddleField{},
                     {scalarKey<SaddleField>("c", "slope in z", &SaddleField::c, number)},
                     {}});
        {
            KeyDef seed;
            seed.key = "seed";
            seed.help = "64-bit unsigned seed";
            seed.current = [](const Field& f) { return std::to_string(std::get<NoiseField>(f).seed); };
            seed.set = [](Field& f, const Context& cx, const Tokens& t) {
                requireCount(cx, "seed", t, {1}, "one integer");
                std::get<NoiseField>(f).seed = parseInt<std::uint64_t>(cx, "seed", t[0]);
            };
            KeyDef octaves;
            octaves.key = "octaves";
            octaves.help = "octaves, 1 to 16";
            octaves.current = [](const Field& f) { return std::to_string(std::get<NoiseField>(f).octaves); };
            octaves.set = [](Field& f, const Context& cx, const Tokens& t) {
                requireCount(cx, "octaves", t, {1}, "one integer");
                const int n = parseInt<int>(cx, "octaves", t[0]);
                if (n < 1 || n > 16) cx.failKey("octaves", "must be 1 to 16, got " + t[0]);
                std::get<NoiseField>(f).octaves = n;
            };
            g.push_back({"noise",
                         "seeded value noise in [0,1], octaves weighted 2^-k; reproducible bit for bit",
                         64,
                         NoiseField{},
                         {seed,
                          scalarKey<NoiseField>("freq", "lattice cells per world unit (first octave)",
                                                &NoiseField::frequency, positive),
                          octaves},
                         {}});
        }
        return g;
    }();
    return defs;
}

const std::vector<std::string> kGridKeys{"res", "bounds", "spacing"};

std::string validKeys(const GeneratorDef& g)
{
    std::string s;
    for (const auto& k : kGridKeys) s += (s.empty() ? "" : ", ") + k;
    for (const auto& k : g.keys) s += ", " + k.key;
    return s;
}

std::string joinedNames()
{
    std::string s;
    for (const auto& g : generators()) s += (s.empty() ? "" : ", ") + g.name;
    return s;
}

std::array<int, 3> parseRes(const Context& cx, const Tokens& t)
{
    requireCount(cx, "res", t, {1}, "N or NxNyNz");
    std::vector<std::string> parts;
    std::string cur;
    for (char ch : t[0]) {
        if (ch == 'x') {
            parts.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    parts.push_back(cur);
    if (parts.size() != 1 && parts.size() != 3) cx.failKey("res", "'" + t[0] + "' is not N or NxNyNz");
    std::array<int, 3> r{};
    for (int a = 0; a < 3; ++a) {
        const std::string& s = parts[parts.size() == 1 ? 0 : a];
        r[a] = parseInt<int>(cx, "res", s);
        if (r[a] < 1) cx.failKey("res", "'" + s + "' must be at least 1");
    }
    return r;
}

Bounds parseBounds(const Context& cx, const Tokens& t)
{
    requireCount(cx, "bounds", t, {1, 2, 6}, "H, MIN,MAX or x0,y0,z0,x1,y1,z1");
    std::vector<double> v;
    for (const auto& s : t) v.push_back(parseDouble(cx, "bounds", s));
    Bounds b;
    if (v.size() == 1) {
        if (!(v[0] > 0.0)) cx.failKey("bounds", "half-width must be positive, got " + t[0]);
        b = {Vec3d(-v[0]), Vec3d(v[0])};
    } else if (v.size() == 2) {
        b = {Vec3d(v[0]), Vec3d(v[1])};
    } else {
        b = {Vec3d(v[0], v[1], v[2]), Vec3d(v[3], v[4], v[5])};
    }
    return b;
}

std::array<double, 3> parseSpacing(const Context& cx, const Tokens& t)
{
    requireCount(cx, "spacing", t, {1, 3}, "S or Sx,Sy,Sz");
    std::array<double, 3> h{};
    for (int a = 0; a < 3; ++a) {
        const std::string& s = t[t.size() == 1 ? 0 : a];
        h[a] = parseDouble(cx, "spacing", s);
        if (!(h[a] > 0.0)) cx.failKey("spacing", "must be positive, got " + s);
    }
    return h;
}

}  // namespace

GeneratorSpec parseGeneratorSpec(std::string_view text)
{
    constexpr std::string_view prefix = "generate:";
    if (text.starts_with(prefix)) text.remove_prefix(prefix.size());
    const std::size_t colon = text.find(':');
    const std::string name(text.substr(0, colon));
    const std::string rest(colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1));

    const GeneratorDef* def = nullptr;
    for (const auto& g : generators())
        if (g.name == name) def = &g;
    if (!def) throw Error("unknown generator '" + name + "'; valid generators: " + joinedNames());
    const Context cx{name};

    // key=value tokens; a bare token extends the previous key's list.
    std::vector<std::pair<std::string, Tokens>> entries;
    if (!rest.empty()) {
        std::size_t start = 0;
        while (true) {
            const std::size_t comma = rest.find(',', start);
            const std::string tok =
                rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            if (tok.empty()) cx.fail("empty item in '" + rest + "'");
            const std::size_t eq = tok.find('=');
            if (eq != std::string::npos) {
                const std::string key = tok.substr(0, eq);
                if (key.empty()) cx.fail("'" + tok + "' has no key; valid keys: " + validKeys(*def));
                entries.push_back({key, {tok.substr(eq + 1)}});
            } else if (entries.empty()) {
                cx.fail("'" + tok + "' is not key=value; valid keys: " + validKeys(*def));
            } else {
                entries.back().second.push_back(tok);
            }
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    }

    GeneratorSpec spec;
    spec.field = def->defaults;
    spec.grid.res = {def->defaultRes, def->defaultRes, def->defaultRes};
    spec.grid.bounds = defaultBounds(spec.field);
    std::map<std::string, int> seen;
    for (const auto& [key, tokens] : entries) {
        if (seen[key]++) cx.failKey(key, "given twice");
        if (key == "res") {
            spec.grid.res = parseRes(cx, tokens);
        } else if (key == "bounds") {
            spec.grid.bounds = parseBounds(cx, tokens);
        } else if (key == "spacing") {
            spec.grid.spacing = parseSpacing(cx, tokens);
        } else {
            const KeyDef* k = nullptr;
            for (const auto& d : def->keys)
                if (d.key == key) k = &d;
            if (!k) cx.fail("unknown key '" + key + "'; valid keys: " + validKeys(*def));
            k->set(spec.field, cx, tokens);
        }
    }
    if (def->validate) def->validate(spec.field, cx);

    spec.threshold = defaultThreshold(spec.field);
    spec.source = "generate:" + std::string(text);
    try {
        gridSpacing(spec.grid);
        checkedVoxelCount({spec.grid.res[0], spec.grid.res[1], spec.grid.res[2]}, sizeof(float), spec.source);
    } catch (const Error& e) {
        cx.fail(e.what());
    }
    return spec;
}

DenseVolume generate(const GeneratorSpec& spec)
{
    return generate(spec.field, spec.grid, spec.source);
}

std::vector<std::string> generatorNames()
{
    std::vector<std::string> names;
    for (const auto& g : generators()) names.push_back(g.name);
    return names;
}

std::string generatorHelp()
{
    std::ostringstream os;
    os << "Generated volumes: --generate NAME[:key=value,...], e.g. torus:res=128,R=0.6,r=0.25\n"
          "Keys for every generator:\n"
          "  res=N | NxNyNz                        voxels per axis\n"
          "  bounds=H | MIN,MAX | x0,y0,z0,x1,y1,z1  world box: [-H,H]^3, [MIN,MAX]^3, or min then max "
          "corner\n"
          "  spacing=S | Sx,Sy,Sz                  voxel spacing (default (max-min)/(res-1); the lattice\n"
          "                                        starts at the bounds' min corner)\n";
    for (const auto& g : generators()) {
        const Bounds b = defaultBounds(g.defaults);
        os << "\n"
           << g.name << ": " << g.summary << "\n"
           << "  default T=" << fmt(defaultThreshold(g.defaults)) << ", res=" << g.defaultRes
           << ", bounds=" << fmt(b.min) << "," << fmt(b.max) << "\n";
        for (const auto& k : g.keys)
            os << "  " << k.key << "=" << k.current(g.defaults) << "  " << k.help << "\n";
    }
    return os.str();
}

}  // namespace isocut
