/* Unit tests of mapping/ExplorationMap: integration, change sets, coverage, sphere tests, clearance. */
#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/world/Raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

using namespace ompl_scope;

namespace
{
    // 4 x 4 x 2 m at 0.1 m.
    GridGeometry smallGrid()
    {
        return GridGeometry::fromBox(Box3{{0, 0, 0}, {4, 4, 2}}, 0.1);
    }
    const Box3 kTask{{0.33, 0.27, 0.12}, {3.61, 3.75, 1.55}};

    DepthFrame frame(const Eigen::Vector3d &o, const std::vector<Eigen::Vector3d> &ends, const std::vector<int> &hits)
    {
        DepthFrame f;
        f.origin = o;
        for (const auto &e : ends)
            f.ends.push_back(e.cast<float>());
        for (int h : hits)
            f.hit.push_back((std::uint8_t)h);
        return f;
    }

    // Cells of the ray o-e inside the grid (in order), the reference walk.
    std::vector<Cell> rayCells(const GridGeometry &g, const Eigen::Vector3d &o, const Eigen::Vector3d &e)
    {
        std::vector<Cell> v;
        traverseCells(g, o, e,
                      [&](const Cell &c)
                      {
                          if (g.inside(c))
                              v.push_back(c);
                          return true;
                      });
        return v;
    }

    // Reference integration: free up to the end unless occupied; a hit's end cell occupied.
    void referenceIntegrate(const GridGeometry &g, std::vector<Voxel> &s, const DepthFrame &f)
    {
        for (std::size_t r = 0; r < f.ends.size(); ++r)
        {
            const Eigen::Vector3d e = f.ends[r].cast<double>();
            const Cell ec = g.cellOf(e);
            for (const Cell &c : rayCells(g, f.origin, e))
            {
                Voxel &v = s[g.index(c)];
                if (f.hit[r] && c == ec)
                {
                    v = Voxel::Occupied;
                    break;
                }
                if (v == Voxel::Unknown)
                    v = Voxel::Free;
            }
        }
    }

    DepthFrame randomFrame(std::mt19937 &rng, const GridGeometry &g, int rays)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const Box3 b = g.bounds();
        auto pt = [&](double m)
        {
            return Eigen::Vector3d(b.min.x() + m + (b.max.x() - b.min.x() - 2 * m) * u(rng),
                                   b.min.y() + m + (b.max.y() - b.min.y() - 2 * m) * u(rng),
                                   b.min.z() + m + (b.max.z() - b.min.z() - 2 * m) * u(rng));
        };
        DepthFrame f;
        f.origin = pt(0.3);
        for (int i = 0; i < rays; ++i)
        {
            Eigen::Vector3d e = f.origin + (pt(-0.5) - f.origin) * u(rng);  // some leave the map
            f.ends.push_back(e.cast<float>());
            f.hit.push_back(u(rng) < 0.5 ? 1 : 0);
        }
        return f;
    }

    std::size_t bruteKnownInTask(const ExplorationMap &m)
    {
        const GridGeometry &g = m.geometry();
        std::size_t n = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
            if (m.state(i) != Voxel::Unknown && m.taskBox().contains(g.center(g.cellOfIndex(i))))
                ++n;
        return n;
    }

    bool bruteSphereFree(const ExplorationMap &m, const Eigen::Vector3d &p, double r)
    {
        const GridGeometry &g = m.geometry();
        const int pad = (int)std::ceil(r / g.res) + 2;
        const Cell c0 = g.cellOf(p);
        for (int z = -pad; z <= pad; ++z)
            for (int y = -pad; y <= pad; ++y)
                for (int x = -pad; x <= pad; ++x)
                {
                    const Cell c = c0 + Cell(x, y, z);
                    const Eigen::Vector3d lo = g.origin + g.res * c.cast<double>();
                    const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(g.res);
                    const double d2 = (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
                    if (d2 < r * r && m.state(c) != Voxel::Free)  // outside the grid reads Occupied
                        return false;
                }
        return true;
    }

    void checkUpdateIsDiff(const ExplorationMap &m, const std::vector<std::uint8_t> &before, const MapUpdate &u)
    {
        const GridGeometry &g = m.geometry();
        std::set<std::size_t> want;
        CellBox box;
        for (std::size_t i = 0; i < g.size(); ++i)
            if (before[i] != m.data()[i])
            {
                want.insert(i);
                box.extend(g.cellOfIndex(i));
            }
        const std::set<std::size_t> got(u.changed.begin(), u.changed.end());
        EXPECT_EQ(got.size(), u.changed.size()) << "a cell listed twice";
        EXPECT_EQ(got, want);
        EXPECT_EQ(u.box.empty(), box.empty());
        if (!box.empty())
        {
            EXPECT_EQ(u.box.min, box.min);
            EXPECT_EQ(u.box.max, box.max);
        }
    }
}  // namespace

