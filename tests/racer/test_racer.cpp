/* Unit tests of the RACER baseline: the hgrid's split and relevance rules and its incremental
   counts against a recount, the grid tour's costs and consistency sets, FUEL's refinement with an
   end pose, and the planner's choice on a hand-made corridor. */
#include "ompl_scope/planners/racer/RacerPlanner.h"
#include "tests/util/HandMadeWorld.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace ompl_scope;

namespace
{
    using World = fixtures::HandMadeWorld;

    /** Sets the voxels whose centres lie in [lo, hi) to v. */
    void fill(World &w, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi, Voxel v)
    {
        const GridGeometry &g = w.map.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Eigen::Vector3d p = g.center(g.cellOfIndex(i));
            if ((p.array() >= lo.array()).all() && (p.array() < hi.array()).all())
                w.map.set(g.cellOfIndex(i), v);
        }
    }

    void unknownEverywhere(World &w)
    {
        const Box3 b = w.map.taskBox();
        fill(w, b.min, b.max, Voxel::Unknown);
    }
}  // namespace

TEST(RacerGrid, SplitsALevelOneCellOncePastMinFree)
{
    // 10 x 10 x 2 m: 2 x 2 level-1 cells of 5 m, 50000 voxels each.
    World w(Box3{{0, 0, 0}, {10, 10, 2}});
    unknownEverywhere(w);
    fill(w, {0, 0, 0}, {1, 1, 2}, Voxel::Free);      // cell 0: 2000 free
    fill(w, {5, 0, 0}, {8.5, 0.5, 2}, Voxel::Free);  // cell 1: 3500 free
    fill(w, {0, 5, 0}, {3, 5.5, 2}, Voxel::Free);    // cell 2: exactly 3000 free
    w.commit();
    RacerGrid grid(w.map, RacerGridConfig{5.0, 3000, 4000});
    ASSERT_EQ(grid.levelOneCount(), 4);
    const auto &C = grid.cells();
    const int n1 = grid.levelOneCount();
    EXPECT_EQ(C[0].free, 2000u);
    EXPECT_EQ(C[0].unknown, 48000u);
    EXPECT_TRUE(C[0].active);
    EXPECT_TRUE(C[2].active);  // 3000 is not more than min_free
    EXPECT_EQ(C[2].free, 3000u);
    EXPECT_FALSE(C[1].active);
    for (int k = 0; k < 4; ++k)
    {
        EXPECT_TRUE(C[n1 + 4 * 1 + k].active);
        EXPECT_EQ(C[n1 + 4 * 1 + k].parent, 1);
        EXPECT_FALSE(C[n1 + 4 * 0 + k].active);
    }
    // Quarters of cell 1: x 5-7.5 holds 2500 of the free voxels, x 7.5-10 the other 1000.
    EXPECT_EQ(C[n1 + 4].free, 2500u);
    EXPECT_EQ(C[n1 + 5].free, 1000u);
    EXPECT_EQ(C[n1 + 6].free + C[n1 + 7].free, 0u);
    // The centre is the unknown voxels' mean: x 5-7.5, y 0.5-2.5 in the first quarter.
    EXPECT_NEAR((C[n1 + 4].center - Eigen::Vector3d(6.25, 1.5, 1.0)).norm(), 0.0, 1e-9);
    EXPECT_EQ(grid.activeCellAt({6, 1, 1}), n1 + 4);
    EXPECT_EQ(grid.activeCellAt({1, 1, 1}), 0);
}

