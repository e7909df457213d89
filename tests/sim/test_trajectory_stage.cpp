// The simulator's trajectory stage reports how it found each path (the goals.csv `hint` column):
// the planner's hint when it is free, A* when there is none or when it is blocked; it passes a
// goal at speed towards the planner's next target and stops in known free space.
#include "ompl_scope/sim/TrajectoryStage.h"
#include "tests/util/HandMadeWorld.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

namespace
{
    struct Corridor : fixtures::HandMadeWorld
    {
        // 10 x 3 x 2 m, walled, an unknown pillar of side 1.2 m in the middle of the way.
        Corridor() : HandMadeWorld(Box3{{0, 0, 0}, {10, 3, 2}}, true)
        {
            pillar(5.0, 1.5, 1.2);
            commit();
            si->setStateValidityChecker(checker);
            si->setMotionValidator(std::make_shared<MapMotionValidator>(si, checker));
            si->setup();
        }
        VehicleState start() const
        {
            VehicleState s;
            s.position = Eigen::Vector3d(2.0, 1.5, 1.0);
            return s;
        }
    };
}  // namespace

TEST(TrajectoryStage, ReportsWhetherThePathFollowsTheHint)
{
    Corridor w;
    TrajectoryStage stage(*w.checker, w.si, w.problem.vehicle);
    const Eigen::Vector3d goal(8.0, 1.5, 1.0);
    ASSERT_FALSE(w.checker->segmentFreeInGrid(w.start().position, goal));  // the pillar is in the way

    // No hint: A* around the pillar.
    PlanResult none = PlanResult::makeGoal(goal, 0.0);
    const auto a = stage.build(w.start(), none);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->fromHint, 0);
    EXPECT_GT(pathLength(a->waypoints), 6.0);  // longer than the straight line through the pillar

    // A free hint past the pillar's side (y = 0.45 keeps 0.25 m from the wall at y = 0.1).
    PlanResult side = none;
    side.path = {{5.0, 0.45, 1.0}};
    const auto b = stage.build(w.start(), side);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(b->fromHint, 1);

    // A hint straight through the pillar: blocked, A* instead.
    PlanResult through = none;
    through.path = {{5.0, 1.5, 1.0}};
    const auto c = stage.build(w.start(), through);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->fromHint, -1);
    for (std::size_t i = 1; i < c->waypoints.size(); ++i)
        EXPECT_TRUE(w.checker->segmentFreeInGrid(c->waypoints[i - 1], c->waypoints[i])) << "leg " << i;
}

TEST(TrajectoryStage, PassesTheGoalTowardsTheNextTargetAndStopsInKnownFreeSpace)
{
    Corridor w;
    const VehicleLimits &lim = w.problem.vehicle;
    VehicleState s = w.start();
    s.position = Eigen::Vector3d(1.0, 2.4, 1.0);
    s.velocity = Eigen::Vector3d(1.5, 0, 0);
    PlanResult pr = PlanResult::makeGoal(Eigen::Vector3d(3.5, 2.4, 1.0), 0.0);
    pr.next = Eigen::Vector3d(3.5, 0.6, 1.0);  // the next target: round the pillar's near side
    auto speedNear = [](const Trajectory &t, const Eigen::Vector3d &p)
    {
        double best = 1e9, v = 0.0;
        for (const TrajectorySample &x : t.samples())
            if ((x.p - p).norm() < best)
                best = (x.p - p).norm(), v = x.v.norm();
        return v;
    };
    auto expectSafe = [&](const StageResult &r)
    {
        const auto &x = r.trajectory.samples();
        for (std::size_t k = 1; k < x.size(); ++k)
        {
            ASSERT_TRUE(w.checker->segmentFreeInGrid(x[k - 1].p, x[k].p)) << "sample " << k;
            ASSERT_LE(x[k].v.cwiseAbs().maxCoeff(), lim.v_max * 1.001) << "sample " << k;
            ASSERT_LE(x[k].a.cwiseAbs().maxCoeff(), lim.a_max * 1.001) << "sample " << k;
        }
        EXPECT_LE(x.back().v.norm(), 1e-12);                     // it can always stop ...
        EXPECT_TRUE(w.checker->isFreeInGrid(x.back().p));        // ... in known free space
        EXPECT_LE((r.waypoints.back() - pr.goal).norm(), 1e-9);  // the waypoints end at the goal
    };
    TrajectoryStage pass(*w.checker, w.si, lim);
    const auto a = pass.build(s, pr);
    ASSERT_TRUE(a.has_value());
    expectSafe(*a);
    ASSERT_EQ(a->tail.size(), 1u);
    EXPECT_GT((a->tail.front() - pr.goal).normalized().dot(Eigen::Vector3d(0, -1, 0)), 0.99);
    EXPECT_LT(a->trajectory.goalTime(), a->trajectory.duration());
    EXPECT_GT(speedNear(a->trajectory, pr.goal), 0.5);

    // Without pass-through the same goal is reached at rest, and later.
    TrajectoryStage stop(*w.checker, w.si, lim, false);
    const auto b = stop.build(s, pr);
    ASSERT_TRUE(b.has_value());
    expectSafe(*b);
    EXPECT_TRUE(b->tail.empty());
    EXPECT_LE(speedNear(b->trajectory, pr.goal), 1e-9);
    EXPECT_LT(a->trajectory.goalTime(), b->trajectory.goalTime());

    // The unknown pillar 0.6 m ahead of the goal and no next target: no tail fits in known free
    // space, so the trajectory stops at the goal.
    pr.goal = Eigen::Vector3d(3.8, 1.5, 1.0);
    pr.next.reset();
    s.position = Eigen::Vector3d(1.5, 1.5, 1.0);
    const auto c = pass.build(s, pr);
    ASSERT_TRUE(c.has_value());
    expectSafe(*c);
    EXPECT_TRUE(c->tail.empty());
    EXPECT_LE((c->trajectory.samples().back().p - pr.goal).norm(), 1e-9);
}
