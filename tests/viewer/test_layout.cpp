#include "viewer/layout.h"

#include <gtest/gtest.h>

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
