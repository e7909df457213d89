/* Unit tests of the FUEL / FAEP baselines: edge costs by hand, the FIS under the PCA split and
   incremental updates, the tour and the goal on a hand-made corridor, FAEP's first-leg terms. */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/OctomapMirror.h"
#include "ompl_scope/planners/fuel/FaepPlanner.h"
#include "ompl_scope/planners/fuel/FuelPlanner.h"
#include "ompl_scope/trajectory/Trajectory.h"
#include "tests/util/HandMadeWorld.h"

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

#include <cmath>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    // A corridor x in [0, 14], y in [0, 3], z in [0, 2]: known free except unknown pillars.
    using World = fixtures::HandMadeWorld;

    const Box3 kCorridor{{0, 0, 0}, {14, 3, 2}};
}  // namespace

TEST(FuelCost, AgainstHandValues)
{
    FuelCostParams p;  // v 2, yd 1.57, w_dir 1.5
    const Eigen::Vector3d o(0, 0, 1), east(1, 0, 0), zero(0, 0, 0);
    // Moving east, goal 4 m north: L/v = 2, heading term 1.5 * pi/2; the yaw term is smaller.
    EXPECT_NEAR(FuelPathCost::cost(4.0, o, east, 0.0, o + Eigen::Vector3d(0, 4, 0), 1.0, p), 2.0 + 1.5 * M_PI / 2,
                1e-9);
    // At rest the heading term vanishes; a half turn (pi / 1.57 = 2.0010 s) dominates L/v = 2.
    EXPECT_NEAR(FuelPathCost::cost(4.0, o, zero, 0.0, o + Eigen::Vector3d(0, 4, 0), M_PI, p), M_PI / 1.57, 1e-9);
    // Straight ahead, no turn: L/v only, and L is the given length (a detour), not the distance.
    EXPECT_NEAR(FuelPathCost::cost(7.0, o, east, 0.0, o + Eigen::Vector3d(4, 0, 0), 0.0, p), 3.5, 1e-9);
    // Yaw wraps: from 3.0 to -3.0 is 0.283 rad, not 6.
    EXPECT_NEAR(FuelPathCost::cost(0.0, o, zero, 3.0, o, -3.0, p), (2 * M_PI - 6.0) / 1.57, 1e-9);
    // Straight segment length in free space, "unreachable" for an enclosed goal.
    World w(kCorridor);
    w.commit();
    FuelPathCost c(*w.checker, p);
    EXPECT_NEAR(c.length({1, 1.5, 1}, {5, 1.5, 1}), 4.0, 1e-9);
    w.map.set(w.map.geometry().cellOf({8, 1.5, 1}), Voxel::Occupied);
    w.commit();
    EXPECT_EQ(c.length({1, 1.5, 1}, {8, 1.5, 1}), p.unreachable);
}

TEST(FuelCost, DetourAroundAPillarIsLongerThanTheDistance)
{
    World w(kCorridor);
    w.pillar(5.0, 1.5, 1.0);
    w.commit();
    FuelPathCost c(*w.checker, FuelCostParams());
    Waypoints path;
    const Eigen::Vector3d a(3.5, 1.5, 1.0), b(6.5, 1.5, 1.0);
    const double L = c.length(a, b, &path);
    ASSERT_LT(L, 1000.0);
    EXPECT_GT(L, 3.0 + 0.3);  // must go around the 1 m pillar (plus the 0.2 m radius)
    for (std::size_t i = 1; i < path.size(); ++i)
        EXPECT_TRUE(w.checker->segmentFreeInGrid(path[i - 1], path[i]));
}

TEST(FuelCost, LengthsOnTwoThreadsAreTheOneThreadLengths)
{
    World w(kCorridor);
    w.pillar(5.0, 1.5, 1.0);
    w.pillar(9.0, 1.5, 1.0);
    w.commit();
    // Straight segments, detours round either pillar (bounded A*) and an unreachable end.
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> q;
    for (double x0 : {1.0, 3.5, 6.5})
        for (double x1 : {2.0, 6.5, 10.5, 12.0})
            q.emplace_back(Eigen::Vector3d(x0, 1.5, 1.0), Eigen::Vector3d(x1, 1.5, 1.0));
    q.emplace_back(Eigen::Vector3d(1.0, 1.5, 1.0), Eigen::Vector3d(5.0, 1.5, 1.0));  // inside a pillar
    FuelPathCost one(*w.checker, FuelCostParams()), two(*w.checker, FuelCostParams());
    WorkerPool pool(2);
    const std::vector<double> a = one.lengths(q, nullptr), b = two.lengths(q, &pool);
    ASSERT_EQ(b.size(), q.size());
    for (std::size_t k = 0; k < q.size(); ++k)
        EXPECT_EQ(a[k], b[k]) << "query " << k;
    EXPECT_GT(one.searches(), 0u);
    EXPECT_EQ(two.searches(), one.searches());
    EXPECT_EQ(a.back(), FuelCostParams().unreachable);
}