TEST(ExplorationMap, MissRayFreesUpToItsEnd)
{
    ExplorationMap m(smallGrid(), kTask);
    const GridGeometry &g = m.geometry();
    const Eigen::Vector3d o(0.55, 0.55, 0.55), e(2.33, 1.71, 1.22);
    const MapUpdate &u = m.integrate(frame(o, {e}, {0}));
    const std::vector<Cell> cells = rayCells(g, o, e);
    ASSERT_GT(cells.size(), 20u);
    std::set<std::size_t> want;
    CellBox box;
    for (const Cell &c : cells)
    {
        EXPECT_EQ(m.state(c), Voxel::Free);
        want.insert(g.index(c));
        box.extend(c);
    }
    EXPECT_EQ(m.stateAt(e), Voxel::Free);  // the end cell too
    EXPECT_EQ(std::set<std::size_t>(u.changed.begin(), u.changed.end()), want);
    EXPECT_EQ(u.changed.size(), cells.size());
    EXPECT_EQ(u.box.min, box.min);
    EXPECT_EQ(u.box.max, box.max);
    std::size_t known = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
        known += m.state(i) != Voxel::Unknown;
    EXPECT_EQ(known, cells.size());
    // A cell just past the end stays unknown.
    EXPECT_EQ(m.stateAt(e + (e - o).normalized() * 0.15), Voxel::Unknown);
}

TEST(ExplorationMap, HitRayOccupiesItsEndCellOnly)
{
    ExplorationMap m(smallGrid(), kTask);
    const GridGeometry &g = m.geometry();
    const Eigen::Vector3d o(1.05, 1.05, 1.05), e(3.07, 1.05, 1.05);
    m.integrate(frame(o, {e}, {1}));
    EXPECT_EQ(m.stateAt(e), Voxel::Occupied);
    EXPECT_EQ(m.state(Cell(30, 10, 10)), Voxel::Occupied);
    for (int x = 10; x < 30; ++x)
        EXPECT_EQ(m.state(Cell(x, 10, 10)), Voxel::Free) << x;
    EXPECT_EQ(m.state(Cell(31, 10, 10)), Voxel::Unknown);
    EXPECT_EQ(m.lastUpdate().changed.size(), 21u);
    (void)g;
}

TEST(ExplorationMap, OccupiedIsNeverFreedByLaterRays)
{
    ExplorationMap m(smallGrid(), kTask);
    m.integrate(frame({1.05, 1.05, 1.05}, {{2.05, 1.05, 1.05}}, {1}));
    ASSERT_EQ(m.state(Cell(20, 10, 10)), Voxel::Occupied);
    // Same frame: a miss ray through the cell after a hit ray, and across frames.
    const std::vector<std::uint8_t> before = m.data();
    const MapUpdate &u = m.integrate(frame({0.35, 1.05, 1.05}, {{3.55, 1.05, 1.05}, {2.95, 1.05, 1.05}}, {0, 0}));
    EXPECT_EQ(m.state(Cell(20, 10, 10)), Voxel::Occupied);
    EXPECT_EQ(m.state(Cell(21, 10, 10)), Voxel::Free);
    EXPECT_EQ(m.state(Cell(35, 10, 10)), Voxel::Free);
    EXPECT_EQ(std::count(u.changed.begin(), u.changed.end(), m.geometry().index(Cell(20, 10, 10))), 0);
    checkUpdateIsDiff(m, before, u);
    // Within one frame: hit first, then a miss through it.
    ExplorationMap m2(smallGrid(), kTask);
    m2.integrate(frame({1.05, 2.05, 1.05}, {{2.05, 2.05, 1.05}, {3.05, 2.05, 1.05}}, {1, 0}));
    EXPECT_EQ(m2.state(Cell(20, 20, 10)), Voxel::Occupied);
    // And a miss first, then a hit in a free cell: the hit wins (listed once).
    ExplorationMap m3(smallGrid(), kTask);
    const MapUpdate &u3 = m3.integrate(frame({1.05, 2.05, 1.05}, {{3.05, 2.05, 1.05}, {2.05, 2.05, 1.05}}, {0, 1}));
    EXPECT_EQ(m3.state(Cell(20, 20, 10)), Voxel::Occupied);
    EXPECT_EQ(u3.changed.size(), 21u);
    EXPECT_EQ(std::count(u3.changed.begin(), u3.changed.end(), m3.geometry().index(Cell(20, 20, 10))), 1);
}

