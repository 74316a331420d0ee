#include "render/render_settings.h"

#include "util/error.h"

namespace isocut {

TraversalKind parseTraversal(std::string_view s)
{
    if (s == "flat") return TraversalKind::Flat;
    if (s == "hdda" || s == "hierarchical") return TraversalKind::Hierarchical;
    if (s == "auto") return TraversalKind::Auto;
    throw Error("unknown traversal '" + std::string(s) + "': expected flat, hdda or auto");
}

std::string traversalName(TraversalKind k)
{
    switch (k) {
    case TraversalKind::Flat:
        return "flat";
    case TraversalKind::Hierarchical:
        return "hdda";
    case TraversalKind::Auto:
        return "auto";
    }
    return "?";
}

NormalMethod parseNormalMethod(std::string_view s)
{
    if (s == "paper") return NormalMethod::Paper;
    if (s == "analytic") return NormalMethod::Analytic;
    throw Error("unknown normal method '" + std::string(s) + "': expected paper or analytic");
}

std::string normalMethodName(NormalMethod m)
{
    return m == NormalMethod::Paper ? "paper" : "analytic";
}

}  // namespace isocut
