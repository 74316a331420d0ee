// Reading and writing JSON scene files (docs/SCENE.md is the format's
// reference). Every field has a default, so "{}" is a complete scene; every
// unknown key, wrong type or out-of-range value is an isocut::Error naming the
// file, the JSON pointer of the value and what was expected, and a syntax error
// names its line and column.
#pragma once

#include "scene/scene.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace isocut {

// Relative volume and texture paths resolve against the scene file's
// directory; relative output paths against outputDir (left relative when
// outputDir is empty). Both directories are made absolute first.
Scene loadScene(const std::filesystem::path& file, const std::filesystem::path& outputDir = {});

// The same for JSON text; name starts every message ("scene.json"). With an
// empty baseDir relative volume/texture paths are kept as written.
Scene parseScene(std::string_view json, const std::string& name, const std::filesystem::path& baseDir = {},
                 const std::filesystem::path& outputDir = {});

// Every field, defaults included, in the order docs/SCENE.md lists them, so a
// saved scene documents itself; parseScene(sceneToJson(s), ...) == s.
std::string sceneToJson(const Scene& scene);

// Writes sceneToJson(scene) to file atomically (util/atomic_file.h).
void saveScene(const Scene& scene, const std::filesystem::path& file);

}  // namespace isocut
