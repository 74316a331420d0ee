// isocut-bench: the traversal benchmark and the paper's Table 1. Each
// subcommand runs one suite of src/bench, prints its tables as Markdown on
// stdout, and writes CSV (per table) and JSON (per suite) to the results
// directory; scripts/bench_plots.py draws the figures from the CSV.
#include "bench/datasets.h"
#include "bench/suite.h"
#include "bench/table.h"
#include "mpi/distributed_cast.h"
#include "util/error.h"
#include "util/failure.h"
#include "util/memory_reserve.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <unistd.h>

using namespace isocut;

int main(int argc, char** argv)
{
    holdMemoryReserve();  // so that running out of memory ends with a message, not SIGABRT
    CLI::App app{
        "isocut-bench: how fast direct surface rendering is today, what each traversal, hit finder and\n"
        "effect costs, and how cost grows. Markdown tables on stdout; CSV and JSON in the results\n"
        "directory (scripts/bench_plots.py turns them into docs/figures/*.png).\n\n"
        "Examples:\n"
        "  isocut-bench --quick all          # smoke test, well under a minute, no data needed\n"
        "  isocut-bench table1               # the paper's Table 1 on CThead, MRbrain, hydrogen\n"
        "  isocut-bench traversal --repeats 9\n"
        "  isocut-bench mesh-route           # against volumeToMesh + Embree, the same run\n"};
    app.require_subcommand(1);
    BenchOptions opt;
    std::string volumes = defaultVolumesDir().string(), results = "bench/results";
    bool quiet = false;
    app.add_flag("--quick", opt.quick, "Small images and volumes, 3 repeats: a smoke test");
    app.add_option("--repeats", opt.repeats, "Timed runs per figure (median and min-max reported)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--volumes", volumes, "Directory of the real datasets (CThead/, MRbrain/, hydrogenAtom/)");
    app.add_option("--results", results, "Where CSV and JSON go");
    app.add_option("--max-volume", opt.maxVolume, "Largest generated volume edge in the sweeps (64..1024)")
        ->check(CLI::Range(64, 1024));
    app.add_flag("-q,--quiet", quiet, "No progress lines on stderr");

    struct Suite {
        const char* name;
        const char* help;
        std::vector<Table> (*run)(const BenchOptions&);
    };
    const std::vector<Suite> suites{
        {"table1", "The paper's Table 1: cast, buffer, extract, mesh on the three datasets", runTable1},
        {"traversal", "Flat DDA against hierarchical DDA: datasets, sparsity and size sweeps", runTraversal},
        {"accuracy", "Hit finders and normals against trilinear and analytic surfaces", runAccuracy},
        {"effects", "Time and bytes of each effect against the bare cast", runEffects},
        {"scaling", "Time against image and volume size, fitted exponents (sparse extents included)",
         runScaling},
        {"sparse", "Memory and time against a sparse volume's extent: level-set spheres R = 100 .. 2000",
         runSparseScaling},
        {"cast", "Each speed-up of the cast (start depths, culling) against the cast without it",
         runCastSpeed},
        {"mesh-route",
         "isocut against volumeToMesh + Embree: a frame, a new cut, the first image (PNGs beside the tables)",
         runMeshRoute},
        {"bricks",
         "The cast over N bricks (the MPI cast's parts) brick by brick, the merge, a model of N nodes",
         runBricks},
        {"rank-memory",
         "Peak RSS per rank of mpirun -np N isocut-render on a level set read from a .vdb, against the bound",
         runRankMemory},
        {"distributed",
         "Under mpirun -np N: the cast over the ranks against one process's on rank 0, same rounds",
         runDistributed},
    };
    std::vector<CLI::App*> subs;
    for (const Suite& s : suites) subs.push_back(app.add_subcommand(s.name, s.help));
    std::vector<std::string> scenes;
    subs.back()->add_option("--scene", scenes,
                            "Scene file(s) to cast (default: generated nested spheres, 256³)");
    subs.back()
        ->add_option(
            "--balance", opt.balance,
            "What the bricks share evenly: 'work' (transverse cubes) or 'memory' (the density's leaves)")
        ->check(CLI::IsMember({"work", "memory"}));
    subs.back()
        ->add_option("--bricks", opt.bricks,
                     "How the volume is cut: 'grid' (the bricks with the smallest cut faces) or 'slab' "
                     "(along one axis)")
        ->check(CLI::IsMember({"grid", "slab"}));
    CLI::App* all = app.add_subcommand("all", "Every suite in turn");
    // Under mpirun the ranks run the distributed suite together; rank 0 prints.
    std::unique_ptr<MpiSession> mpi;
    if (launchedByMpi()) mpi = std::make_unique<MpiSession>(argc, argv);
    CLI11_PARSE(app, argc, argv);
    for (const std::string& s : scenes) opt.scenes.emplace_back(s);
    opt.mpi = mpi.get();
    const bool speaks = !mpi || mpi->rank() == 0;
    if (mpi && !subs.back()->parsed()) {
        if (speaks)
            std::fprintf(stderr, "isocut-bench: under mpirun only the distributed suite runs (isocut-bench "
                                 "distributed); the others measure one process\n");
        return 1;
    }
    if (!speaks) quiet = true;

    const bool tty = isatty(STDERR_FILENO);
    opt.volumesDir = volumes;
    opt.picturesDir = results;
    if (!quiet)
        opt.status = [tty, t0 = std::chrono::steady_clock::now()](const std::string& s) {
            const double e = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, tty ? "\r\033[K[%6.1f s] %s" : "[%6.1f s] %s\n", e, s.c_str());
            std::fflush(stderr);
        };
    std::string command = "isocut-bench";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

    try {
        if (speaks)
            std::printf("# isocut-bench\n\nMachine: %s. Command: `%s`.\n\n", machineDescription().c_str(),
                        command.c_str());
        if (speaks && loadAverage1() > 1.5)
            std::printf("Note: load average %.2f > 1.5 at the start: the machine is busy, expect noise.\n\n",
                        loadAverage1());
        for (std::size_t i = 0; i < suites.size(); ++i) {
            // `all` runs the sparse sweep once, inside scaling.
            const bool inAll = all->parsed() && std::string(suites[i].name) != "sparse" &&
                               std::string(suites[i].name) != "distributed";
            if (!subs[i]->parsed() && !inAll) continue;
            const auto t0 = std::chrono::steady_clock::now();
            const std::vector<Table> tables = suites[i].run(opt);
            if (!speaks) continue;
            if (opt.status && tty) std::fputs("\r\033[K", stderr);
            for (const Table& t : tables) std::printf("%s\n", t.markdown().c_str());
            writeResults(results, suites[i].name, command, tables);
            std::fprintf(stderr, "%s: %.1f s, results in %s/\n", suites[i].name,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                         results.c_str());
            std::fflush(stdout);
        }
    } catch (const Error& e) {
        if (speaks) std::fprintf(stderr, "isocut-bench: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isocut-bench: %s: %s\n",
                     dynamic_cast<const std::bad_alloc*>(&e) ? "error" : "internal error",
                     failureMessage(e).c_str());
        return 2;
    }
    return 0;
}