TEST(ExplorationMap, RandomFramesMatchReferenceAndCoverage)
{
    ExplorationMap m(smallGrid(), kTask);
    const GridGeometry &g = m.geometry();
    std::vector<Voxel> ref(g.size(), Voxel::Unknown);
    std::mt19937 rng(3);
    for (int f = 0; f < 25; ++f)
    {
        const DepthFrame fr = randomFrame(rng, g, 60);
        const std::vector<std::uint8_t> before = m.data();
        const MapUpdate &u = m.integrate(fr);
        referenceIntegrate(g, ref, fr);
        for (std::size_t i = 0; i < g.size(); ++i)
            ASSERT_EQ(m.state(i), ref[i]) << "frame " << f << " cell " << i;
        checkUpdateIsDiff(m, before, u);
        EXPECT_EQ(m.knownInTask(), bruteKnownInTask(m));
        EXPECT_NEAR(m.coverage(), bruteKnownInTask(m) * 1e-3, 1e-9);
    }
    EXPECT_GT(m.knownInTask(), 1000u);
    // Task cells: exactly the cells whose centre is in the task box.
    for (std::size_t i = 0; i < g.size(); ++i)
    {
        const Cell c = g.cellOfIndex(i);
        EXPECT_EQ(m.taskCells().contains(c), kTask.contains(g.center(c))) << c.transpose();
    }
}

TEST(ExplorationMap, TaskCellsIncludeCentresOnTheTaskBoxBoundary)
{
    // Task box faces exactly through cell centres (contains() includes the boundary).
    const Box3 task{{0.55, 0.55, 0.55}, {1.55, 1.55, 1.05}};
    ExplorationMap m(smallGrid(), task);
    const GridGeometry &g = m.geometry();
    std::size_t brute = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
        brute += task.contains(g.center(g.cellOfIndex(i)));
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a)
        cells *= (std::size_t)(m.taskCells().max[a] - m.taskCells().min[a] + 1);
    if (cells != brute)
        FAIL() << "BUG (lead): taskCells has " << cells << " cells, " << brute
               << " cell centres lie in the task box: the min side drops centres on the boundary";
    EXPECT_EQ(cells, brute);
}

TEST(ExplorationMap, SetAndCommitRecordChangesAndCoverage)
{
    ExplorationMap m(smallGrid(), kTask);
    const GridGeometry &g = m.geometry();
    m.set(Cell(10, 10, 10), Voxel::Free);
    m.set(Cell(10, 10, 10), Voxel::Occupied);  // twice in a batch: listed once
    m.set(Cell(12, 11, 9), Voxel::Free);
    m.set(Cell(-1, 0, 0), Voxel::Free);  // outside: ignored
    const MapUpdate &u = m.commit();
    EXPECT_EQ(u.changed.size(), 2u);
    EXPECT_EQ(u.box.min, Cell(10, 10, 9));
    EXPECT_EQ(u.box.max, Cell(12, 11, 10));
    EXPECT_EQ(m.state(Cell(10, 10, 10)), Voxel::Occupied);
    EXPECT_EQ(m.knownInTask(), 2u);
    EXPECT_TRUE(m.commit().changed.empty());
    EXPECT_TRUE(m.lastUpdate().box.empty());
    (void)g;
}

