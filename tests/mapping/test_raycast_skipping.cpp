/* Unit tests of the block-skipping ray traversal (world/BlockRaycast.h) and its block distances
   (world/BlockDistance.h): the same cells as traverseGrid minus the skipped blocks, the same first
   hit when the skipped blocks hold nothing, and jumps that change nothing but the cost. */
#include "ompl_scope/world/BlockDistance.h"
#include "ompl_scope/world/BlockRaycast.h"
#include "ompl_scope/world/Raycast.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace ompl_scope;

namespace
{
    GridGeometry testGrid()
    {
        GridGeometry g;
        g.origin = Eigen::Vector3d(-1.37, 0.21, -0.5);
        g.res = 0.1;
        g.dims = Eigen::Vector3i(37, 26, 18);  // not multiples of the block size
        return g;
    }

    Eigen::Vector3d randomPoint(std::mt19937 &rng, const Box3 &box)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        return box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }

    struct Cast
    {
        std::vector<std::size_t> cells;
        bool finished{true};
    };

    // Rounding at a block face may let the cell loop take one step into the next block before the
    // block loop moves there: that cell is visited twice in a row when its block is traversed, and
    // once, harmlessly, when it is skipped. Drop both to compare with traverseGrid.
    std::vector<std::size_t> normalised(const std::vector<std::size_t> &cells, const GridGeometry &g,
                                        const BlockGrid &blocks, const std::vector<std::uint8_t> &skipBlock,
                                        std::size_t lastBlock)
    {
        std::vector<std::size_t> out;
        for (std::size_t i : cells)
        {
            const std::size_t bi = blocks.indexOfCell(g.cellOfIndex(i));
            if ((skipBlock.empty() || !skipBlock[bi] || bi == lastBlock) && (out.empty() || out.back() != i))
                out.push_back(i);
        }
        return out;
    }

    Cast plain(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
               const std::vector<std::uint8_t> &occ)
    {
        Cast c;
        c.finished = traverseGrid(g, a, b,
                                  [&](std::size_t i, const Cell &cell)
                                  {
                                      EXPECT_EQ(i, g.index(cell));
                                      c.cells.push_back(i);
                                      return occ.empty() || !occ[i];
                                  });
        return c;
    }

    Cast skipping(const GridGeometry &g, const BlockGrid &blocks, const std::vector<std::uint8_t> &skipBlock,
                  const Eigen::Vector3d &a, const Eigen::Vector3d &b, const std::vector<std::uint8_t> &occ)
    {
        Cast c;
        c.finished = traverseGridSkipping(
            g, blocks, a, b, [&](std::size_t bi) { return skipBlock[bi] != 0; },
            [&](std::size_t i, const Cell &cell)
            {
                EXPECT_TRUE(g.inside(cell));
                EXPECT_EQ(i, g.index(cell));
                c.cells.push_back(i);
                return occ.empty() || !occ[i];
            });
        return c;
    }
}  // namespace

TEST(RaycastSkipping, VisitsTheUnskippedCellsOfTraverseGridInOrder)
{
    const GridGeometry g = testGrid();
    const BlockGrid blocks = BlockGrid::of(g);
    Box3 around = g.bounds();
    around.min -= Eigen::Vector3d::Constant(0.6);
    around.max += Eigen::Vector3d::Constant(0.6);
    std::mt19937 rng(5);
    std::vector<std::uint8_t> skipBlock(blocks.size());
    for (int trial = 0; trial < 600; ++trial)
    {
        for (auto &s : skipBlock)
            s = (rng() % 3) != 0;  // two thirds skipped
        const Eigen::Vector3d a = randomPoint(rng, trial % 3 ? g.bounds() : around);
        const Eigen::Vector3d b = randomPoint(rng, around);
        const Cast all = plain(g, a, b, {}), got = skipping(g, blocks, skipBlock, a, b, {});
        EXPECT_TRUE(got.finished);
        std::vector<std::size_t> want;
        const std::size_t lastBlock = all.cells.empty() ? 0 : blocks.indexOfCell(g.cellOfIndex(all.cells.back()));
        for (std::size_t i : all.cells)
        {
            const std::size_t bi = blocks.indexOfCell(g.cellOfIndex(i));
            if (!skipBlock[bi] || bi == lastBlock)
                want.push_back(i);
        }
        ASSERT_EQ(normalised(got.cells, g, blocks, skipBlock, lastBlock), want) << "trial " << trial;
    }
}

