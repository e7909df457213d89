/* Unit tests of world/Raycast.h: traverseCells and traverseGrid against brute force. */
#include "ompl_scope/world/Raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace ompl_scope;

namespace
{
    using Key = std::tuple<int, int, int>;
    Key key(const Cell &c)
    {
        return Key(c.x(), c.y(), c.z());
    }

    GridGeometry testGrid()
    {
        GridGeometry g;
        g.origin = Eigen::Vector3d(-0.37, 0.21, -0.5);
        g.res = 0.1;
        g.dims = Eigen::Vector3i(20, 15, 10);
        return g;
    }

    // Brute force: split [0,1] at every grid-plane crossing and take the cell of each piece's
    // midpoint; this is exactly the ordered list of cells the segment passes through.
    std::vector<Cell> bruteCells(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        std::vector<double> ts{0.0, 1.0};
        const Eigen::Vector3d d = b - a;
        for (int i = 0; i < 3; ++i)
        {
            if (std::abs(d[i]) < 1e-15)
                continue;
            const double lo = std::min(a[i], b[i]), hi = std::max(a[i], b[i]);
            for (int k = (int)std::floor((lo - g.origin[i]) / g.res) - 1;
                 k <= (int)std::ceil((hi - g.origin[i]) / g.res) + 1; ++k)
            {
                const double t = (g.origin[i] + k * g.res - a[i]) / d[i];
                if (t > 0 && t < 1)
                    ts.push_back(t);
            }
        }
        std::sort(ts.begin(), ts.end());
        std::vector<Cell> out;
        for (std::size_t k = 0; k + 1 < ts.size(); ++k)
        {
            if (ts[k + 1] - ts[k] < 1e-12)
                continue;
            const Cell c = g.cellOf(a + d * (0.5 * (ts[k] + ts[k + 1])));
            if (out.empty() || out.back() != c)
                out.push_back(c);
        }
        if (out.empty())
            out.push_back(g.cellOf(a));
        return out;
    }

    // Fine sampling: every cell a sample lands in (a subset of the exact list).
    std::set<Key> sampledCells(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b, int n)
    {
        std::set<Key> s;
        for (int i = 0; i <= n; ++i)
            s.insert(key(g.cellOf(a + (b - a) * ((double)i / n))));
        return s;
    }

    std::vector<Cell> dda(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        std::vector<Cell> v;
        traverseCells(g, a, b,
                      [&](const Cell &c)
                      {
                          v.push_back(c);
                          return true;
                      });
        return v;
    }

    Eigen::Vector3d randomPoint(std::mt19937 &rng, const Box3 &box)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        return box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }
}  // namespace

TEST(Raycast, TraverseCellsMatchesBruteForceOnRandomSegments)
{
    const GridGeometry g = testGrid();
    Box3 around = g.bounds();
    around.min -= Eigen::Vector3d::Constant(0.5);
    around.max += Eigen::Vector3d::Constant(0.5);
    std::mt19937 rng(7);
    for (int trial = 0; trial < 400; ++trial)
    {
        const Eigen::Vector3d a = randomPoint(rng, around);
        Eigen::Vector3d b = randomPoint(rng, around);
        if (trial % 4 == 0)
            b = a + (b - a) * 0.05;  // short segments too
        const std::vector<Cell> got = dda(g, a, b), want = bruteCells(g, a, b);
        ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
        for (std::size_t i = 0; i < got.size(); ++i)
            ASSERT_EQ(got[i], want[i]) << "trial " << trial << " cell " << i;
        EXPECT_EQ(got.front(), g.cellOf(a));
        EXPECT_EQ(got.back(), g.cellOf(b));
        // Consecutive cells are face neighbours.
        for (std::size_t i = 1; i < got.size(); ++i)
            EXPECT_EQ((got[i] - got[i - 1]).cwiseAbs().sum(), 1);
        // Every cell a fine sampling finds is visited.
        std::set<Key> visited;
        for (const Cell &c : got)
            visited.insert(key(c));
        for (const Key &k : sampledCells(g, a, b, 4000))
            EXPECT_TRUE(visited.count(k)) << "trial " << trial;
    }
}

