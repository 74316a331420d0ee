// A checked view of one value in a parsed JSON document that knows where it is:
// the file's name and the value's JSON pointer ("/surfaces/1/color"). Every
// accessor checks the type it expects and every object is checked against the
// keys it may hold, so a mistake in a hand-written scene file is an
// isocut::Error that says which file, where, and what was wrong
// ("scene.json: /surfaces/1/colour: unknown key (did you mean 'color'?)"),
// rather than a silently ignored field or a default in its place.
//
// Internal to the scene module: it is the only place nlohmann::json is read.
#pragma once

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace isocut {

class JsonReader {
  public:
    // file: the name messages start with; it must outlive the reader.
    JsonReader(const nlohmann::json& value, const std::string& file) : value_(&value), file_(&file) {}

    const std::string& pointer() const { return pointer_; }
    const nlohmann::json& raw() const { return *value_; }
    bool isNull() const { return value_->is_null(); }

    // Throws unless this is an object whose keys are all among `allowed`; an
    // unknown key is reported at its own path, with the closest allowed key.
    void expectObject(std::initializer_list<std::string_view> allowed) const;

    bool has(std::string_view key) const;           // present, even if null
    JsonReader member(std::string_view key) const;  // must be present
    JsonReader element(std::size_t index) const;
    std::size_t arraySize() const;  // throws unless an array

    double number() const;
    long long integer(long long lo, long long hi) const;  // throws outside [lo, hi]
    bool boolean() const;
    std::string string() const;
    glm::dvec3 vec3() const;  // an array of three numbers

    // Numbers in a closed or half-open range, with the range in the message.
    double numberIn(double lo, double hi) const;  // lo ≤ x ≤ hi
    double positive() const;                      // x > 0
    double nonNegative() const;                   // x ≥ 0

    // A string that must be one of names; returns its index.
    std::size_t oneOf(std::span<const std::string_view> names) const;

    [[noreturn]] void fail(const std::string& message) const;

  private:
    JsonReader(const nlohmann::json& value, const std::string& file, std::string pointer)
        : value_(&value), file_(&file), pointer_(std::move(pointer))
    {
    }
    [[noreturn]] void wrongType(const char* expected) const;

    const nlohmann::json* value_;
    const std::string* file_;
    std::string pointer_;  // "" = the document itself
};

// The closest of candidates to word by edit distance, when close enough to be a
// likely typo; empty otherwise.
std::string_view closestMatch(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace isocut
