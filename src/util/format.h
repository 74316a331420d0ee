// Number formatting for the apps' summaries: counts with thousands separators,
// byte sizes in MB.
#pragma once

#include <cstdint>
#include <string>

namespace isocut {

std::string withCommas(std::uint64_t n);
std::string megabytes(std::uint64_t bytes);

}  // namespace isocut
