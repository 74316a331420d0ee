// Small text helpers the self-written header parsers share (MetaImage, VTK):
// trimming, splitting into words, and numbers that either parse completely or
// throw isocut::Error naming where they came from.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace isocut {

std::string trimText(std::string_view s);
std::string lowerText(std::string_view s);
std::vector<std::string> splitWords(std::string_view s);

// The whole of text as an integer / a finite real; throws isocut::Error
// "<what>: '<text>' is not an integer" (or "... not a finite number") otherwise.
long long parseIntegerText(const std::string& text, const std::string& what);
double parseRealText(const std::string& text, const std::string& what);

// Exactly n numbers from the words of value; throws naming what and the count.
std::vector<long long> integersText(std::string_view value, std::size_t n, const std::string& what);
std::vector<double> realsText(std::string_view value, std::size_t n, const std::string& what);

}  // namespace isocut