TEST(ExplorationMap, EveryChangeIsListedOnceOverManyFrames)
{
    // Over more frames than the per-cell change mark has values: a cell changed in a frame is
    // listed exactly once, whichever frames it changed in before.
    ExplorationMap m(smallGrid(), kTask);
    const Cell a(10, 10, 10), b(12, 11, 9);
    for (int f = 0; f < 1200; ++f)
    {
        m.set(a, f % 2 ? Voxel::Free : Voxel::Occupied);
        m.set(a, f % 2 ? Voxel::Occupied : Voxel::Free);
        m.set(a, f % 2 ? Voxel::Free : Voxel::Occupied);
        const bool changeB = f % 255 == 0 || f % 256 == 0 || f % 7 == 0;
        if (changeB)
            m.set(b, m.state(b) == Voxel::Free ? Voxel::Occupied : Voxel::Free);
        const MapUpdate &u = m.commit();
        ASSERT_EQ(u.changed.size(), changeB ? 2u : 1u) << "frame " << f;
        EXPECT_EQ(u.changed[0], m.geometry().index(a));
    }
}

TEST(ExplorationMap, CoverageDropsWhenACellIsSetBackToUnknown)
{
    ExplorationMap m(smallGrid(), kTask);
    m.set(Cell(10, 10, 10), Voxel::Free);
    m.commit();
    ASSERT_EQ(m.knownInTask(), 1u);
    m.set(Cell(10, 10, 10), Voxel::Unknown);
    m.commit();
    if (m.knownInTask() != bruteKnownInTask(m))
        FAIL() << "BUG (lead): set(c, Unknown) on a known task cell leaves knownInTask at " << m.knownInTask()
               << " (record() only counts Unknown -> known)";
    EXPECT_EQ(m.knownInTask(), 0u);
}

TEST(ExplorationMap, ResetForgetsEverything)
{
    ExplorationMap m(smallGrid(), kTask);
    std::mt19937 rng(5);
    const DepthFrame f = randomFrame(rng, m.geometry(), 80);
    const std::vector<std::size_t> first = m.integrate(f).changed;
    ASSERT_FALSE(first.empty());
    m.integrate(randomFrame(rng, m.geometry(), 80));
    m.reset();
    for (std::size_t i = 0; i < m.geometry().size(); ++i)
        ASSERT_EQ(m.state(i), Voxel::Unknown);
    EXPECT_EQ(m.knownInTask(), 0u);
    EXPECT_EQ(m.coverage(), 0.0);
    EXPECT_TRUE(m.lastUpdate().changed.empty());
    // The same frame changes the same cells again.
    std::vector<std::size_t> again = m.integrate(f).changed;
    std::vector<std::size_t> a = first;
    std::sort(a.begin(), a.end());
    std::sort(again.begin(), again.end());
    EXPECT_EQ(a, again);
    EXPECT_EQ(m.knownInTask(), bruteKnownInTask(m));
}

TEST(ExplorationMap, SphereFreeMatchesBruteForce)
{
    ExplorationMap m(smallGrid(), kTask);
    const GridGeometry &g = m.geometry();
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Mostly free with scattered unknown and occupied cells.
    for (std::size_t i = 0; i < g.size(); ++i)
    {
        const double x = u(rng);
        m.set(g.cellOfIndex(i), x < 0.97 ? Voxel::Free : x < 0.985 ? Voxel::Occupied : Voxel::Unknown);
    }
    m.commit();
    int freeCount = 0, n = 0;
    for (int t = 0; t < 3000; ++t)
    {
        const Eigen::Vector3d p(-0.2 + 4.4 * u(rng), -0.2 + 4.4 * u(rng), -0.2 + 2.4 * u(rng));
        const double r = t % 3 == 0 ? 0.0 : 0.05 + 0.3 * u(rng);
        const bool want = bruteSphereFree(m, p, r);
        ASSERT_EQ(m.sphereFree(p, r), want) << p.transpose() << " r " << r;
        freeCount += want;
        ++n;
    }
    EXPECT_GT(freeCount, 100);
    EXPECT_LT(freeCount, n - 100);
    // Exactly touching a cell's face does not overlap it (strict), a hair closer does.
    ExplorationMap e(smallGrid(), kTask);
    for (std::size_t i = 0; i < g.size(); ++i)
        e.set(g.cellOfIndex(i), Voxel::Free);
    e.set(Cell(20, 20, 10), Voxel::Occupied);
    e.commit();
    EXPECT_TRUE(e.sphereFree({2.35, 2.05, 1.05}, 0.25 - 1e-9));
    EXPECT_FALSE(e.sphereFree({2.35, 2.05, 1.05}, 0.25 + 1e-6));
}

