// A result table as the benchmark prints and stores it: Markdown on stdout
// (what BENCHMARKS.md quotes), CSV for the plotting script, JSON with every
// run's time for anyone who wants to redo the statistics. A cell is text or a
// number, optionally with a spread (min–max) and the raw runs, so one table
// feeds all three formats without a second code path per subcommand.
#pragma once

#include "bench/timing.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace isocut {

struct Cell {
    std::string text;              // as printed
    std::optional<double> value;   // numeric cells: the value in the column's unit
    std::optional<double> lo, hi;  // spread (min–max), timings only
    std::vector<double> runs;      // every run, same unit

    Cell() = default;
    Cell(std::string s) : text(std::move(s)) {}
    Cell(const char* s) : text(s) {}
    static Cell number(double v, int significant = 3);
    static Cell integer(long long v);
    static Cell percent(double fraction, int decimals = 1);
    // A timing in milliseconds: "12.3 (11.9–13.0)".
    static Cell ms(const Timing& t);
    static Cell missing(const std::string& why = "–");
};

struct Table {
    std::string name;   // file stem: "table1_300", "traversal_sweep", ...
    std::string title;  // Markdown heading
    std::vector<std::string> columns;
    std::vector<std::vector<Cell>> rows;
    std::vector<std::string> notes;  // printed under the table

    void add(std::vector<Cell> row) { rows.push_back(std::move(row)); }
    std::string markdown() const;
    // Numeric columns carry their value; spread columns add <col>_min, <col>_max.
    std::string csv() const;
    nlohmann::json json() const;
};

// Where the results go and what produced them; writes <name>.csv for each
// table and <suite>.json for the suite, each atomically.
void writeResults(const std::filesystem::path& dir, const std::string& suite, const std::string& commandLine,
                  const std::vector<Table>& tables);

// The machine, for the record: CPU model (lscpu's), core count, load average,
// and the SIMD target the runtime dispatch chose on it (cut/row_kernels.h).
std::string machineDescription();
double loadAverage1();

}  // namespace isocut