TEST(FuelFrontierInfo, FollowsTheSplitAndUpdatesIncrementally)
{
    // One wide unknown wall piece (12 m along x) is split by PCA into pieces no wider than 2 m:
    // halves of 6 m, then quarters of 3 m.
    World w(Box3{{0, 0, 0}, {14, 6, 2}});
    for (double x = 1.05; x < 13.0; x += 0.1)
        w.pillar(x, 5.5, 0.1);
    w.commit();
    ASSERT_GE(w.frontier.clusters().size(), 4u);
    for (const auto &c : w.frontier.clusters())
        for (const auto &s : c.samples)
            EXPECT_LE((s - c.mean).head<2>().norm(), w.frontier.config().split_xy + 1e-9);
    FuelFrontierInfo fis;
    auto st = fis.syncEntries(w.frontier, w.blacklist);
    std::size_t live = 0;
    for (const auto &c : w.frontier.clusters())
        live += c.viewpoints.empty() ? 0 : 1;
    EXPECT_EQ(st.added, live);
    EXPECT_EQ(fis.entries().size(), live);
    FuelPathCost cost(*w.checker, FuelCostParams());
    const std::size_t n = fis.entries().size();
    EXPECT_EQ(fis.updateCosts(cost), n * (n - 1) / 2);
    // Symmetric costs, at least the straight time between the top viewpoints.
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            if (i != j)
            {
                EXPECT_EQ(fis.cost(i, j), fis.cost(j, i));
                const double d = (fis.entries()[i].views[0].position - fis.entries()[j].views[0].position).norm();
                EXPECT_GE(fis.cost(i, j), d / 2.0 - 1e-9);
            }
    // Nothing changed: nothing to compute. A new pillar: only its pairs with the old entries.
    EXPECT_EQ(fis.syncEntries(w.frontier, w.blacklist).added, 0u);
    EXPECT_EQ(fis.updateCosts(cost), 0u);
    w.pillar(2.0, 2.0, 0.6);
    w.commit();
    st = fis.syncEntries(w.frontier, w.blacklist);
    ASSERT_EQ(st.added, 1u);
    EXPECT_EQ(st.removed, 0u);
    EXPECT_EQ(fis.updateCosts(cost), n);
    // Blacklisting a top viewpoint re-makes that entry without it.
    const int id = fis.entries()[0].id;
    const Eigen::Vector3d top = fis.entries()[0].views[0].position;
    w.blacklist.add(top, 0.05);
    st = fis.syncEntries(w.frontier, w.blacklist);
    EXPECT_EQ(st.removed, 1u);
    for (const auto &e : fis.entries())
        if (e.id == id)
            for (const auto &v : e.views)
                EXPECT_FALSE(w.blacklist.contains(v.position));
    // Blacklisting another viewpoint of a kept entry (a refinement's goal that failed) keeps the
    // entry and its pair costs, without that viewpoint.
    fis.updateCosts(cost);
    std::size_t k = 0;
    while (k < fis.entries().size() && fis.entries()[k].views.size() < 2)
        ++k;
    ASSERT_LT(k, fis.entries().size());
    const int keptId = fis.entries()[k].id;
    const std::size_t before = fis.entries()[k].views.size();
    const Eigen::Vector3d second = fis.entries()[k].views[1].position;
    w.blacklist.add(second, 0.01);
    st = fis.syncEntries(w.frontier, w.blacklist);
    EXPECT_EQ(st.removed, 0u);
    EXPECT_EQ(st.added, 0u);
    EXPECT_EQ(fis.updateCosts(cost), 0u);
    for (const auto &e : fis.entries())
        if (e.id == keptId)
        {
            EXPECT_EQ(e.views.size(), before - 1);
            for (const auto &v : e.views)
                EXPECT_FALSE(w.blacklist.contains(v.position));
        }
    // FUEL's covered check: a cluster that lost its cells.
    const auto &e0 = fis.entries().back();
    EXPECT_FALSE(fis.anyCovered(w.frontier, e0.box, 0.2));
    const GridGeometry &g = w.map.geometry();
    for (std::size_t i = 0; i < g.size(); ++i)
        if (w.map.state(i) == Voxel::Unknown)
            w.map.set(g.cellOfIndex(i), Voxel::Free);
    w.commit();
    EXPECT_TRUE(fis.anyCovered(w.frontier, w.changes.box, 0.2));
}