TEST(RaycastSkipping, FindsTheSameFirstHitWhenSkippingEmptyBlocks)
{
    const GridGeometry g = testGrid();
    const BlockGrid blocks = BlockGrid::of(g);
    std::mt19937 rng(9);
    std::vector<std::uint8_t> occ(g.size(), 0);
    for (auto &o : occ)
        o = (rng() % 200) == 0;  // sparse: most blocks empty
    std::vector<std::uint8_t> empty(blocks.size(), 1);
    for (std::size_t i = 0; i < g.size(); ++i)
        if (occ[i])
            empty[blocks.indexOfCell(g.cellOfIndex(i))] = 0;
    int hits = 0;
    for (int trial = 0; trial < 2000; ++trial)
    {
        const Eigen::Vector3d a = randomPoint(rng, g.bounds());
        const Eigen::Vector3d b = a + 3.0 * Eigen::Vector3d::Random();
        const Cast all = plain(g, a, b, occ), got = skipping(g, blocks, empty, a, b, occ);
        ASSERT_EQ(all.finished, got.finished) << "trial " << trial;
        if (!all.finished)
        {
            ++hits;
            ASSERT_EQ(all.cells.back(), got.cells.back()) << "trial " << trial;
        }
    }
    EXPECT_GT(hits, 100);
}

TEST(RaycastSkipping, DegenerateSegments)
{
    const GridGeometry g = testGrid();
    const BlockGrid blocks = BlockGrid::of(g);
    const std::vector<std::uint8_t> none(blocks.size(), 0), every(blocks.size(), 1);
    // A point: its own cell, even when its block is skipped.
    const Eigen::Vector3d p = g.center(Cell(5, 6, 7));
    for (const auto *s : {&none, &every})
    {
        const Cast c = skipping(g, blocks, *s, p, p, {});
        ASSERT_EQ(c.cells.size(), 1u);
        EXPECT_EQ(c.cells[0], g.index(Cell(5, 6, 7)));
    }
    // Axis-aligned across the grid from outside: the whole row, or only b's block when all skip.
    const double y = g.center(Cell(0, 3, 0)).y(), z = g.center(Cell(0, 0, 9)).z();
    const Eigen::Vector3d a(g.origin.x() - 1, y, z), b(g.bounds().max.x() + 1, y, z);
    EXPECT_EQ(normalised(skipping(g, blocks, none, a, b, {}).cells, g, blocks, {}, 0).size(), 37u);
    const std::size_t lastBlock = blocks.indexOfCell(Cell(36, 3, 9));
    const std::vector<std::size_t> c =
        normalised(skipping(g, blocks, every, a, b, {}).cells, g, blocks, every, lastBlock);
    ASSERT_EQ(c.size(), 1u);  // the last block holds only cell x = 36
    EXPECT_EQ(c[0], g.index(Cell(36, 3, 9)));
    // Entirely outside: nothing.
    const Eigen::Vector3d o = g.bounds().max + Eigen::Vector3d(0.5, 0.5, 0.5);
    EXPECT_TRUE(skipping(g, blocks, none, o, o + Eigen::Vector3d(1, 0, 0), {}).cells.empty());
}

namespace
{
    // Brute-force Chebyshev distance (capped) from each block to the nearest unskippable one.
    std::vector<int> bruteDistance(const BlockGrid &blocks, const std::vector<std::uint8_t> &skippable, int cap)
    {
        std::vector<int> d(blocks.size(), cap);
        const Eigen::Vector3i n = blocks.dims;
        auto at = [&](int x, int y, int z)
        { return (std::size_t)x + (std::size_t)n.x() * (y + (std::size_t)n.y() * z); };
        for (int z = 0; z < n.z(); ++z)
            for (int y = 0; y < n.y(); ++y)
                for (int x = 0; x < n.x(); ++x)
                    if (!skippable[at(x, y, z)])
                        for (int qz = 0; qz < n.z(); ++qz)
                            for (int qy = 0; qy < n.y(); ++qy)
                                for (int qx = 0; qx < n.x(); ++qx)
                                {
                                    const int c = std::max({std::abs(qx - x), std::abs(qy - y), std::abs(qz - z)});
                                    int &v = d[at(qx, qy, qz)];
                                    v = std::min(v, c);
                                }
        return d;
    }

    // A sparse scene: a few boxes of occupied blocks in open space, so rays jump far.
    std::vector<std::uint8_t> sparseSkippable(const BlockGrid &blocks, std::mt19937 &rng)
    {
        std::vector<std::uint8_t> s(blocks.size(), 1);
        for (int k = 0; k < 4; ++k)
        {
            const int x = (int)(rng() % blocks.dims.x()), y = (int)(rng() % blocks.dims.y()),
                      z = (int)(rng() % blocks.dims.z());
            for (int dz = 0; dz < 2; ++dz)
                for (int dy = 0; dy < 2; ++dy)
                    if (z + dz < blocks.dims.z() && y + dy < blocks.dims.y())
                        s[x + (std::size_t)blocks.dims.x() * (y + dy + (std::size_t)blocks.dims.y() * (z + dz))] = 0;
        }
        return s;
    }
}  // namespace

