#include "viewer/layout.h"

#include <algorithm>

namespace isocut {

ViewLayout layoutFor(int windowWidth, int windowHeight, bool panel, int panelWidth)
{
    ViewLayout l;
    const int pw = panel ? std::max(0, panelWidth) : 0;
    l.imageWidth = std::max(kMinImageSide, windowWidth - pw);
    l.imageHeight = std::max(kMinImageSide, windowHeight);
    l.panelWidth = pw;
    l.panelX = std::max(0, windowWidth - pw);
    return l;
}

WindowSize windowFor(int imageWidth, int imageHeight, bool panel, int panelWidth)
{
    const int pw = panel ? std::max(0, panelWidth) : 0;
    return {std::max(kMinImageSide, imageWidth) + pw, std::max(kMinImageSide, imageHeight)};
}

}  // namespace isocut
