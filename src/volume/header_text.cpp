#include "volume/header_text.h"

#include "util/error.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace isocut {

std::string trimText(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace((unsigned char)s[b])) ++b;
    while (e > b && std::isspace((unsigned char)s[e - 1])) --e;
    return std::string(s.substr(b, e - b));
}

std::string lowerText(std::string_view s)
{
    std::string out(s);
    for (char& c : out) c = char(std::tolower((unsigned char)c));
    return out;
}

std::vector<std::string> splitWords(std::string_view s)
{
    std::istringstream is{std::string(s)};
    std::vector<std::string> out;
    for (std::string w; is >> w;) out.push_back(w);
    return out;
}

long long parseIntegerText(const std::string& text, const std::string& what)
{
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
        throw Error(what + ": '" + text + "' is not an integer");
    return v;
}

double parseRealText(const std::string& text, const std::string& what)
{
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw Error(what + ": '" + text + "' is not a finite number");
    return v;
}

namespace {
std::vector<std::string> exactly(std::string_view value, std::size_t n, const std::string& what)
{
    std::vector<std::string> w = splitWords(value);
    if (w.size() != n)
        throw Error(what + ": expected " + std::to_string(n) + " numbers, found " + std::to_string(w.size()));
    return w;
}
}  // namespace

std::vector<long long> integersText(std::string_view value, std::size_t n, const std::string& what)
{
    std::vector<long long> out;
    for (const std::string& w : exactly(value, n, what)) out.push_back(parseIntegerText(w, what));
    return out;
}

std::vector<double> realsText(std::string_view value, std::size_t n, const std::string& what)
{
    std::vector<double> out;
    for (const std::string& w : exactly(value, n, what)) out.push_back(parseRealText(w, what));
    return out;
}

}  // namespace isocut
