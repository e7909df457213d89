/* No state out of bounds reaches OMPL: SO2StateSpace accepts yaws in [-pi, pi) (pi itself is out)
   and its distance() asserts that. Every planner's goals carry such a yaw as they are made, the
   flown states become OMPL states in range, and a start yaw given outside the range is wrapped. */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/util/Angle.h"

#include <gtest/gtest.h>

#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/util/Console.h>

#include <cmath>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    /** A 3 x 3 maze, started facing 7 rad (= 0.717 rad once wrapped). */
    Problem smallMaze()
    {
        Problem p;
        p.name = "state_bounds_maze";
        p.scene.generator = "maze";
        p.scene.seed = 2;
        p.scene.params = {{"cells_x", 3}, {"cells_y", 3}};
        p.map_bounds = {{-4.5, -4.5, -1}, {4.5, 4.5, 4}};
        p.task_box = {{-3.3, -3.3, 0}, {3.3, 3.3, 3}};
        p.start = {0.0, 0.0, 1.0};
        p.start_yaw = 7.0;
        p.time_limit = 90.0;
        return p;
    }

    /** Drives yaw through OMPL's own check: a raw SO2 state (not via setState, which wraps). */
    void expectInBounds(const ob::SO2StateSpace &so2, double yaw, const std::string &what)
    {
        ob::State *a = so2.allocState(), *b = so2.allocState();
        a->as<ob::SO2StateSpace::StateType>()->value = yaw;
        b->as<ob::SO2StateSpace::StateType>()->value = 0.0;
        EXPECT_TRUE(so2.satisfiesBounds(a)) << what << ": yaw " << yaw;
        if (so2.satisfiesBounds(a))
            EXPECT_LE(so2.distance(a, b), M_PI + 1e-12) << what;  // asserts in OMPL when out of bounds
        so2.freeState(a);
        so2.freeState(b);
    }
}  // namespace

class StateBounds : public ::testing::TestWithParam<std::string>
{
};

TEST_P(StateBounds, GoalsAndFlownStatesSatisfyTheSo2Bounds)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    SimOptions o;
    o.deterministic = true;
    o.seed = 1;
    ExplorationSetup setup(smallMaze(), o);
    setup.setPlannerByName(GetParam());
    setup.setup();
    const ob::State *start = setup.getProblemDefinition()->getStartState(0);
    EXPECT_NEAR(stateYaw(start), 7.0 - 2.0 * M_PI, 1e-12);
    setup.solve(600.0);  // wall-clock guard only; the 90 s simulated limit ends the run
    const ExplorationResult &r = setup.explorationPlanner()->lastResult();
    ASSERT_FALSE(r.trajectory.empty());
    EXPECT_GT(r.goals.size(), 0u);
    ob::SO2StateSpace so2;
    for (const GoalRecord &g : r.goals)
        expectInBounds(so2, g.yaw, "goal at t = " + std::to_string(g.t));
    // Flown states reach OMPL through setState (the solution path, PlannerData).
    const ob::StateSpacePtr &space = setup.getStateSpace();
    ob::State *a = space->allocState(), *b = space->allocState();
    setState(b, r.trajectory.front().p, r.trajectory.front().yaw);
    for (const FlownSample &s : r.trajectory)
    {
        setState(a, s.p, s.yaw);
        ASSERT_TRUE(space->satisfiesBounds(a)) << "flown at t = " << s.t << ": yaw " << s.yaw;
        EXPECT_GE(space->distance(a, b), 0.0);
    }
    space->freeState(a);
    space->freeState(b);
    // The solution path went through PathGeometric::length(), i.e. the compound distance.
    EXPECT_TRUE(setup.haveSolutionPath());
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, StateBounds, ::testing::ValuesIn(PlannerRegistry::builtin().names()),
                         [](const auto &info) { return info.param; });

TEST(StateBounds, WrapYawMatchesTheSo2Range)
{
    ob::SO2StateSpace so2;
    ob::State *a = so2.allocState();
    for (double y : {M_PI, -M_PI, 3.0 * M_PI, -3.0 * M_PI, 7.0, -7.0, 0.0, 1e-300, 100.0})
    {
        a->as<ob::SO2StateSpace::StateType>()->value = wrapYaw(y);
        EXPECT_TRUE(so2.satisfiesBounds(a)) << y;
        EXPECT_NEAR(std::cos(wrapYaw(y)), std::cos(y), 1e-12);
        EXPECT_NEAR(std::sin(wrapYaw(y)), std::sin(y), 1e-12);
    }
    EXPECT_EQ(wrapYaw(M_PI), -M_PI);  // pi is out of SO2StateSpace's bounds
    a->as<ob::SO2StateSpace::StateType>()->value = M_PI;
    EXPECT_FALSE(so2.satisfiesBounds(a));
    so2.freeState(a);
}

TEST(StateBounds, SetStateWrapsYawAndRefusesNonFinite)
{
    ob::StateSpacePtr space = makeExplorationStateSpace({{-1, -1, -1}, {1, 1, 1}});
    ob::State *s = space->allocState();
    setState(s, {0, 0, 0}, 3.0 * M_PI + 0.25);
    EXPECT_NEAR(stateYaw(s), -M_PI + 0.25, 1e-12);
    EXPECT_TRUE(space->satisfiesBounds(s));
    setState(s, {0, 0, 0}, M_PI);
    EXPECT_TRUE(space->satisfiesBounds(s));
    EXPECT_THROW(setState(s, {0, 0, 0}, std::nan("")), ompl::Exception);
    space->freeState(s);
}