TEST(FuelPlanner, TourVisitsPillarsAlongTheCorridorInOrder)
{
    World w(kCorridor);
    for (double x : {3.0, 6.0, 9.0, 12.0})
        w.pillar(x, 1.5, 0.6);
    w.commit();
    ASSERT_EQ(w.frontier.clusters().size(), 4u);
    FuelPlanner planner(w.si);
    planner.resetExploration();
    VehicleState s;
    s.position = {0.6, 1.5, 1.0};
    PlanningContext ctx = w.context(s);
    const PlanResult r = planner.plan(ctx);
    ASSERT_EQ(r.status, PlanResult::Status::Goal);
    // Stages as the brief names them.
    for (const char *k : {"viewpoints", "cost_matrix", "tsp", "refine"})
        EXPECT_TRUE(w.timer.stages().count(k)) << k;
    // Tour: the pillars from the nearest to the farthest.
    const std::vector<int> want{fixtures::clusterAtX(w.frontier, 3.0), fixtures::clusterAtX(w.frontier, 6.0),
                                fixtures::clusterAtX(w.frontier, 9.0), fixtures::clusterAtX(w.frontier, 12.0)};
    EXPECT_EQ(planner.lastTour(), want);
    EXPECT_EQ(r.target, want[0]);
    // The goal is a viewpoint of the first pillar, not behind it.
    const FrontierCluster *c = w.frontier.find(want[0]);
    bool isView = false;
    for (const auto &v : c->viewpoints)
        isView = isView || ((v.position - r.goal).norm() < 1e-9 && std::abs(v.yaw - r.yaw) < 1e-9);
    EXPECT_TRUE(isView);
    ASSERT_GE(r.path.size(), 2u);
    // Keep while nothing triggers; replan when the trajectory is about to end.
    EXPECT_EQ(w.planAgain(planner, s, 0.5, 3.0), PlanResult::Status::Keep);
    EXPECT_EQ(w.planAgain(planner, s, 0.5, 0.2), PlanResult::Status::Goal);
    // From the far end the order reverses.
    VehicleState s3;
    s3.position = {13.5, 1.5, 1.0};
    s3.time = 10;
    PlanningContext ctx3 = w.context(s3);
    ASSERT_EQ(planner.plan(ctx3).status, PlanResult::Status::Goal);
    EXPECT_EQ(planner.lastTour(), std::vector<int>(want.rbegin(), want.rend()));
}

TEST(FuelPlanner, NoTargetWithoutFrontier)
{
    World w(kCorridor);
    w.commit();
    FuelPlanner planner(w.si);
    planner.resetExploration();
    VehicleState s;
    s.position = {1, 1.5, 1};
    PlanningContext ctx = w.context(s);
    EXPECT_EQ(planner.plan(ctx).status, PlanResult::Status::NoTarget);
}

TEST(FaepPlanner, EdgeAndSmallAreaTermsPreferTheNearSidePocket)
{
    // Two pillars equally far from the vehicle: one against the box side (y = 0), one in the middle.
    World w(Box3{{0, 0, 0}, {14, 8, 2}});
    w.pillar(4.0, 0.3, 0.6);
    w.pillar(4.0, 4.0, 0.6);
    w.commit();
    FaepPlanner faep(w.si);
    faep.setStartSpin(false);
    faep.resetExploration();
    FuelPlanner fuel(w.si);
    fuel.resetExploration();
    VehicleState s;
    s.position = {2.2, 2.0, 1.0};
    PlanningContext ctx = w.context(s);
    const PlanResult rf = faep.plan(ctx);
    ASSERT_EQ(rf.status, PlanResult::Status::Goal);
    const FrontierCluster *side = w.frontier.find(rf.target);
    ASSERT_NE(side, nullptr);
    EXPECT_LT(side->mean.y(), 1.5);
    // FUEL ignores the box side: its first cluster need not be the side one, but it is a goal.
    EXPECT_EQ(fuel.plan(ctx).status, PlanResult::Status::Goal);
}

TEST(FaepPlanner, StartsWithAFullTurnOnTheSpot)
{
    World w(kCorridor);
    w.pillar(6.0, 1.5, 0.6);
    w.commit();
    FaepPlanner faep(w.si);
    faep.resetExploration();
    VehicleState s;
    s.position = {1, 1.5, 1};
    double yaw = 0;
    for (int k = 0; k < 3; ++k)
    {
        s.yaw = yaw;
        PlanningContext ctx = w.context(s);
        const PlanResult r = faep.plan(ctx);
        ASSERT_EQ(r.status, PlanResult::Status::Goal);
        EXPECT_LT((r.goal - s.position).norm(), 1e-9);
        EXPECT_NEAR(std::abs(wrapYaw(r.yaw - yaw)), 2 * M_PI / 3, 1e-9);
        yaw = r.yaw;
    }
    s.yaw = yaw;
    PlanningContext ctx = w.context(s);
    const PlanResult r = faep.plan(ctx);
    ASSERT_EQ(r.status, PlanResult::Status::Goal);
    EXPECT_GT((r.goal - s.position).norm(), 0.5);
}
