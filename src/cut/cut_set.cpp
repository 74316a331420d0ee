#include "cut/cut_set.h"

#include "util/error.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace isocut {

namespace {

bool finite(const glm::dvec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Points this far out would overflow the per-pixel float arithmetic of
// cut/cut_view.h; no scene is that large.
constexpr double kMaxCoordinate = 1e15;

}  // namespace

SurfaceMask surfaceMask(std::span<const int> surfaces)
{
    SurfaceMask m = 0;
    for (int s : surfaces) {
        if (s < 0 || s >= kMaxSurfaces)
            throw Error("cut surfaces: surface index " + std::to_string(s) + " is outside 0.." +
                        std::to_string(kMaxSurfaces - 1));
        m |= SurfaceMask(1) << s;
    }
    return m;
}

CutSet::CutSet() : groups_(1) {}

CutSet::CutSet(std::vector<CutPlane> planes) : planes_(std::move(planes))
{
    if (planes_.size() > std::size_t(kMaxPlanes))
        throw Error("cut set: " + std::to_string(planes_.size()) + " planes, at most " +
                    std::to_string(kMaxPlanes));
    for (std::size_t i = 0; i < planes_.size(); ++i) {
        CutPlane& p = planes_[i];
        const std::string name = "cut plane " + std::to_string(i);
        if (!finite(p.normal)) throw Error(name + ": normal is not finite");
        const double len = glm::length(p.normal);
        if (!(len > 0.0) || !std::isfinite(len)) throw Error(name + ": normal is zero");
        if (!finite(p.point)) throw Error(name + ": point is not finite");
        if (glm::length(p.point) > kMaxCoordinate)
            throw Error(name + ": point is farther than 1e15 from the origin");
        if (p.surfaces == 0) throw Error(name + ": applies to no surface (empty surface list)");
        p.normal /= len;
    }

    // Surfaces the same planes apply to share a group.
    std::map<std::uint64_t, int> groupOfKey;
    std::vector<std::uint64_t> keys;
    for (int s = 0; s < kMaxSurfaces; ++s) {
        std::uint64_t key = 0;
        for (std::size_t i = 0; i < planes_.size(); ++i)
            if ((planes_[i].surfaces >> s) & 1u) key |= std::uint64_t(1) << i;
        auto [it, added] = groupOfKey.emplace(key, int(keys.size()));
        if (added) keys.push_back(key);
        groupOf_[std::size_t(s)] = std::uint8_t(it->second);
    }
    if (keys.size() > std::size_t(kMaxGroups))
        throw Error("cut set: " + std::to_string(keys.size()) +
                    " different per-surface plane combinations, at most " + std::to_string(kMaxGroups));
    groups_.resize(keys.size());
    for (std::size_t g = 0; g < keys.size(); ++g)
        for (std::size_t i = 0; i < planes_.size(); ++i)
            if (planes_[i].mode == CutMode::Keep && ((keys[g] >> i) & 1u)) groups_[g].push_back(int(i));

    // One interval per region and distinct subset of its planes a group sees.
    std::vector<int> regions;
    for (const CutPlane& p : planes_)
        if (p.mode == CutMode::Carve && std::find(regions.begin(), regions.end(), p.region) == regions.end())
            regions.push_back(p.region);
    for (int r : regions) {
        std::map<std::uint64_t, std::size_t> intervalOfSubset;
        for (std::size_t g = 0; g < keys.size(); ++g) {
            std::uint64_t subset = 0;
            for (std::size_t i = 0; i < planes_.size(); ++i)
                if (planes_[i].mode == CutMode::Carve && planes_[i].region == r && ((keys[g] >> i) & 1u))
                    subset |= std::uint64_t(1) << i;
            if (subset == 0) continue;
            auto [it, added] = intervalOfSubset.emplace(subset, intervals_.size());
            if (added) {
                Interval iv;
                for (std::size_t i = 0; i < planes_.size(); ++i)
                    if ((subset >> i) & 1u) iv.planes.push_back(int(i));
                intervals_.push_back(std::move(iv));
            }
            intervals_[it->second].groups |= std::uint8_t(1u << g);
        }
    }
    if (intervals_.size() > std::size_t(kMaxIntervals))
        throw Error("cut set: " + std::to_string(intervals_.size()) +
                    " carved regions (per surface group), at most " + std::to_string(kMaxIntervals));
}

}  // namespace isocut
