#include "bench/table.h"

#include "cut/row_kernels.h"
#include "util/atomic_file.h"
#include "util/error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

namespace isocut {

namespace {

std::string fmt(double v, int significant)
{
    if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
    char buf[64];
    const double a = std::fabs(v);
    if (a != 0 && (a >= 1e7 || a < 1e-3))
        std::snprintf(buf, sizeof buf, "%.*g", significant, v);
    else if (a >= std::pow(10.0, significant - 1))
        std::snprintf(buf, sizeof buf, "%.0f", v);
    else
        std::snprintf(buf, sizeof buf, "%.*g", significant, v);
    return buf;
}

std::string csvEscape(const std::string& s)
{
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

void writeText(const std::filesystem::path& path, const std::string& text)
{
    writeAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out.flush()) throw Error("'" + path.string() + "': write failed");
    });
}

}  // namespace

Cell Cell::number(double v, int significant)
{
    Cell c(fmt(v, significant));
    c.value = v;
    return c;
}

Cell Cell::integer(long long v)
{
    Cell c(std::to_string(v));
    c.value = double(v);
    return c;
}

Cell Cell::percent(double f, int decimals)
{
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f%%", decimals, f * 100);
    Cell c(buf);
    c.value = f * 100;
    return c;
}

Cell Cell::ms(const Timing& t)
{
    const double k = 1e3;
    Cell c(fmt(t.median * k, 3) + " (" + fmt(t.min * k, 3) + "–" + fmt(t.max * k, 3) + ")");
    c.value = t.median * k;
    c.lo = t.min * k;
    c.hi = t.max * k;
    for (double s : t.seconds) c.runs.push_back(s * k);
    return c;
}

Cell Cell::missing(const std::string& why)
{
    return Cell(why);
}

std::string Table::markdown() const
{
    std::ostringstream o;
    o << "### " << title << "\n\n|";
    for (const auto& c : columns) o << ' ' << c << " |";
    o << "\n|";
    for (std::size_t i = 0; i < columns.size(); ++i) o << (i == 0 ? "---|" : "---:|");
    o << '\n';
    for (const auto& r : rows) {
        o << '|';
        for (const auto& c : r) o << ' ' << c.text << " |";
        o << '\n';
    }
    if (!notes.empty()) o << '\n';
    for (const auto& n : notes) o << n << '\n';
    return o.str();
}

std::string Table::csv() const
{
    std::vector<bool> spread(columns.size(), false);
    for (const auto& r : rows)
        for (std::size_t i = 0; i < r.size() && i < columns.size(); ++i)
            if (r[i].lo) spread[i] = true;
    std::ostringstream o;
    for (std::size_t i = 0; i < columns.size(); ++i) {
        o << (i ? "," : "") << csvEscape(columns[i]);
        if (spread[i]) o << ',' << csvEscape(columns[i] + "_min") << ',' << csvEscape(columns[i] + "_max");
    }
    o << '\n';
    for (const auto& r : rows) {
        for (std::size_t i = 0; i < columns.size(); ++i) {
            const Cell c = i < r.size() ? r[i] : Cell{};
            if (i) o << ',';
            if (c.value) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "%.9g", *c.value);
                o << buf;
            } else {
                o << csvEscape(c.text);
            }
            if (spread[i]) {
                char buf[80];
                if (c.lo && c.hi)
                    std::snprintf(buf, sizeof buf, ",%.9g,%.9g", *c.lo, *c.hi);
                else
                    std::snprintf(buf, sizeof buf, ",,");
                o << buf;
            }
        }
        o << '\n';
    }
    return o.str();
}

nlohmann::json Table::json() const
{
    nlohmann::json t;
    t["name"] = name;
    t["title"] = title;
    t["columns"] = columns;
    t["notes"] = notes;
    t["rows"] = nlohmann::json::array();
    for (const auto& r : rows) {
        nlohmann::json row = nlohmann::json::object();
        for (std::size_t i = 0; i < columns.size() && i < r.size(); ++i) {
            const Cell& c = r[i];
            if (!c.value) {
                row[columns[i]] = c.text;
            } else if (!c.lo) {
                row[columns[i]] = std::isfinite(*c.value) ? nlohmann::json(*c.value) : nlohmann::json(c.text);
            } else {
                row[columns[i]] = {{"median", *c.value}, {"min", *c.lo}, {"max", *c.hi}, {"runs", c.runs}};
            }
        }
        t["rows"].push_back(row);
    }
    return t;
}

void writeResults(const std::filesystem::path& dir, const std::string& suite, const std::string& commandLine,
                  const std::vector<Table>& tables)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error("'" + dir.string() + "': cannot create the results directory: " + ec.message());
    nlohmann::json j;
    j["suite"] = suite;
    j["command"] = commandLine;
    j["machine"] = machineDescription();
    j["tables"] = nlohmann::json::array();
    for (const auto& t : tables) {
        writeText(dir / (t.name + ".csv"), t.csv());
        j["tables"].push_back(t.json());
    }
    writeText(dir / (suite + ".json"), j.dump(1) + "\n");
}

std::string machineDescription()
{
    std::string model = "unknown CPU";
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    char buf[64];
    std::snprintf(buf, sizeof buf, ", %u cores, load %.2f", std::thread::hardware_concurrency(),
                  loadAverage1());
    return model + buf + ", SIMD " + cutrow::rowKernelTarget();
}

double loadAverage1()
{
    double l = -1;
    std::ifstream in("/proc/loadavg");
    in >> l;
    return l;
}

}  // namespace isocut
