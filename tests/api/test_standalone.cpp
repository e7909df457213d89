/* The library's pieces without the simulator, through public headers only: a skeleton graph built
   from a user's octomap::OcTree (d_skel, h_skel, incremental update), the FCL validity checker on
   that OctoMap under a plain OMPL SpaceInformation (with OMPL's RRTConnect), and the TSP stage. */
#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/skeleton/DistanceSource.h"
#include "ompl_scope/skeleton/SkeletonGraph.h"
#include "ompl_scope/tsp/Solver.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <cmath>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    const Box3 kBounds{{-4.5, -2.5, -0.5}, {4.5, 2.5, 3.0}};
    const double kRes = 0.1;

    /** Two 4 x 4 m rooms (x < 0 and x > 0), 2.5 m high, joined by a 1 m wide, 2 m high door in the
        wall x = 0; closed() shuts the door. Everything inside the walls is known free. */
    bool wall(const Eigen::Vector3d &p, bool closed)
    {
        if (std::abs(p.x()) > 4.0 || std::abs(p.y()) > 2.0 || p.z() < 0.0 || p.z() > 2.5)
            return true;
        const bool door = std::abs(p.y()) < 0.5 && p.z() < 2.0 && !closed;
        return std::abs(p.x()) < 0.1 && !door;
    }

    /** What a user already has: an OcTree (known cells only; beyond the outer walls is unknown). */
    octomap::OcTree twoRooms(bool closed)
    {
        octomap::OcTree tree(kRes);
        const GridGeometry g = GridGeometry::fromBox(kBounds, kRes);
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Eigen::Vector3d p = g.center(g.cellOfIndex(i));
            const Eigen::Vector3d a = p.cwiseAbs();
            if (a.x() > 4.2 || a.y() > 2.2 || p.z() < -0.2 || p.z() > 2.7)
                continue;
            tree.updateNode(octomap::point3d(p.x(), p.y(), p.z()), wall(p, closed));
        }
        tree.updateInnerOccupancy();
        return tree;
    }

    /** The user-side conversion: each cell of the dense map reads its OcTree leaf (none = unknown). */
    const MapUpdate &fill(ExplorationMap &map, const octomap::OcTree &tree)
    {
        const GridGeometry &g = map.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Cell c = g.cellOfIndex(i);
            const Eigen::Vector3d p = g.center(c);
            const octomap::OcTreeNode *n = tree.search(p.x(), p.y(), p.z());
            map.set(c, n == nullptr ? Voxel::Unknown : tree.isNodeOccupied(n) ? Voxel::Occupied : Voxel::Free);
        }
        return map.commit();
    }

    int nearestNode(const SkeletonGraph &graph, const Eigen::Vector3d &p)
    {
        const std::vector<int> ids = graph.within(p, 3.0);
        return ids.empty() ? -1 : ids.front();
    }
}  // namespace

TEST(Standalone, SkeletonGraphFromOctreeGivesSkeletonDistancesAndHops)
{
    ExplorationMap map(GridGeometry::fromBox(kBounds, kRes), kBounds);
    Esdf esdf(map, 2.0);
    esdf.update(fill(map, twoRooms(false)));
    EsdfDistanceSource source(esdf, map.geometry());
    const double radius = 0.2;
    // Edge test: the vehicle sphere fits all along the segment (the ESDF is exact at cell centres).
    auto free = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        const int n = 1 + (int)std::ceil((b - a).norm() / (0.5 * kRes));
        for (int i = 0; i <= n; ++i)
            if (esdf.distanceAt(a + (b - a) * (double)i / n) < radius)
                return false;
        return true;
    };
    SkeletonGraph graph(source, free);
    graph.rebuild();
    ASSERT_GT(graph.numNodes(), 4u);
    ASSERT_GT(graph.numEdges(), 3u);
    const int left = nearestNode(graph, {-2, 0, 1}), right = nearestNode(graph, {2, 0, 1});
    ASSERT_GE(left, 0);
    ASSERT_GE(right, 0);
    EXPECT_LT(graph.nodes()[left].position.x(), -0.2);
    EXPECT_GT(graph.nodes()[right].position.x(), 0.2);
    for (const SkeletonNode &n : graph.nodes())
    {
        if (n.alive)
            EXPECT_GE(n.clearance, graph.config().min_clearance);
    }

    // d_skel: through the door, so at least the straight line; h_skel: at most the hops of that path.
    const GraphSearch gs = graph.search({{left, 0.0}});
    const double straight = (graph.nodes()[right].position - graph.nodes()[left].position).norm();
    ASSERT_TRUE(std::isfinite(gs.dist[right]));
    EXPECT_GE(gs.dist[right], straight - 1e-9);
    const std::vector<int> path = gs.pathTo(right);
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), left);
    EXPECT_EQ(path.back(), right);
    const std::vector<int> hops = graph.hopsFrom({left});
    EXPECT_GE(hops[right], 1);
    EXPECT_LE(hops[right], gs.hops[right]);
    EXPECT_LE(hops[right], (int)path.size() - 1);

    // Shut the door: an incremental update inside the changed region disconnects the rooms.
    esdf.update(fill(map, twoRooms(true)));
    graph.update(esdf.changedBox());
    const int l2 = nearestNode(graph, {-2, 0, 1}), r2 = nearestNode(graph, {2, 0, 1});
    ASSERT_GE(l2, 0);
    ASSERT_GE(r2, 0);
    EXPECT_FALSE(std::isfinite(graph.search({{l2, 0.0}}).dist[r2]));
    EXPECT_EQ(graph.hopsFrom({l2})[r2], -1);
    const std::vector<int> comp = graph.components();
    EXPECT_NE(comp[l2], comp[r2]);
}

