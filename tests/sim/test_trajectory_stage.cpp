// The simulator's trajectory stage reports how it found each path (the goals.csv `hint` column):
// the planner's hint when it is free, A* when there is none or when it is blocked.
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