TEST(RacerGrid, RelevantByUnknownCountOrFrontier)
{
    World w(Box3{{0, 0, 0}, {10, 10, 2}});
    unknownEverywhere(w);
    fill(w, {5, 0, 0}, {8.5, 0.5, 2}, Voxel::Free);
    w.commit();
    const int n1 = 4;
    // Quarter n1 + 4 keeps 10000 unknown voxels, quarter n1 + 5 11500.
    RacerGrid at(w.map, RacerGridConfig{5.0, 3000, 10000});
    EXPECT_TRUE(at.relevant(n1 + 4));
    RacerGrid above(w.map, RacerGridConfig{5.0, 3000, 10001});
    EXPECT_FALSE(above.relevant(n1 + 4));
    EXPECT_TRUE(above.relevant(n1 + 5));
    // A frontier cluster's mean in the quarter makes it relevant whatever its counts.
    above.setFrontiers({{7, Eigen::Vector3d(6.0, 1.0, 1.0)}});
    EXPECT_TRUE(above.relevant(n1 + 4));
    EXPECT_EQ(above.cells()[n1 + 4].frontiers, std::vector<int>{7});
    // Only active cells are on the tour: cell 1 is split, so its relevant counts do not list it.
    const std::vector<int> rel = above.relevantCells();
    EXPECT_EQ(std::count(rel.begin(), rel.end(), 1), 0);
    EXPECT_EQ(std::count(rel.begin(), rel.end(), n1 + 4), 1);
    EXPECT_EQ(std::count(rel.begin(), rel.end(), 0), 1);
}

TEST(RacerGrid, IncrementalCountsEqualARecount)
{
    World w(Box3{{0, 0, 0}, {20, 10, 2}});
    unknownEverywhere(w);
    w.commit();
    RacerGrid grid(w.map, RacerGridConfig{5.0, 3000, 4000});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.0, 20.0), uy(0.0, 10.0), us(0.2, 2.5);
    int splits = 0;
    for (int frame = 0; frame < 40; ++frame)
    {
        // A few boxes per frame turn free, occupied or (rarely) back to unknown.
        for (int b = 0; b < 3; ++b)
        {
            const Eigen::Vector3d lo(ux(rng), uy(rng), 0.0);
            const Eigen::Vector3d hi = lo + Eigen::Vector3d(us(rng), us(rng), 2.0);
            const int pick = (int)(rng() % 10);
            fill(w, lo, hi, pick < 7 ? Voxel::Free : pick < 9 ? Voxel::Occupied : Voxel::Unknown);
        }
        w.commit();
        std::vector<std::size_t> changed = w.changes.changed;
        changed.insert(changed.end(), w.changes.changed.begin(), w.changes.changed.end());  // repeats are harmless
        int active1 = 0;
        for (int c = 0; c < grid.levelOneCount(); ++c)
            active1 += grid.cells()[c].active ? 1 : 0;
        grid.update(changed);
        for (int c = 0; c < grid.levelOneCount(); ++c)
            active1 -= grid.cells()[c].active ? 1 : 0;
        splits += active1;
        const RacerGrid fresh = grid.recount();
        for (std::size_t i = 0; i < grid.cells().size(); ++i)
        {
            const auto &a = grid.cells()[i], &b = fresh.cells()[i];
            ASSERT_EQ(a.unknown, b.unknown) << "frame " << frame << " cell " << i;
            ASSERT_EQ(a.free, b.free) << "frame " << frame << " cell " << i;
            ASSERT_EQ(a.center, b.center) << "frame " << frame << " cell " << i;
            ASSERT_EQ(a.active, b.active);
        }
    }
    EXPECT_GT(splits, 0);  // splits happened on the way, from the change sets
}