TEST(Raycast, TraverseCellsDegenerateAndAxisAligned)
{
    const GridGeometry g = testGrid();
    const Eigen::Vector3d p = g.center(Cell(3, 4, 5));
    std::vector<Cell> v = dda(g, p, p);
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v[0], Cell(3, 4, 5));
    // Inside one cell.
    v = dda(g, p, p + Eigen::Vector3d(0.02, -0.03, 0.01));
    ASSERT_EQ(v.size(), 1u);
    // Along -x from cell 9 to cell 2: 8 cells in order.
    v = dda(g, g.center(Cell(9, 4, 5)), g.center(Cell(2, 4, 5)));
    ASSERT_EQ(v.size(), 8u);
    for (int i = 0; i < 8; ++i)
        EXPECT_EQ(v[i], Cell(9 - i, 4, 5));
    // Through exact cell corners (diagonal between centres): both ends, a face-connected chain.
    v = dda(g, g.center(Cell(1, 1, 1)), g.center(Cell(4, 4, 1)));
    EXPECT_EQ(v.front(), Cell(1, 1, 1));
    EXPECT_EQ(v.back(), Cell(4, 4, 1));
    EXPECT_EQ(v.size(), 7u);
    for (int i = 1; i <= 4; ++i)
        EXPECT_NE(std::find(v.begin(), v.end(), Cell(i, i, 1)), v.end());
}

TEST(Raycast, TraverseCellsStopsEarly)
{
    const GridGeometry g = testGrid();
    const Eigen::Vector3d a(-0.3, 0.25, -0.45), b(1.5, 1.6, 0.4);
    const std::vector<Cell> all = dda(g, a, b);
    ASSERT_GT(all.size(), 10u);
    std::vector<Cell> got;
    const bool finished = traverseCells(g, a, b,
                                        [&](const Cell &c)
                                        {
                                            got.push_back(c);
                                            return got.size() < 5;
                                        });
    EXPECT_FALSE(finished);
    ASSERT_EQ(got.size(), 5u);
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(got[i], all[i]);
    EXPECT_TRUE(traverseCells(g, a, b, [](const Cell &) { return true; }));
}

TEST(Raycast, TraverseGridVisitsOnlyInsideCellsWithIndices)
{
    const GridGeometry g = testGrid();
    Box3 around = g.bounds();
    around.min -= Eigen::Vector3d::Constant(1.0);
    around.max += Eigen::Vector3d::Constant(1.0);
    std::mt19937 rng(11);
    int clipped = 0, missed = 0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const Eigen::Vector3d a = randomPoint(rng, trial % 2 ? g.bounds() : around);
        const Eigen::Vector3d b = randomPoint(rng, around);
        std::vector<Cell> want;
        for (const Cell &c : bruteCells(g, a, b))
            if (g.inside(c))
                want.push_back(c);
        std::vector<Cell> got;
        const bool finished = traverseGrid(g, a, b,
                                           [&](std::size_t idx, const Cell &c)
                                           {
                                               EXPECT_TRUE(g.inside(c));
                                               EXPECT_EQ(idx, g.index(c));
                                               got.push_back(c);
                                               return true;
                                           });
        EXPECT_TRUE(finished);
        if (!g.bounds().contains(a) || !g.bounds().contains(b))
            ++clipped;
        if (want.empty())
            ++missed;
        ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
        for (std::size_t i = 0; i < got.size(); ++i)
            ASSERT_EQ(got[i], want[i]) << "trial " << trial << " cell " << i;
    }
    EXPECT_GT(clipped, 100);  // the clipping path was exercised
    EXPECT_GT(missed, 0);     // and segments missing the grid entirely
}

TEST(Raycast, TraverseGridStopsEarlyAndMissesOutside)
{
    const GridGeometry g = testGrid();
    const Eigen::Vector3d a = g.center(Cell(0, 0, 0)), b = g.center(Cell(19, 14, 9));
    std::vector<Cell> got;
    EXPECT_FALSE(traverseGrid(g, a, b,
                              [&](std::size_t, const Cell &c)
                              {
                                  got.push_back(c);
                                  return got.size() < 3;
                              }));
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[0], Cell(0, 0, 0));
    // A segment entirely outside visits nothing.
    int n = 0;
    const Eigen::Vector3d o = g.bounds().max + Eigen::Vector3d(0.5, 0.5, 0.5);
    EXPECT_TRUE(traverseGrid(g, o, o + Eigen::Vector3d(1, 0, 0),
                             [&](std::size_t, const Cell &)
                             {
                                 ++n;
                                 return true;
                             }));
    EXPECT_EQ(n, 0);
    // A segment crossing the whole grid along x from outside: every cell of its row, in order.
    const double y = g.center(Cell(0, 7, 0)).y(), z = g.center(Cell(0, 0, 3)).z();
    got.clear();
    traverseGrid(g, Eigen::Vector3d(g.origin.x() - 1, y, z), Eigen::Vector3d(g.bounds().max.x() + 1, y, z),
                 [&](std::size_t, const Cell &c)
                 {
                     got.push_back(c);
                     return true;
                 });
    ASSERT_EQ(got.size(), 20u);
    for (int i = 0; i < 20; ++i)
        EXPECT_EQ(got[i], Cell(i, 7, 3));
}
