// Where the viewer's window puts things: the render area fills the window
// (its top-left corner at the window's, so window mouse coordinates are image
// pixels) and the panel, when shown, takes a column on the right. The image is
// shown 1:1, so the render area's size is the camera's image size: a resize or
// a panel toggle changes the camera's width and height and recasts at the new
// size. GL-free: the viewer asks for a layout whenever the framebuffer size or
// the panel changes.
//
// HiDPI. Everything here is in framebuffer pixels. Two things differ on a
// high-density screen: the window system may count the window and the mouse
// in units of several pixels (macOS, scaled Wayland: PixelScale, found from
// the window's and the framebuffer's sizes), and the desktop asks for larger
// text and controls (X11's Xft.dpi, Windows' scaling: GLFW's content scale).
// The image stays 1:1 in pixels; the panel grows with the content scale
// (panelPixels), and ImGui, which works in window units, gets its fonts
// scaled by content scale / PixelScale.
#pragma once

namespace isocut {

// The smallest render area (the --size limit's lower end): a window narrower
// than the panel plus this keeps a 16-pixel image and lets the panel overlap.
inline constexpr int kMinImageSide = 16;

struct ViewLayout {
    int imageWidth = 0, imageHeight = 0;  // the render area, from the window's top-left corner
    int panelX = 0, panelWidth = 0;       // the panel column (panelWidth 0 = hidden)
};

// The layout of a window of windowWidth x windowHeight pixels, the panel
// (panelWidth wide) shown or not. The render area is at least kMinImageSide on
// each side.
ViewLayout layoutFor(int windowWidth, int windowHeight, bool panel, int panelWidth);

// The window size that shows an image of imageWidth x imageHeight beside the
// panel (or alone): the size the viewer opens with.
struct WindowSize {
    int width = 0, height = 0;
};
WindowSize windowFor(int imageWidth, int imageHeight, bool panel, int panelWidth);

// Framebuffer pixels per window unit, along each axis (1 where the two
// agree, or while either size is zero: a minimised window).
struct PixelScale {
    double x = 1.0, y = 1.0;
};
PixelScale pixelScale(int windowWidth, int windowHeight, int framebufferWidth, int framebufferHeight);

// The panel's width in pixels for a width in unscaled units and a content
// scale (values below 1 or not finite count as 1).
int panelPixels(int panelWidth, double contentScale);

}  // namespace isocut
