// Two grids the same node for node and bit for bit: what a reader that reads
// part of a file, or reads it in pieces, is held to against the whole read.
#pragma once

#include <openvdb/openvdb.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace isocut::testing {

template <class T> std::uint64_t valueBits(const T& v)
{
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof v);
    return bits;
}

// Every value and node of two grids, in the trees' own order: coordinates,
// levels, active states and value bits (the background too).
template <class GridT> void expectSameTree(const GridT& a, const GridT& b)
{
    EXPECT_EQ(valueBits(a.background()), valueBits(b.background()));
    EXPECT_EQ(a.tree().leafCount(), b.tree().leafCount());
    EXPECT_EQ(a.tree().activeTileCount(), b.tree().activeTileCount());
    EXPECT_EQ(a.memUsage(), b.memUsage());
    EXPECT_EQ(a.transform(), b.transform());
    auto i = a.cbeginValueAll();
    auto j = b.cbeginValueAll();
    std::size_t n = 0, differ = 0;
    for (; i && j; ++i, ++j, ++n)
        differ += i.getCoord() != j.getCoord() || i.getDepth() != j.getDepth() ||
                  i.isValueOn() != j.isValueOn() || valueBits(*i) != valueBits(*j);
    EXPECT_FALSE(i) << "the first tree has more values";
    EXPECT_FALSE(j) << "the second tree has more values";
    EXPECT_EQ(differ, 0u) << "of " << n;
}

}  // namespace isocut::testing