TEST(RacerTour, CostsFollowRacersRules)
{
    // 20 x 5 m: four level-1 cells along x; cell 0 known free (split), the others unknown.
    World w(Box3{{0, 0, 0}, {20, 5, 2}});
    fill(w, {5, 0, 0}, {20, 5, 2}, Voxel::Unknown);
    w.commit();
    RacerGrid grid(w.map, RacerGridConfig{5.0, 3000, 4000});
    const int n1 = grid.levelOneCount();
    ASSERT_EQ(n1, 4);
    ASSERT_FALSE(grid.cells()[0].active);
    const std::vector<int> cells{n1 + 0, n1 + 1, n1 + 2, n1 + 3, 1, 2, 3};
    const auto &G = grid.cells();
    // Paths 10 % longer than the distance, none between cells 1 and 2.
    const auto length = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        const bool oneTwo = ((a - G[1].center).norm() < 1e-9 && (b - G[2].center).norm() < 1e-9) ||
                            ((b - G[1].center).norm() < 1e-9 && (a - G[2].center).norm() < 1e-9);
        return oneTwo ? -1.0 : 1.1 * (a - b).norm();
    };
    const Eigen::Vector3d from(1, 1, 1);
    const std::vector<int> first{1}, second{2};
    RacerTourCosts c;  // -5, 8, 5 m
    const tsp::CostMatrix m = racerGridCosts(grid, cells, from, first, second, c, length);
    const int n = (int)cells.size();
    ASSERT_EQ(m.size(), n + 1);
    // The costs before the shifts, by RACER's rules.
    tsp::CostMatrix R(n + 1, 0.0);
    for (int i = 0; i < n; ++i)
    {
        const double d = (G[cells[i]].center - from).norm();
        R(0, i + 1) = (d < 5.0 ? 1.1 * d : 1.5 * d + 8.0) + (cells[i] == 1 ? -5.0 : 0.0);
    }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
        {
            if (i == j)
                continue;
            const int a = cells[i], b = cells[j];
            const double d = (G[a].center - G[b].center).norm();
            double r;
            if (std::abs(G[a].index.x() - G[b].index.x()) > 1)
                r = 1.5 * d + 8.0;
            else
            {
                r = ((a == 1 && b == 2) || (a == 2 && b == 1)) ? d + 8.0 : 1.1 * d;
                if (G[a].level == 2 && G[b].level == 2)
                    r -= 5.0;  // level-1 siblings
                if ((a == 1 && b == 2) || (a == 2 && b == 1))
                    r -= 5.0;  // the previous first and second cells
            }
            R(i + 1, j + 1) = r;
        }
    // Checked by hand for three entries: a far cell, a sibling pair, the pathless first-second pair.
    EXPECT_NEAR(R(0, 7), 1.5 * (G[3].center - from).norm() + 8.0, 1e-12);
    EXPECT_NEAR(R(1, 2), 1.1 * 2.5 - 5.0, 1e-9);
    EXPECT_NEAR(R(5, 6), 5.0 + 8.0 - 5.0, 1e-9);
    // m is R with row 0 and the cell block each shifted by one constant to be non-negative.
    double lo0 = 0, loB = 0;
    for (int j = 1; j <= n; ++j)
        lo0 = std::min(lo0, R(0, j));
    for (int i = 1; i <= n; ++i)
        for (int j = 1; j <= n; ++j)
            if (i != j)
                loB = std::min(loB, R(i, j));
    EXPECT_LT(loB, 0.0);  // the sibling bonus makes some arcs negative before the shift
    for (int i = 0; i <= n; ++i)
        for (int j = 1; j <= n; ++j)
            if (i != j)
            {
                EXPECT_NEAR(m(i, j), R(i, j) - (i == 0 ? lo0 : loB), 1e-9) << i << "," << j;
                EXPECT_GE(m(i, j), 0.0);
            }
    for (int i = 1; i <= n; ++i)
        EXPECT_EQ(m(i, 0), 0.0);  // open tour
}

TEST(RacerTour, ConsistentCellsOfThePreviousTour)
{
    World w(Box3{{0, 0, 0}, {20, 5, 2}});
    fill(w, {5, 0, 0}, {20, 5, 2}, Voxel::Unknown);
    w.commit();
    RacerGrid grid(w.map, RacerGridConfig{5.0, 3000, 4000});
    const int n1 = grid.levelOneCount();
    std::vector<int> first, second;
    // Last tour: a quarter of cell 0, another quarter of it, then cell 2, cell 3.
    const std::vector<int> last{n1 + 1, n1 + 3, 2, 3};
    racerConsistentCells(grid, last, {n1 + 0, n1 + 2, 1, 2, 3}, first, second);
    EXPECT_EQ(first, (std::vector<int>{n1 + 0, n1 + 2}));  // the current quarters of cell 0
    EXPECT_EQ(second, std::vector<int>{2});
    // Cell 0 gone: the next level-1 cell of the last tour is first.
    racerConsistentCells(grid, last, {1, 2, 3}, first, second);
    EXPECT_EQ(first, std::vector<int>{2});
    EXPECT_TRUE(second.empty());
    racerConsistentCells(grid, {}, {1, 2, 3}, first, second);
    EXPECT_TRUE(first.empty() && second.empty());
}

