/* Unit tests of planners/FrontierCost: FUEL's cost by hand, known-map path lengths. */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/planners/FrontierCost.h"

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

#include <cmath>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    const Box3 kBounds{{0, 0, 0}, {4, 4, 2}};

    struct World
    {
        ExplorationMap map{GridGeometry::fromBox(kBounds, 0.1), kBounds};
        OctomapMirror mirror{map};
        ob::SpaceInformationPtr si{std::make_shared<ob::SpaceInformation>(makeExplorationStateSpace(kBounds))};
        std::shared_ptr<MapValidityChecker> checker;
        VehicleLimits limits;
        World()
        {
            const GridGeometry &g = map.geometry();
            for (std::size_t i = 0; i < g.size(); ++i)
                map.set(g.cellOfIndex(i), Voxel::Free);
            commit();
            map.trackClearance(limits.radius);
            checker = std::make_shared<MapValidityChecker>(si, map, mirror, limits.radius);
        }
        void box(const Cell &lo, const Cell &hi, Voxel v)
        {
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int x = lo.x(); x <= hi.x(); ++x)
                        map.set(Cell(x, y, z), v);
        }
        void commit() { mirror.apply(map.commit()); }
    };

    void expectPathValid(const World &w, const Waypoints &path, const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        ASSERT_GE(path.size(), 2u);
        EXPECT_EQ(path.front(), a);
        EXPECT_LT((path.back() - b).norm(), 1e-9);
        for (std::size_t i = 1; i < path.size(); ++i)
            EXPECT_TRUE(w.checker->segmentFreeInGrid(path[i - 1], path[i])) << i;
    }
}  // namespace

TEST(FrontierCost, CostAgainstHandValues)
{
    World w;
    w.limits.v_max = 2.0;
    w.limits.yaw_rate_max = 1.5;
    FrontierCost fc(*w.checker, w.limits);
    const Eigen::Vector3d p0(1, 1, 1), p1(1, 3, 1), zero = Eigen::Vector3d::Zero();
    // Zero velocity: no direction term, L / v_max.
    EXPECT_NEAR(fc.cost(3.0, p0, zero, 0.0, p1, 0.0, 0.5), 1.5, 1e-12);
    // Velocity along +x, goal along +y: angle pi/2.
    EXPECT_NEAR(fc.cost(3.0, p0, Eigen::Vector3d(1, 0, 0), 0.0, p1, 0.0, 0.5), 1.5 + 0.5 * M_PI / 2, 1e-12);
    // Velocity pointing away: angle pi; pointing at the goal: 0.
    EXPECT_NEAR(fc.cost(3.0, p0, Eigen::Vector3d(0, -0.5, 0), 0.0, p1, 0.0, 0.5), 1.5 + 0.5 * M_PI, 1e-12);
    EXPECT_NEAR(fc.cost(3.0, p0, Eigen::Vector3d(0, 2, 0), 0.0, p1, 0.0, 0.5), 1.5, 1e-12);
    // 45 degrees, w_dir 2.
    EXPECT_NEAR(fc.cost(2.0, p0, Eigen::Vector3d(1, 1, 0), 0.0, p1, 0.0, 2.0), 1.0 + 2.0 * M_PI / 4, 1e-12);
    // The yaw term dominates: |dyaw| / yaw_rate = 3 / 1.5 = 2 > 1 / 2.
    EXPECT_NEAR(fc.cost(1.0, p0, zero, 0.0, p1, 3.0, 0.5), 2.0, 1e-12);
    // ... and the yaw difference is wrapped: 3 - (-3) = 6 -> 2 pi - 6.
    EXPECT_NEAR(fc.cost(0.1, p0, zero, 3.0, p1, -3.0, 0.5), std::max(0.05, (2 * M_PI - 6.0) / 1.5), 1e-12);
    EXPECT_NEAR(fc.cost(0.1, p0, zero, -3.0, p1, 3.0, 0.5), (2 * M_PI - 6.0) / 1.5, 1e-12);
    // Yaw term present but smaller: the motion term wins.
    EXPECT_NEAR(fc.cost(4.0, p0, zero, 0.0, p1, 1.5, 0.5), 2.0, 1e-12);
    // Lower bound uses the straight distance.
    EXPECT_NEAR(fc.lowerBound(p0, Eigen::Vector3d(1, 0, 0), 0.0, p1, 0.0, 0.5), 1.0 + 0.5 * M_PI / 2, 1e-12);
    // Goal at the start: no direction term even when moving.
    EXPECT_NEAR(fc.cost(0.0, p0, Eigen::Vector3d(1, 0, 0), 0.0, p0, 0.0, 0.5), 0.0, 1e-12);
}

