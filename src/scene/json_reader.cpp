#include "scene/json_reader.h"

#include "util/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

namespace isocut {

namespace {

// RFC 6901: '~' and '/' inside a key are escaped.
std::string escapePointerToken(std::string_view key)
{
    std::string out;
    for (const char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

std::size_t editDistance(std::string_view a, std::string_view b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string formatNumber(double x)
{
    std::ostringstream s;
    s << x;
    return s.str();
}

std::string joinQuoted(std::span<const std::string_view> names)
{
    std::string out;
    for (const std::string_view n : names) {
        if (!out.empty()) out += ", ";
        out += "'" + std::string(n) + "'";
    }
    return out;
}

}  // namespace

std::string_view closestMatch(std::string_view word, std::span<const std::string_view> candidates)
{
    std::string_view best;
    std::size_t bestDistance = std::string_view::npos;
    for (const std::string_view c : candidates) {
        const std::size_t d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    // A third of the word may be wrong (colour → color, treshold → threshold)
    // before a suggestion stops being helpful.
    const std::size_t allowed = std::max<std::size_t>(1, word.size() / 3);
    return bestDistance <= allowed ? best : std::string_view();
}

void JsonReader::fail(const std::string& message) const
{
    throw Error(*file_ + ": " + (pointer_.empty() ? std::string("(top level)") : pointer_) + ": " + message);
}

void JsonReader::wrongType(const char* expected) const
{
    fail(std::string("expected ") + expected + ", got " + value_->type_name());
}

void JsonReader::expectObject(std::initializer_list<std::string_view> allowed) const
{
    if (!value_->is_object()) wrongType("an object");
    const std::span<const std::string_view> keys(allowed.begin(), allowed.size());
    for (const auto& [key, value] : value_->items()) {
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
        const JsonReader at(value, *file_, pointer_ + "/" + escapePointerToken(key));
        const std::string_view hint = closestMatch(key, keys);
        if (!hint.empty()) at.fail("unknown key (did you mean '" + std::string(hint) + "'?)");
        at.fail("unknown key (expected one of " + joinQuoted(keys) + ")");
    }
}

bool JsonReader::has(std::string_view key) const
{
    return value_->is_object() && value_->find(key) != value_->end();
}

JsonReader JsonReader::member(std::string_view key) const
{
    if (!value_->is_object()) wrongType("an object");
    const auto it = value_->find(key);
    if (it == value_->end()) fail("missing key '" + std::string(key) + "'");
    return JsonReader(*it, *file_, pointer_ + "/" + escapePointerToken(key));
}

JsonReader JsonReader::element(std::size_t index) const
{
    if (!value_->is_array()) wrongType("an array");
    if (index >= value_->size()) fail("index " + std::to_string(index) + " out of range");
    return JsonReader((*value_)[index], *file_, pointer_ + "/" + std::to_string(index));
}

std::size_t JsonReader::arraySize() const
{
    if (!value_->is_array()) wrongType("an array");
    return value_->size();
}

double JsonReader::number() const
{
    if (!value_->is_number()) wrongType("a number");
    return value_->get<double>();
}

long long JsonReader::integer(long long lo, long long hi) const
{
    if (!value_->is_number_integer()) wrongType("an integer");
    // Unsigned values beyond long long are out of every range we accept.
    if (value_->is_number_unsigned() && value_->get<std::uint64_t>() > std::uint64_t(hi))
        fail("must be at most " + std::to_string(hi) + ", got " + value_->dump());
    const long long v = value_->get<long long>();
    if (v < lo || v > hi)
        fail("must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
    return v;
}

bool JsonReader::boolean() const
{
    if (!value_->is_boolean()) wrongType("true or false");
    return value_->get<bool>();
}

std::string JsonReader::string() const
{
    if (!value_->is_string()) wrongType("a string");
    return value_->get<std::string>();
}

glm::dvec3 JsonReader::vec3() const
{
    if (!value_->is_array() || value_->size() != 3) {
        if (value_->is_array())
            fail("expected an array of 3 numbers, got " + std::to_string(value_->size()) + " elements");
        wrongType("an array of 3 numbers");
    }
    return {element(0).number(), element(1).number(), element(2).number()};
}

double JsonReader::numberIn(double lo, double hi) const
{
    const double x = number();
    if (!(x >= lo && x <= hi))
        fail("must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(x));
    return x;
}

double JsonReader::positive() const
{
    const double x = number();
    if (!(x > 0.0)) fail("must be positive, got " + formatNumber(x));
    return x;
}

double JsonReader::nonNegative() const
{
    const double x = number();
    if (!(x >= 0.0)) fail("must not be negative, got " + formatNumber(x));
    return x;
}

std::size_t JsonReader::oneOf(std::span<const std::string_view> names) const
{
    const std::string s = string();
    const auto it = std::find(names.begin(), names.end(), s);
    if (it != names.end()) return std::size_t(it - names.begin());
    const std::string_view hint = closestMatch(s, names);
    fail("'" + s + "' is not one of " + joinQuoted(names) +
         (hint.empty() ? std::string() : " (did you mean '" + std::string(hint) + "'?)"));
}

}  // namespace isocut