TEST(BlockDistance, RefreshMatchesBruteForceAndBlockLowers)
{
    const BlockGrid blocks = BlockGrid::of(testGrid());
    std::mt19937 rng(21);
    for (int trial = 0; trial < 20; ++trial)
    {
        std::vector<std::uint8_t> skippable(blocks.size());
        for (auto &v : skippable)
            v = (rng() % 10) != 0;
        const int cap = 1 + trial % 5;
        BlockDistance bd(blocks, cap);
        bd.refresh(Eigen::Vector3i::Zero(), blocks.dims, [&](std::size_t b) { return skippable[b] != 0; });
        const std::vector<int> want = bruteDistance(blocks, skippable, cap);
        for (std::size_t b = 0; b < blocks.size(); ++b)
            ASSERT_EQ(bd[b], want[b]) << "trial " << trial << " block " << b;
        // A block turns unskippable: block() lowers the field to the new brute-force one.
        const Eigen::Vector3i c((int)(rng() % blocks.dims.x()), (int)(rng() % blocks.dims.y()),
                                (int)(rng() % blocks.dims.z()));
        skippable[c.x() + (std::size_t)blocks.dims.x() * (c.y() + (std::size_t)blocks.dims.y() * c.z())] = 0;
        bd.block(c);
        const std::vector<int> want2 = bruteDistance(blocks, skippable, cap);
        for (std::size_t b = 0; b < blocks.size(); ++b)
            ASSERT_EQ(bd[b], want2[b]) << "trial " << trial << " block " << b;
        // Refreshing only a window around some blocks gives the same values there.
        for (auto &v : skippable)
            v = v || (rng() % 3) == 0;
        const Eigen::Vector3i lo(2, 1, 0), hi(5, 4, 2);
        bd.refresh(lo, hi, [&](std::size_t b) { return skippable[b] != 0; });
        const std::vector<int> want3 = bruteDistance(blocks, skippable, cap);
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                {
                    const std::size_t b = x + (std::size_t)blocks.dims.x() * (y + (std::size_t)blocks.dims.y() * z);
                    ASSERT_EQ(bd[b], want3[b]) << "trial " << trial;
                }
    }
}

TEST(BlockRaycaster, JumpsVisitWhatSingleStepsVisit)
{
    const GridGeometry g = testGrid();
    const BlockRaycaster caster(g);
    const BlockGrid &blocks = caster.blocks();
    Box3 around = g.bounds();
    around.min -= Eigen::Vector3d::Constant(0.6);
    around.max += Eigen::Vector3d::Constant(0.6);
    std::mt19937 rng(17);
    long jumpsPossible = 0;
    for (int scene = 0; scene < 20; ++scene)
    {
        const std::vector<std::uint8_t> skippable = sparseSkippable(blocks, rng);
        BlockDistance bd(blocks, 6);
        bd.refresh(Eigen::Vector3i::Zero(), blocks.dims, [&](std::size_t b) { return skippable[b] != 0; });
        for (int trial = 0; trial < 300; ++trial)
        {
            const Eigen::Vector3d a = randomPoint(rng, trial % 3 ? g.bounds() : around);
            const Eigen::Vector3d b = randomPoint(rng, around);
            std::vector<std::size_t> stepped, jumped;
            auto rec = [](std::vector<std::size_t> &v)
            {
                return [&v](std::size_t i, const Cell &)
                {
                    v.push_back(i);
                    return true;
                };
            };
            caster.traverse(
                a, b, [&](std::size_t bi) { return bd[bi] > 0 ? 1 : 0; }, rec(stepped));
            caster.traverse(
                a, b,
                [&](std::size_t bi)
                {
                    jumpsPossible += bd[bi] > 1;
                    return bd[bi];
                },
                rec(jumped));
            // Both are traverseGrid's cells outside the skipped blocks (b's block included), up
            // to the rounding steps into skipped blocks (which jumps, recomputing crossing times,
            // may take or not).
            const Cast all = plain(g, a, b, {});
            const std::size_t lastBlock = all.cells.empty() ? 0 : blocks.indexOfCell(g.cellOfIndex(all.cells.back()));
            const std::vector<std::size_t> want = normalised(all.cells, g, blocks, skippable, lastBlock);
            ASSERT_EQ(normalised(stepped, g, blocks, skippable, lastBlock), want)
                << "scene " << scene << " trial " << trial;
            ASSERT_EQ(normalised(jumped, g, blocks, skippable, lastBlock), want)
                << "scene " << scene << " trial " << trial;
        }
    }
    EXPECT_GT(jumpsPossible, 1000);  // the jumps were exercised
}
