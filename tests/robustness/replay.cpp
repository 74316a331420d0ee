#include "replay.h"

#include "util/error.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace isocut::robustness {
namespace {

std::string hex(double x)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", x);
    return buf;
}

double readNumber(std::istringstream& in, const char* what)
{
    std::string tok;
    if (!(in >> tok)) throw Error(std::string("replay: missing ") + what);
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);  // reads hexfloat, inf and nan
    if (end == tok.c_str() || *end != '\0')
        throw Error(std::string("replay: bad number for ") + what + ": " + tok);
    return x;
}

void expectWord(std::istringstream& in, const std::string& word)
{
    std::string tok;
    if (!(in >> tok) || tok != word) throw Error("replay: expected '" + word + "', got '" + tok + "'");
}

}  // namespace

std::string replayText(const HardField& field, const HardRay& r)
{
    std::ostringstream s;
    const auto& v = field.volume;
    s << "isocut-replay 1\n";
    s << "field " << field.name << " dims " << v.dims[0] << ' ' << v.dims[1] << ' ' << v.dims[2]
      << " thresholds " << field.thresholds.size();
    for (float T : field.thresholds) s << ' ' << hex(T);
    s << '\n';
    s << "ray " << rayKindName(r.kind);
    for (int a = 0; a < 3; ++a) s << ' ' << hex(r.ray.origin[a]);
    for (int a = 0; a < 3; ++a) s << ' ' << hex(r.ray.dir[a]);
    s << " tmin " << hex(r.tMin) << " tmax " << hex(r.tMax) << '\n';
    if (v.values.size() > kMaxReplayVoxels) {
        s << "values omitted (" << v.values.size() << " voxels: regenerate field '" << field.name
          << "' from hardFields())\n";
        return s.str();
    }
    s << "values";
    for (std::size_t i = 0; i < v.values.size(); ++i) s << (i % 8 == 0 ? "\n " : " ") << hex(v.values[i]);
    s << "\nend\n";
    return s.str();
}

ReplayCase parseReplay(std::string_view text)
{
    std::istringstream in{std::string(text)};
    ReplayCase c;
    expectWord(in, "isocut-replay");
    expectWord(in, "1");
    expectWord(in, "field");
    in >> c.field.name;
    expectWord(in, "dims");
    for (int a = 0; a < 3; ++a) {
        const double n = readNumber(in, "dims");
        if (!(n >= 2 && n <= 4096)) throw Error("replay: dims out of range");
        c.field.volume.dims[a] = int(n);
    }
    expectWord(in, "thresholds");
    const double nT = readNumber(in, "threshold count");
    if (!(nT >= 1 && nT <= 64)) throw Error("replay: threshold count out of range");
    for (int i = 0; i < int(nT); ++i) c.field.thresholds.push_back(float(readNumber(in, "threshold")));
    expectWord(in, "ray");
    std::string kind;
    in >> kind;
    for (int k = 0; k < int(RayKind::Count); ++k)
        if (rayKindName(RayKind(k)) == kind) c.ray.kind = RayKind(k);
    for (int a = 0; a < 3; ++a) c.ray.ray.origin[a] = readNumber(in, "origin");
    for (int a = 0; a < 3; ++a) c.ray.ray.dir[a] = readNumber(in, "direction");
    expectWord(in, "tmin");
    c.ray.tMin = readNumber(in, "tmin");
    expectWord(in, "tmax");
    c.ray.tMax = readNumber(in, "tmax");
    expectWord(in, "values");
    const std::size_t n = c.field.volume.voxelCount();
    if (n > kMaxReplayVoxels) throw Error("replay: field '" + c.field.name + "' was printed by name only");
    c.field.volume.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) c.field.volume.values[i] = float(readNumber(in, "value"));
    expectWord(in, "end");
    c.field.volume.source = "replay:" + c.field.name;
    return c;
}

}  // namespace isocut::robustness