TEST(ExplorationMap, TrackClearanceMatchesSphereTestThroughChanges)
{
    // Radii with no cell face exactly r from a centre (at e.g. 0.25 = 2.5 res the tie is decided
    // by rounding, differently in the stencil and in the scan).
    for (double r : {0.2, 0.27, 0.33})  // 0.33: a stencil of 275 cells (two-byte counts)
    {
        ExplorationMap m(smallGrid(), kTask);
        const GridGeometry &g = m.geometry();
        std::mt19937 rng(13);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        m.integrate(randomFrame(rng, g, 100));  // tracking starts on a non-empty map
        m.trackClearance(r);
        EXPECT_EQ(m.clearanceRadius(), r);
        auto check = [&](const char *when)
        {
            int safe = 0, bad = 0;
            for (std::size_t i = 0; i < g.size(); ++i)
            {
                const Cell c = g.cellOfIndex(i);
                const bool want = bruteSphereFree(m, g.center(c), r);
                if (m.cellSafe(c) != want && ++bad <= 3)
                    ADD_FAILURE() << when << " r " << r << " cell " << c.transpose() << " cellSafe " << !want;
                safe += want;
            }
            EXPECT_EQ(bad, 0) << when;
            return safe;
        };
        check("after trackClearance");
        int maxSafe = 0;
        for (int step = 0; step < 12; ++step)
        {
            if (step % 3 == 2)
                m.integrate(randomFrame(rng, g, 150));
            else
            {
                // Block writes: big free boxes, then random cells of any state.
                const Cell lo(int(u(rng) * 30), int(u(rng) * 30), int(u(rng) * 12));
                for (int z = lo.z(); z < lo.z() + 8; ++z)
                    for (int y = lo.y(); y < lo.y() + 10; ++y)
                        for (int x = lo.x(); x < lo.x() + 10; ++x)
                            m.set(Cell(x, y, z), Voxel::Free);
                for (int k = 0; k < 40; ++k)
                    m.set(Cell(int(u(rng) * 40), int(u(rng) * 40), int(u(rng) * 20)), (Voxel)(int)(u(rng) * 3));
                m.commit();
            }
            maxSafe = std::max(maxSafe, check("after a change"));
        }
        EXPECT_GT(maxSafe, 0);  // some cells became safe: the test is not vacuous
        m.reset();
        EXPECT_EQ(check("after reset"), 0);
        m.integrate(randomFrame(rng, g, 100));
        check("after reset + integrate");
        // sphereFree at a centre with the tracked radius uses the counts; elsewhere the scan.
        for (std::size_t i = 0; i < g.size(); i += 7)
        {
            const Eigen::Vector3d p = g.center(g.cellOfIndex(i));
            ASSERT_EQ(m.sphereFree(p, r), bruteSphereFree(m, p, r));
        }
    }
}

TEST(ExplorationMap, ThreadsDoNotChangeTheMapNorTheOrderOfChanges)
{
    // Dense frames from one origin (rays share cells near it, hits land on cells other rays
    // pass), integrated by one thread and by a pool: the same states, change lists in the same
    // order, and the same clearance counts.
    WorkerPool pool(3);
    ExplorationMap one(smallGrid(), kTask), many(smallGrid(), kTask);
    one.trackClearance(0.2);
    many.trackClearance(0.2);
    many.setWorkers(&pool);
    const GridGeometry &g = one.geometry();
    std::mt19937 rng(5);
    for (int frame = 0; frame < 8; ++frame)
    {
        const DepthFrame fr = randomFrame(rng, g, 2000);
        const MapUpdate u1 = one.integrate(fr);
        const MapUpdate &u2 = many.integrate(fr);
        ASSERT_FALSE(u1.changed.empty());
        EXPECT_EQ(u1.changed, u2.changed) << "frame " << frame;
        EXPECT_EQ(u1.box.min, u2.box.min);
        EXPECT_EQ(u1.box.max, u2.box.max);
        ASSERT_EQ(one.data(), many.data()) << "frame " << frame;
        EXPECT_EQ(one.knownInTask(), many.knownInTask());
        for (std::size_t i = 0; i < g.size(); ++i)
            ASSERT_EQ(one.cellSafe(g.cellOfIndex(i)), many.cellSafe(g.cellOfIndex(i))) << "cell " << i;
    }
}