TEST(Standalone, FclCheckerOnOctomapUnderUsersSpaceInformation)
{
    ExplorationMap map(GridGeometry::fromBox(kBounds, kRes), kBounds);
    const MapUpdate &upd = fill(map, twoRooms(false));
    OctomapMirror mirror(map);  // FCL collides with this OctoMap (the map's occupied cells)
    mirror.apply(upd);
    auto si = std::make_shared<ob::SpaceInformation>(makeExplorationStateSpace(kBounds));
    auto checker = std::make_shared<MapValidityChecker>(si, map, mirror, 0.2);
    si->setStateValidityChecker(checker);
    si->setMotionValidator(std::make_shared<MapMotionValidator>(si, checker));
    si->setup();

    EXPECT_TRUE(checker->isValid(Eigen::Vector3d(-2.0, 0.0, 1.0)));
    EXPECT_TRUE(checker->isValid(Eigen::Vector3d(0.0, 0.0, 1.0)));    // in the door
    EXPECT_FALSE(checker->isValid(Eigen::Vector3d(0.0, 1.0, 1.0)));   // in the wall
    EXPECT_FALSE(checker->isValid(Eigen::Vector3d(-2.0, 0.0, 2.4)));  // 0.1 m below the ceiling
    EXPECT_FALSE(checker->isValid(Eigen::Vector3d(-4.4, 0.0, 1.0)));  // unknown, beyond the wall
    EXPECT_GT(checker->fclQueries(), 0u);
    EXPECT_TRUE(checker->segmentValid({-2, 0, 1}, {2, 0, 1}));
    EXPECT_FALSE(checker->segmentValid({-2, 1.5, 1}, {2, 1.5, 1}));

    // Any OMPL planner can now plan on the OctoMap: left room to right room through the door.
    ompl::geometric::SimpleSetup ss(si);
    ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));
    ob::ScopedState<> start(si), goal(si);
    setState(start.get(), {-2, 1.5, 1}, 0.0);
    setState(goal.get(), {2, -1.5, 1}, 0.0);
    ss.setStartAndGoalStates(start, goal);
    const ob::PlannerStatus st = ss.solve(60.0);  // RRTConnect stops at its first exact solution
    ASSERT_EQ(st, ob::PlannerStatus::EXACT_SOLUTION);
    auto &path = ss.getSolutionPath();
    EXPECT_TRUE(path.check());
    bool throughDoor = false;
    path.interpolate();
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
    {
        const Eigen::Vector3d p = statePosition(path.getState(i));
        EXPECT_TRUE(checker->isValid(p));
        throughDoor |= std::abs(p.x()) < 0.1 && std::abs(p.y()) < 0.5;
    }
    EXPECT_TRUE(throughDoor);
}

TEST(Standalone, TspStageOnItsOwn)
{
    // Eight points on a circle, listed out of order: the optimal tour walks the circle.
    std::vector<std::array<double, 2>> pts;
    for (int k : {0, 4, 2, 6, 1, 5, 3, 7})
        pts.push_back({std::cos(k * M_PI / 4), std::sin(k * M_PI / 4)});
    const tsp::CostMatrix costs = tsp::CostMatrix::euclidean(pts);
    const tsp::Tour tour = tsp::solveTour(costs);
    EXPECT_TRUE(tour.optimal);
    EXPECT_NEAR(tour.cost, 8 * 2 * std::sin(M_PI / 8), 1e-9);
    EXPECT_EQ(tour.order.front(), 0);
    const tsp::Tour open = tsp::solveOpenPath(costs, 0);
    EXPECT_NEAR(open.cost, 7 * 2 * std::sin(M_PI / 8), 1e-9);
    EXPECT_NEAR(open.cost, tsp::sequenceCost(costs, open.order, false), 1e-9);
}
