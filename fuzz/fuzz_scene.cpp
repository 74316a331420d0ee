// The scene loader: the input is the JSON text. A scene that loads must save
// and load again to the same scene (the writer covers every field).
#include "fuzz_support.h"
#include "scene/scene_file.h"

#include <string_view>

using namespace isocut;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    fuzz::expectOnlyErrors([&] {
        const Scene s = parseScene(text, "fuzz.json", "/base", "/out");
        const std::string again = sceneToJson(s);
        const Scene t = parseScene(again, "again.json", "/base", "/out");
        ISOCUT_FUZZ_CHECK(sceneToJson(t) == again);
    });
    return 0;
}
