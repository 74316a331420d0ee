#include "viewer/layout.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace isocut;

TEST(Layout, TheImageFillsTheWindowBesideThePanel)
{
    const ViewLayout l = layoutFor(1000, 700, true, 340);
    EXPECT_EQ(l.imageWidth, 660);
    EXPECT_EQ(l.imageHeight, 700);
    EXPECT_EQ(l.panelX, 660);
    EXPECT_EQ(l.panelWidth, 340);
}

TEST(Layout, AHiddenPanelGivesTheWholeWindowToTheImage)
{
    const ViewLayout l = layoutFor(1000, 700, false, 340);
    EXPECT_EQ(l.imageWidth, 1000);
    EXPECT_EQ(l.imageHeight, 700);
    EXPECT_EQ(l.panelWidth, 0);
}

TEST(Layout, ATinyWindowKeepsTheSmallestImage)
{
    const ViewLayout l = layoutFor(300, 5, true, 340);
    EXPECT_EQ(l.imageWidth, kMinImageSide);
    EXPECT_EQ(l.imageHeight, kMinImageSide);
    EXPECT_EQ(l.panelX, 0);  // the panel overlaps what little there is
}

TEST(Layout, TheOpeningWindowShowsTheImageAtItsSize)
{
    for (const bool panel : {true, false}) {
        const WindowSize w = windowFor(256, 192, panel, 340);
        EXPECT_EQ(w.width, panel ? 596 : 256);
        EXPECT_EQ(w.height, 192);
        const ViewLayout l = layoutFor(w.width, w.height, panel, 340);
        EXPECT_EQ(l.imageWidth, 256);
        EXPECT_EQ(l.imageHeight, 192);
    }
}

TEST(Layout, PixelScaleIsFramebufferPixelsPerWindowUnit)
{
    const PixelScale retina = pixelScale(800, 600, 1600, 1200);
    EXPECT_EQ(retina.x, 2.0);
    EXPECT_EQ(retina.y, 2.0);
    const PixelScale x11 = pixelScale(800, 600, 800, 600);
    EXPECT_EQ(x11.x, 1.0);
    const PixelScale odd = pixelScale(1000, 500, 1500, 750);  // a 150% Wayland scale
    EXPECT_EQ(odd.x, 1.5);
    EXPECT_EQ(odd.y, 1.5);
    const PixelScale minimised = pixelScale(0, 0, 0, 0);
    EXPECT_EQ(minimised.x, 1.0);
    EXPECT_EQ(minimised.y, 1.0);
}

TEST(Layout, ThePanelGrowsWithTheContentScaleTheImageDoesNot)
{
    EXPECT_EQ(panelPixels(340, 1.0), 340);
    EXPECT_EQ(panelPixels(340, 2.0), 680);
    EXPECT_EQ(panelPixels(340, 1.25), 425);
    EXPECT_EQ(panelPixels(340, 0.5), 340);  // never smaller than designed
    EXPECT_EQ(panelPixels(340, std::nan("")), 340);
    const ViewLayout l = layoutFor(1000, 600, true, panelPixels(340, 2.0));
    EXPECT_EQ(l.imageWidth, 320);
    EXPECT_EQ(l.panelX, 320);
    EXPECT_EQ(l.panelWidth, 680);
}
