#include "bench/paper_cuts.h"

#include "bench/datasets.h"
#include "camera/framing.h"
#include "render/render_volume.h"

#include <glm/geometric.hpp>

namespace isocut {

std::vector<NamedCut> paperCuts(const BenchDataset& d)
{
    const WorldBox box = d.volume->worldBox();
    const glm::dvec3 c = box.centre();
    const glm::dvec3 v = glm::normalize(d.viewFrom);
    const glm::dvec3 u = glm::normalize(d.up);
    const double halfAlongUp = 0.5 * glm::dot(glm::abs(box.hi - box.lo), glm::abs(u));
    const double w = 0.15 * halfAlongUp;

    std::vector<NamedCut> out;
    out.push_back({"near half removed", CutSet({CutPlane{c, -v, CutMode::Keep, 0, kAllSurfaces}})});
    std::vector<CutPlane> corner;
    for (int a = 0; a < 3; ++a) {
        glm::dvec3 n(0.0);
        n[a] = v[a] >= 0 ? -1.0 : 1.0;
        corner.push_back(CutPlane{c, n, CutMode::Carve, 0, kAllSurfaces});
    }
    out.push_back({"corner carved", CutSet(corner)});
    out.push_back({"band kept", CutSet({CutPlane{c - w * u, u, CutMode::Keep, 0, kAllSurfaces},
                                        CutPlane{c + w * u, -u, CutMode::Keep, 0, kAllSurfaces}})});
    return out;
}

}  // namespace isocut
