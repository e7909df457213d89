// SCOPE's proximal planner through plan() on a hand-made map: a walled corridor with an unknown
// pillar on each side of the vehicle. The choice must minimise C_pos for the vehicle's velocity
// (t_init charges a reversal), and blacklisted viewpoints are never targeted.
#include "ompl_scope/planners/ScopePlanner.h"
#include "tests/util/HandMadeWorld.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    // Corridor x in [0, 20], y in [0, 3], z in [0, 2], walled, known free but for unknown pillars.
    using World = fixtures::HandMadeWorld;

    const Box3 kCorridor{{0, 0, 0}, {20, 3, 2}};

    VehicleState at(double x, double vx)
    {
        VehicleState s;
        s.position = Eigen::Vector3d(x, 1.5, 1.0);
        s.velocity = Eigen::Vector3d(vx, 0, 0);
        return s;
    }

    // Unknown pillars 4.5 m behind and 1.5 m ahead of the vehicle at x = 13.5.
    void twoPillars(World &w)
    {
        w.pillar(9.0, 1.5, 0.6);
        w.pillar(15.0, 1.5, 0.6);
        w.commit();
    }

    PlanResult planOnce(World &w, const VehicleState &s, double lookahead = 0.5, int sequence = 0,
                        bool lastLegSearch = false)
    {
        ScopePlanner p(w.si);
        p.setLookahead(lookahead);
        p.setSequenceLength(sequence);
        p.setLastLegSearch(lastLegSearch);
        return p.plan(w.context(s));
    }
}  // namespace

TEST(ScopeProximal, ChoiceMinimisesPositionCostForTheVehiclesVelocity)
{
    // The candidates and their routes depend on the vehicle's position only, C_pos also on its
    // velocity: so the goal chosen at velocity v must cost, at v, no more than the goal chosen at
    // rest (and the other way round). With lookahead 0 the proximal cost is C_pos of the flight
    // hint. Pillars 4.5 m behind and 1.5 m ahead of the vehicle (x = 13.5); flying +x at v_max the
    // choice flips from the nearer viewpoint behind to one ahead (turning back costs 2 v / a).
    World w(kCorridor, true);
    twoPillars(w);
    ASSERT_EQ(w.frontier.clusters().size(), 2u);
    const VehicleLimits &lim = w.problem.vehicle;
    const double x0 = 13.5;
    auto cost = [&](const PlanResult &r, double vx) {
        std::vector<Eigen::Vector3d> route{at(x0, 0.0).position};
        route.insert(route.end(), r.path.begin(), r.path.end());
        route.push_back(r.goal);
        return scopePositionCost(route, Eigen::Vector3d(vx, 0, 0), lim.v_max, lim.a_max, lim.v_max);
    };
    const PlanResult rest = planOnce(w, at(x0, 0.0), 0.0);
    const PlanResult fwd = planOnce(w, at(x0, lim.v_max), 0.0);
    const PlanResult bwd = planOnce(w, at(x0, -lim.v_max), 0.0);
    for (const PlanResult *r : {&rest, &fwd, &bwd})
    {
        ASSERT_EQ(r->status, PlanResult::Status::Goal);
        EXPECT_FALSE(w.blacklist.contains(r->goal));
        EXPECT_GE((r->goal - at(x0, 0.0).position).norm(), 0.75);  // min_goal_distance
        // The hint runs along skeleton edges (collision-checked); its ends are left to the
        // trajectory stage, which validates and shortcuts the whole path.
        for (std::size_t i = 1; i < r->path.size(); ++i)
            EXPECT_TRUE(w.checker->segmentFreeInGrid(r->path[i - 1], r->path[i])) << "leg " << i;
    }
    EXPECT_LE(cost(rest, 0.0), cost(fwd, 0.0) + 1e-9);
    EXPECT_LE(cost(fwd, lim.v_max), cost(rest, lim.v_max) + 1e-9);
    EXPECT_LE(cost(bwd, -lim.v_max), cost(fwd, -lim.v_max) + 1e-9);
    EXPECT_LE(cost(fwd, lim.v_max), cost(bwd, lim.v_max) + 1e-9);
    // Not vacuous: the velocity changes the choice.
    EXPECT_LT(rest.goal.x(), x0);
    EXPECT_GT(fwd.goal.x(), x0);
    EXPECT_LT(bwd.goal.x(), x0);
}

