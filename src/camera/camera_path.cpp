#include "camera/camera_path.h"

#include "util/atomic_file.h"
#include "util/error.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace isocut {

PathCamera pathCamera(const Camera& c)
{
    return {c.eye, c.target, c.up, c.fovYDegrees};
}

Camera withPath(Camera base, const PathCamera& p)
{
    base.eye = p.eye;
    base.target = p.target;
    base.up = p.up;
    base.fovYDegrees = p.fov;
    return base;
}

std::string cameraPathText(const std::vector<PathCamera>& path)
{
    std::string out = "# isocut camera path: eye target up fov\n";
    char buf[512];
    for (const PathCamera& p : path) {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g  %.17g %.17g %.17g  %.17g %.17g %.17g  %.17g\n",
                      p.eye.x, p.eye.y, p.eye.z, p.target.x, p.target.y, p.target.z, p.up.x, p.up.y, p.up.z,
                      p.fov);
        out += buf;
    }
    return out;
}

std::vector<PathCamera> parseCameraPath(std::string_view text, const std::string& name)
{
    std::vector<PathCamera> path;
    std::istringstream in{std::string(text)};
    int lineNo = 0;
    for (std::string line; std::getline(in, line);) {
        ++lineNo;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream ws(line);
        std::vector<double> v;
        const std::string where = name + ":" + std::to_string(lineNo);
        for (std::string w; ws >> w;) {
            double x = 0;
            const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
            if (ec != std::errc() || p != w.data() + w.size() || !std::isfinite(x))
                throw Error(where + ": '" + w + "' is not a finite number");
            v.push_back(x);
        }
        if (v.empty()) continue;
        if (v.size() != 10)
            throw Error(where + ": expected 10 numbers (eye, target, up, fov), got " +
                        std::to_string(v.size()));
        PathCamera c{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, v[9]};
        try {
            validate(withPath(Camera{}, c));
        } catch (const Error& e) {
            throw Error(where + ": " + e.what());
        }
        path.push_back(c);
    }
    if (path.empty()) throw Error(name + ": no cameras in the path");
    return path;
}

std::vector<PathCamera> loadCameraPath(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string() + ": cannot open the camera path");
    std::ostringstream s;
    s << in.rdbuf();
    return parseCameraPath(s.str(), file.string());
}

void saveCameraPath(const std::vector<PathCamera>& path, const std::filesystem::path& file)
{
    const std::string text = cameraPathText(path);
    writeAtomically(file, [&](const std::filesystem::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw Error(file.string() + ": cannot write the camera path");
    });
}

}  // namespace isocut
