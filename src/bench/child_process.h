// The apps beside the bench, run as child processes: a suite that measures a
// whole process (its peak RSS, an mpirun of N ranks) runs the real executable
// rather than a copy of what it does.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace isocut {

// The executable `name` in the directory of the running one (build/apps, or
// an install's bin); empty when it is not there.
std::filesystem::path siblingApp(const char* name);

// Peak RSS in bytes of `exe args...` run as a child; throws isocut::Error when
// it cannot run or fails (a table must not show a number that measured
// nothing).
std::size_t childPeakRss(const std::filesystem::path& exe, const std::vector<std::string>& args);

struct ChildOutput {
    int exitCode = -1;   // 128 + the signal when one ended it
    std::string output;  // stdout and stderr together
};

// Runs `program args...` (found on PATH when it has no slash) with `env`
// added to the environment, and returns what it printed. Throws isocut::Error
// only when it cannot be started.
ChildOutput runChild(const std::string& program, const std::vector<std::string>& args,
                     const std::vector<std::pair<std::string, std::string>>& env = {});

}  // namespace isocut