TEST(ScopeProximal, SequenceChoiceMinimisesPositionCostPlusTheOpenPathOn)
{
    // The same corridor. At rest the proximal planner (lookahead 0) takes the viewpoint behind,
    // flying +x the one ahead: those two calls give both candidates' routes. With a sequence over
    // every candidate, the choice must minimise C_pos + lookahead x the open path on through the
    // other (scopeOpenPathTime, arriving along the route's last leg) at each velocity.
    World w(kCorridor, true);
    twoPillars(w);
    const VehicleLimits &lim = w.problem.vehicle;
    const double x0 = 13.5, la = 1.0;
    const PlanResult behind = planOnce(w, at(x0, 0.0), 0.0);
    const PlanResult ahead = planOnce(w, at(x0, lim.v_max), 0.0);
    ASSERT_LT(behind.goal.x(), x0);
    ASSERT_GT(ahead.goal.x(), x0);
    const std::vector<Eigen::Vector3d> goals{behind.goal, ahead.goal};
    auto score = [&](const PlanResult &r, std::size_t k, double vx) {
        std::vector<Eigen::Vector3d> route{at(x0, 0.0).position};
        route.insert(route.end(), r.path.begin(), r.path.end());
        route.push_back(r.goal);
        const Eigen::Vector3d arrive = (route.back() - route[route.size() - 2]).normalized();
        return scopePositionCost(route, Eigen::Vector3d(vx, 0, 0), lim.v_max, lim.a_max, lim.v_max) +
               la * scopeOpenPathTime(goals, k, arrive, lim.v_max, lim.a_max);
    };
    for (double vx : {0.0, lim.v_max, -lim.v_max})
    {
        const PlanResult r = planOnce(w, at(x0, vx), la, 7);
        ASSERT_EQ(r.status, PlanResult::Status::Goal);
        const bool tookBehind = (r.goal - behind.goal).norm() < 1e-9;
        ASSERT_TRUE(tookBehind || (r.goal - ahead.goal).norm() < 1e-9) << "vx " << vx;
        const double mine = score(tookBehind ? behind : ahead, tookBehind ? 0 : 1, vx);
        const double other = score(tookBehind ? ahead : behind, tookBehind ? 1 : 0, vx);
        EXPECT_LE(mine, other + 1e-9) << "vx " << vx;
    }
}

TEST(ScopeProximal, SequenceTakesTheNearerEndOfTheLineFirst)
{
    // Pillars at x = 8.5, 10.5 and 15, the vehicle at rest at x = 11.8 between their viewpoints
    // (x = 10.2 behind, 13.0 and 17.5 ahead). The nearest (C_pos, and the nearest-other lookahead)
    // is 13.0 ahead; but from there the flight passes the vehicle again on the way to 10.2. Over
    // the sequence, the viewpoint behind comes first, then the two ahead, with one reversal.
    World w(kCorridor, true);
    w.pillar(8.5, 1.5, 0.6);
    w.pillar(10.5, 1.5, 0.6);
    w.pillar(15.0, 1.5, 0.6);
    w.commit();
    ASSERT_EQ(w.frontier.clusters().size(), 3u);
    const double x0 = 11.8;
    const PlanResult nearest = planOnce(w, at(x0, 0.0), 0.5, 0);
    const PlanResult sequence = planOnce(w, at(x0, 0.0), 0.5, 4);
    ASSERT_EQ(nearest.status, PlanResult::Status::Goal);
    ASSERT_EQ(sequence.status, PlanResult::Status::Goal);
    EXPECT_GT(nearest.goal.x(), x0);
    EXPECT_LT(sequence.goal.x(), x0);
    EXPECT_FALSE(w.blacklist.contains(sequence.goal));
}

TEST(ScopeProximal, LastLegSearchRoutesAroundWhatTheCandidateNodeDoesNotSeePast)
{
    // The corridor of the first test: at some velocity the straight last leg of the chosen route
    // (candidate node -> viewpoint) crosses a pillar. With last_leg_search the route goes around:
    // every leg of it, up to the viewpoint, is free on the known map.
    World w(kCorridor, true);
    twoPillars(w);
    const VehicleLimits &lim = w.problem.vehicle;
    int blockedBefore = 0;
    for (double vx : {0.0, lim.v_max, -lim.v_max})
    {
        const PlanResult straight = planOnce(w, at(13.5, vx), 0.0);
        ASSERT_EQ(straight.status, PlanResult::Status::Goal);
        // An empty route: the vehicle sees the viewpoint.
        const Eigen::Vector3d from = straight.path.empty() ? at(13.5, vx).position : straight.path.back();
        blockedBefore += !w.checker->segmentFreeInGrid(from, straight.goal);
        const PlanResult r = planOnce(w, at(13.5, vx), 0.0, 0, true);
        ASSERT_EQ(r.status, PlanResult::Status::Goal);
        std::vector<Eigen::Vector3d> legs = r.path;
        if (legs.empty())
            legs.push_back(at(13.5, vx).position);
        legs.push_back(r.goal);
        for (std::size_t i = 1; i < legs.size(); ++i)
            EXPECT_TRUE(w.checker->segmentFreeInGrid(legs[i - 1], legs[i])) << "vx " << vx << " leg " << i;
    }
    EXPECT_GE(blockedBefore, 1) << "no blocked last leg: the test shows nothing";
}

TEST(ScopeProximal, BlacklistedViewpointsAreNotTargeted)
{
    // The same map and vehicle at rest, the viewpoint chosen behind blacklisted: the planner
    // must target another one.
    World w(kCorridor, true);
    twoPillars(w);
    const PlanResult first = planOnce(w, at(13.5, 0.0));
    ASSERT_EQ(first.status, PlanResult::Status::Goal);
    w.blacklist.add(first.goal, 1.0);
    const PlanResult r = planOnce(w, at(13.5, 0.0));
    ASSERT_EQ(r.status, PlanResult::Status::Goal);
    EXPECT_FALSE(w.blacklist.contains(r.goal));
    EXPECT_GT((r.goal - first.goal).norm(), 1.0);
}
