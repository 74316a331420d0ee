#include "util/format.h"

#include <gtest/gtest.h>

TEST(Format, Commas)
{
    EXPECT_EQ(isocut::withCommas(0), "0");
    EXPECT_EQ(isocut::withCommas(999), "999");
    EXPECT_EQ(isocut::withCommas(1000), "1,000");
    EXPECT_EQ(isocut::withCommas(1234567), "1,234,567");
    EXPECT_EQ(isocut::megabytes(2130000), "2.13 MB");
}
