// The benchmark suites isocut-bench runs, one function each, every one
// returning the tables it measured (the app prints and stores them). Each
// suite reads the same options: quick mode (small images and volumes, few
// repeats, generated volumes where the real ones are absent: a smoke test
// that finishes in seconds), the repeat count, where the real datasets are.
//
//   table1     the paper's Table 1, today
//   traversal  flat DDA against hierarchical DDA, per dataset and on sweeps
//   accuracy   every hit finder and normal method against known surfaces
//   effects    what each rendering effect costs over the bare cast
//   scaling    time against image size and volume size, fitted exponents;
//              memory and time against a sparse volume's extent
//   cast       each speed-up of the cast against the cast without it
//   mesh-route isocut against the route a user would take instead: the
//              isosurface meshed (volumeToMesh), an Embree BVH, one frame;
//              a new cut as clip + rebuild + frame against an extraction
//   bricks     the cast over N bricks, brick by brick, the merge, the bytes
//              sent, and the model of N nodes built from them
//   distributed (under mpirun -np N) the cast over N ranks against one
//              process's cast on rank 0 with the node's cores, per phase
//   rank-memory each rank's peak RSS under mpirun -np N isocut-render on a
//              level set read from a .vdb, isocut's box read beside
//              OpenVDB's clip on read, against issue 18's bound
#pragma once

#include "bench/table.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace isocut {

class MpiSession;

struct BenchOptions {
    bool quick = false;
    int repeats = 7;  // timed runs per figure (quick: 3)
    std::filesystem::path volumesDir;
    int maxVolume = 512;  // largest generated volume edge in the sweeps
    // Where a suite writes pictures for a person to look at (the app: the
    // results directory, beside the tables); empty: none are written.
    std::filesystem::path picturesDir;
    // Under mpirun: the session (the distributed suite), and the scenes it
    // casts (empty: its defaults).
    MpiSession* mpi = nullptr;
    std::vector<std::filesystem::path> scenes;
    std::string balance = "work";  // what its bricks share (distrib/brick_plan.h: work or memory)
    std::string bricks = "grid";   // how they are laid out (grid or slab)
    // A line of what is being measured now, for the terminal (may be empty).
    std::function<void(const std::string&)> status;

    void say(const std::string& s) const
    {
        if (status) status(s);
    }
};

std::vector<Table> runTable1(const BenchOptions& options);
std::vector<Table> runTraversal(const BenchOptions& options);
std::vector<Table> runAccuracy(const BenchOptions& options);
std::vector<Table> runEffects(const BenchOptions& options);
std::vector<Table> runScaling(const BenchOptions& options);
// Level-set spheres of growing radius (part of runScaling).
std::vector<Table> runSparseScaling(const BenchOptions& options);
// Each speed-up of the cast against the cast without it.
std::vector<Table> runCastSpeed(const BenchOptions& options);
// isocut against volumeToMesh + Embree, side by side (src/bench/mesh_route.cpp).
std::vector<Table> runMeshRoute(const BenchOptions& options);
// The cast over N bricks measured brick by brick, the merge, and the model of
// N nodes; then what bricks along one axis and a grid of bricks would hold
// (src/bench/brick_model.cpp).
std::vector<Table> runBricks(const BenchOptions& options);
// Under mpirun: the distributed cast against one process's cast of the same
// scene, side by side in one run (src/bench/distributed.cpp).
std::vector<Table> runDistributed(const BenchOptions& options);
// mpirun -np N isocut-render (a child process) on a level set from a .vdb:
// the ranks' peak RSS against the memory bound (src/bench/rank_memory.cpp).
std::vector<Table> runRankMemory(const BenchOptions& options);

}  // namespace isocut
