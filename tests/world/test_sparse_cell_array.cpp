/* Unit tests of world/SparseCellArray: reads equal a dense array under random writes, and blocks
   are allocated only where a value differs from the default and freed when all are back. */
#include "ompl_scope/world/SparseCellArray.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace ompl_scope;

TEST(SparseCellArray, ReadsEqualADenseArrayUnderRandomWrites)
{
    const Eigen::Vector3i dims(37, 21, 13);  // not multiples of the block side
    const std::size_t n = (std::size_t)dims.prod();
    SparseCellArray<int> a(dims, -1);
    std::vector<int> dense(n, -1);
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::size_t> cell(0, n - 1);
    std::uniform_int_distribution<int> value(-2, 5);
    for (int k = 0; k < 200000; ++k)
    {
        const std::size_t i = cell(rng);
        const int v = value(rng);
        a.set(i, v);
        dense[i] = v;
    }
    for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(a.get(i), dense[i]) << "cell " << i;
}

TEST(SparseCellArray, AllocatesOnlyBlocksHoldingValues)
{
    const GridGeometry g = GridGeometry::fromBox(Box3{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.4, 6.4, 3.2)}, 0.1);
    SparseCellArray<int> a(g.dims, -1);
    EXPECT_EQ(a.blocks(), 0u);
    a.set(g.index(Cell(3, 3, 3)), -1);  // the default: nothing stored
    EXPECT_EQ(a.blocks(), 0u);
    // A plane x = 20 of 64 x 32 cells spans 8 x 4 blocks.
    for (int y = 0; y < 64; ++y)
        for (int z = 0; z < 32; ++z)
            a.set(g.index(Cell(20, y, z)), 7);
    EXPECT_EQ(a.blocks(), 32u);
    EXPECT_EQ(a.get(g.index(Cell(20, 5, 5))), 7);
    EXPECT_EQ(a.get(g.index(Cell(21, 5, 5))), -1);
    for (int y = 0; y < 64; ++y)
        for (int z = 0; z < 32; ++z)
            a.set(g.index(Cell(20, y, z)), y < 8 && z < 8 ? 1 : -1);
    EXPECT_EQ(a.blocks(), 1u);
    a.reset();
    EXPECT_EQ(a.blocks(), 0u);
    EXPECT_EQ(a.get(g.index(Cell(20, 1, 1))), -1);
}
