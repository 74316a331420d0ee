// A failing robustness case as text, and back: the field (dims, thresholds
// and every value) and the ray (origin, direction, tMin, tMax), all numbers
// in hexfloat so the replay is bit-exact. A property failure prints this
// text; paste it into a unit test as
//
//     TEST(Regression, Something) { EXPECT_EQ(checkReplay(R"(...)"), ""); }
//
// (ray_properties.h) to rerun every property on exactly that ray and field.
#pragma once

#include "hard_fields.h"
#include "hard_rays.h"

#include <string>
#include <string_view>

namespace isocut::robustness {

struct ReplayCase {
    HardField field;
    HardRay ray;
};

// Fields above kMaxReplayVoxels are printed by name only (they are the
// deterministic ones from hardFields(): regenerate them from the seed).
inline constexpr std::size_t kMaxReplayVoxels = 4096;

std::string replayText(const HardField& field, const HardRay& ray);

// Throws isocut::Error for text that replayText did not write, or for a field
// printed by name only.
ReplayCase parseReplay(std::string_view text);

}  // namespace isocut::robustness
