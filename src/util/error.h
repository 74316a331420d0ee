// isocut reports every problem with user input as an isocut::Error whose
// message names the problem (the file, the key, the byte counts). Apps catch it
// at main(), print it and exit non-zero; library code never exits.
#pragma once

#include <stdexcept>
#include <string>

namespace isocut {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace isocut
