#include "util/atomic_file.h"

#include "util/error.h"

#include <random>
#include <system_error>

namespace isocut {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write)
{
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error("cannot write '" + path.string() + "': directory '" + dir.string() + "' does not exist");

    // Keep the extension last: tools that pick a format by name see the real one.
    std::random_device rd;
    std::string name = path.stem().string();
    name.insert(0, 1, '.');
    name += ".tmp" + std::to_string(rd() % 1000000);
    name += path.extension().string();
    const fs::path tmp = dir / name;
    try {
        write(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignore;
        fs::remove(tmp, ignore);
        throw Error("cannot write '" + path.string() + "': " + ec.message());
    }
}

}  // namespace isocut