TEST(FuelRefine, EndPoseDecidesBetweenEqualViewpoints)
{
    World w(Box3{{0, 0, 0}, {10, 3, 2}});
    w.commit();
    FuelPathCost cost(*w.checker, FuelCostParams());
    VehicleState s;
    s.position = {1, 1.5, 1};
    const std::vector<Viewpoint> views{{{2, 0.5, 1}, 0.0, 20}, {{2, 2.5, 1}, 0.0, 20}};
    FuelRefineConfig cfg;
    auto endAt = [&](const Eigen::Vector3d &e)
    { return [&cost, e](const Viewpoint &v) { return cost.full(v.position, Eigen::Vector3d::Zero(), 0.0, e, 0.0); }; };
    const FuelRefined toUpper = fuelRefine(s, cost, {&views}, cfg, endAt({6, 2.5, 1}));
    ASSERT_EQ(toUpper.count, 1u);
    EXPECT_NEAR(toUpper.views[0].position.y(), 2.5, 1e-12);
    const FuelRefined toLower = fuelRefine(s, cost, {&views}, cfg, endAt({6, 0.5, 1}));
    EXPECT_NEAR(toLower.views[0].position.y(), 0.5, 1e-12);
}

TEST(RacerPlanner, FirstCellFrontiersAreToured)
{
    // Corridor 20 x 3 m: level-1 cells of 5 m (no splits); two pillars in the first cell either
    // side of the vehicle (the one at 4 m nearer), one in the second.
    World w(Box3{{0, 0, 0}, {20, 3, 2}});
    for (double x : {1.2, 4.0, 8.0})
        w.pillar(x, 1.5, 0.6);
    w.commit();
    RacerPlanner planner(w.si);
    planner.setMinFree(1000000);
    planner.resetExploration();
    VehicleState s;
    s.position = {3.0, 1.5, 1.0};
    PlanningContext ctx = w.context(s);
    const PlanResult r = planner.plan(ctx);
    ASSERT_EQ(r.status, PlanResult::Status::Goal);
    for (const char *k : {"trigger", "hgrid", "viewpoints", "grid_cost", "grid_tsp", "cost_matrix", "tsp", "refine"})
        EXPECT_TRUE(w.timer.stages().count(k)) << k;
    // Relevant: the two cells with frontiers (the others are known and frontier-free); the first
    // cell is the vehicle's.
    ASSERT_NE(planner.grid(), nullptr);
    EXPECT_EQ(planner.lastGridTour(), (std::vector<int>{0, 1}));
    // The frontier tour ends towards cell 1: the pillar away from it comes first, although the
    // other is nearer (without the second cell's pillar the nearer one is first, below).
    EXPECT_EQ(r.target, fixtures::clusterAtX(w.frontier, 1.2));
    EXPECT_TRUE(World::isViewpointOf(w.frontier.find(r.target), r.goal));
    // Keep while nothing triggers; a replan once the trajectory is about to end.
    EXPECT_EQ(w.planAgain(planner, s, 0.1, 3.0), PlanResult::Status::Keep);
    EXPECT_EQ(w.planAgain(planner, s, 0.1, 0.1), PlanResult::Status::Goal);

    World alone(Box3{{0, 0, 0}, {20, 3, 2}});
    for (double x : {1.2, 4.0})
        alone.pillar(x, 1.5, 0.6);
    alone.commit();
    RacerPlanner p2(alone.si);
    p2.setMinFree(1000000);
    p2.resetExploration();
    PlanningContext ctx3 = alone.context(s);
    const PlanResult r3 = p2.plan(ctx3);
    ASSERT_EQ(r3.status, PlanResult::Status::Goal);
    EXPECT_EQ(p2.lastGridTour(), std::vector<int>{0});
    EXPECT_EQ(r3.target, fixtures::clusterAtX(alone.frontier, 4.0));
}

TEST(RacerPlanner, NoTargetWithoutFrontier)
{
    // Known and frontier-free: the hgrid has no relevant cell and the FIS no entry.
    World w(Box3{{0, 0, 0}, {20, 3, 2}});
    w.commit();
    RacerPlanner planner(w.si);
    planner.resetExploration();
    EXPECT_EQ(w.planAgain(planner, VehicleState(), 0.0, 0.0), PlanResult::Status::NoTarget);
    ASSERT_NE(planner.grid(), nullptr);
    EXPECT_TRUE(planner.grid()->relevantCells().empty());
}
