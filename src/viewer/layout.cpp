#include "viewer/layout.h"

#include <algorithm>
#include <cmath>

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

PixelScale pixelScale(int windowWidth, int windowHeight, int framebufferWidth, int framebufferHeight)
{
    PixelScale s;
    if (windowWidth > 0 && windowHeight > 0 && framebufferWidth > 0 && framebufferHeight > 0) {
        s.x = double(framebufferWidth) / double(windowWidth);
        s.y = double(framebufferHeight) / double(windowHeight);
    }
    return s;
}

int panelPixels(int panelWidth, double contentScale)
{
    const double scale = std::isfinite(contentScale) && contentScale > 1.0 ? contentScale : 1.0;
    return int(std::lround(double(std::max(0, panelWidth)) * scale));
}

}  // namespace isocut
