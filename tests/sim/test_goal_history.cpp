/* The livelock guard's tests on a planner's recent goals, and the blacklist's timed entries. */
#include "ompl_scope/frontier/Blacklist.h"
#include "ompl_scope/planners/GoalHistory.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

namespace
{
    using Goals = std::vector<std::pair<Eigen::Vector3d, double>>;

    // n goals alternating between a and b (a first), each set at the given coverage.
    Goals flipFlop(const Eigen::Vector3d &a, const Eigen::Vector3d &b, int n, double coverage)
    {
        Goals g;
        for (int i = 0; i < n; ++i)
            g.emplace_back(i % 2 ? b : a, coverage);
        return g;
    }
}  // namespace

TEST(GoalHistory, AlternationBetweenTwoFarSpotsIsFoundWithTheLastGoalsSpotFirst)
{
    const Eigen::Vector3d a(0, 0, 1), b(10, 0, 1);
    Goals g = flipFlop(a, b, 6, 100.0);
    g[2].first += Eigen::Vector3d(0.5, 0.4, 0);  // a re-made cluster's viewpoint, near its spot
    const auto spots = goalsAlternate(g, 101.0, 1.5, 2.0);
    ASSERT_TRUE(spots);
    EXPECT_LT((spots->first - b).norm(), 1e-9);  // the last goal is b's
    EXPECT_LT((spots->second - (a + Eigen::Vector3d(0.5, 0.4, 0) / 3.0)).norm(), 1e-9);
    EXPECT_FALSE(goalsCircleOneSpot(g, 101.0, 1.5, 2.0).has_value());  // two spots are not one
}

TEST(GoalHistory, AlternationNeedsNoProgressTwoSeparateSpotsAndFourGoals)
{
    const Eigen::Vector3d a(0, 0, 1), b(10, 0, 1);
    EXPECT_FALSE(goalsAlternate(flipFlop(a, b, 6, 100.0), 102.5, 1.5, 2.0));  // coverage grew
    EXPECT_FALSE(goalsAlternate(flipFlop(a, b, 3, 100.0), 100.0, 1.5, 2.0));  // too few goals
    EXPECT_FALSE(goalsAlternate(flipFlop(a, a + Eigen::Vector3d(2.5, 0, 0), 6, 100.0), 100.0, 1.5, 2.0));
    Goals g = flipFlop(a, b, 6, 100.0);
    g[3].first = Eigen::Vector3d(5, 5, 1);  // a third spot: the planner is going somewhere
    EXPECT_FALSE(goalsAlternate(g, 100.0, 1.5, 2.0));
}

TEST(GoalHistory, ALoiterNeedsTheVehicleNearTheSpotAllAlongTheWindow)
{
    // Six viewpoints of one cluster re-picked within 1 m of (20, 0, 1), no coverage gained.
    const Eigen::Vector3d spot(20, 0, 1);
    Goals g;
    for (int i = 0; i < 6; ++i)
        g.emplace_back(spot + Eigen::Vector3d(0.3 * (i % 3), 0.2 * (i % 2), 0), 100.0);
    const Eigen::Vector3d far(5, 0, 1), near(18.5, 0.5, 1), away(24, 0, 1);
    // A flight towards the spot: the first goal came 15 m off, the vehicle is about to arrive.
    EXPECT_FALSE(goalsLoiter(g, far, near, 100.5, 1.5, 2.0).has_value());
    // The vehicle near the spot while every goal came: a loop.
    const auto s = goalsLoiter(g, near, near, 100.5, 1.5, 2.0);
    ASSERT_TRUE(s);
    EXPECT_LT((*s - goalsCircleOneSpot(g, 100.5, 1.5, 2.0).value()).norm(), 1e-12);
    EXPECT_FALSE(goalsLoiter(g, near, away, 100.5, 1.5, 2.0).has_value());  // it has left
    EXPECT_FALSE(goalsLoiter(g, near, near, 102.5, 1.5, 2.0).has_value());  // coverage grew
}

TEST(Blacklist, TimedEntriesExpireAndLastingOnesStay)
{
    Blacklist b;
    b.add({0, 0, 0}, 1.0);
    b.add({5, 0, 0}, 1.0, 30.0);
    EXPECT_TRUE(b.contains({5.5, 0, 0}));
    b.expire(29.9);
    EXPECT_TRUE(b.contains({5.5, 0, 0}));
    b.expire(30.0);
    EXPECT_FALSE(b.contains({5.5, 0, 0}));
    EXPECT_TRUE(b.contains({0.5, 0, 0}));
    b.expire(1e12);
    EXPECT_EQ(b.size(), 1u);
}