TEST(FrontierCost, StraightLengthInFreeSpace)
{
    World w;
    FrontierCost fc(*w.checker, w.limits);
    const Eigen::Vector3d a(0.7, 0.8, 0.9), b(3.1, 2.7, 1.3);
    Waypoints path;
    const auto L = fc.pathLength(a, b, &path);
    ASSERT_TRUE(L.has_value());
    EXPECT_NEAR(*L, (b - a).norm(), 1e-9);
    ASSERT_EQ(path.size(), 2u);
    EXPECT_EQ(path[0], a);
    EXPECT_EQ(path[1], b);
    EXPECT_TRUE(fc.pathLength(a, b).has_value());  // path output optional
}

TEST(FrontierCost, LongerAroundAWall)
{
    World w;
    // Wall x in [2.0, 2.1], full height, leaving a gap y in [3.0, 3.8) (the map edge is at 4).
    w.box(Cell(20, 0, 0), Cell(20, 29, 19), Voxel::Occupied);
    w.commit();
    FrontierCost fc(*w.checker, w.limits);
    const Eigen::Vector3d a(1.0, 1.0, 1.0), b(3.0, 1.0, 1.0);
    ASSERT_TRUE(w.checker->isFreeInGrid(a));
    ASSERT_TRUE(w.checker->isFreeInGrid(b));
    Waypoints path;
    const auto L = fc.pathLength(a, b, &path);
    ASSERT_TRUE(L.has_value());
    expectPathValid(w, path, a, b);
    EXPECT_NEAR(*L, pathLength(path), 1e-9);
    // Hand bound: the centre must pass x = 2.05 at y >= 3.0 + 0.2.
    const Eigen::Vector3d via(2.05, 3.2, 1.0);
    const double lower = (via - a).norm() + (b - via).norm();
    EXPECT_GT(*L, lower - 1e-6);
    EXPECT_LT(*L, 1.3 * lower);
    // Some waypoint passes the gap.
    bool throughGap = false;
    for (std::size_t i = 1; i < path.size(); ++i)
        throughGap = throughGap || ((path[i - 1].x() - 2.05) * (path[i].x() - 2.05) <= 0 &&
                                    std::min(path[i - 1].y(), path[i].y()) >= 3.0);
    EXPECT_TRUE(throughGap);
}

TEST(FrontierCost, NulloptWhenTheGoalIsEnclosed)
{
    World w;
    // A closed occupied shell around a free pocket [2.5, 3.5]^2 x [0.5, 1.5].
    w.box(Cell(24, 24, 4), Cell(35, 35, 15), Voxel::Occupied);
    w.box(Cell(25, 25, 5), Cell(34, 34, 14), Voxel::Free);
    w.commit();
    FrontierCost fc(*w.checker, w.limits);
    const Eigen::Vector3d a(1.0, 1.0, 1.0), b(3.0, 3.0, 1.0);
    ASSERT_TRUE(w.checker->isFreeInGrid(b));
    EXPECT_FALSE(fc.pathLength(a, b).has_value());
    EXPECT_FALSE(fc.pathLength(b, a).has_value());
    // From inside the pocket to inside the pocket is still fine.
    const auto inside = fc.pathLength(b, Eigen::Vector3d(3.1, 2.9, 1.1));
    ASSERT_TRUE(inside.has_value());
    EXPECT_NEAR(*inside, std::sqrt(0.03), 1e-9);
    // A start whose cell centre is unreachable from it straight (start in an obstacle) fails.
    EXPECT_FALSE(fc.pathLength(Eigen::Vector3d(2.45, 3.0, 1.0), a).has_value());
}
