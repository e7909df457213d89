// SCOPE's proximal planner through plan() on a hand-made map: a walled corridor with an unknown
// pillar on each side of the vehicle. The choice must minimise C_pos for the vehicle's velocity
// (t_init charges a reversal), and blacklisted viewpoints are never targeted.
#include "ompl_scope/planners/scope/ScopePlanner.h"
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

    // Unknown pillars at x = 8.5, 10.5 and 15; best viewpoints near x = 8.8 (facing +x), 10.2,
    // 13.0 and 17.5 (facing -x).
    void threePillars(World &w)
    {
        w.pillar(8.5, 1.5, 0.6);
        w.pillar(10.5, 1.5, 0.6);
        w.pillar(15.0, 1.5, 0.6);
        w.commit();
    }

    // Unknown pillars 4.5 m either side of x = 10.5.
    void farPillars(World &w)
    {
        w.pillar(6.0, 1.5, 0.8);
        w.pillar(15.0, 1.5, 0.8);
        w.commit();
    }

    PlanResult planOnce(World &w, const VehicleState &s, double lookahead = 0.5, int sequence = 0)
    {
        ScopePlanner p(w.si);
        // The scenes are laid out around each pillar's most informative viewpoint (the paper's
        // rule), whatever the default; ViewpointToleranceTakesTheQuickestNearlyBestViewpoint tests the other.
        p.setViewpointTolerance(0.0);
        p.setLookahead(lookahead);
        p.setSequenceLength(sequence);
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
    auto cost = [&](const PlanResult &r, double vx)
    {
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
    auto score = [&](const PlanResult &r, std::size_t k, double vx)
    {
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
    threePillars(w);
    ASSERT_EQ(w.frontier.clusters().size(), 3u);
    const double x0 = 11.8;
    const PlanResult nearest = planOnce(w, at(x0, 0.0), 0.5, 0);
    const PlanResult sequence = planOnce(w, at(x0, 0.0), 0.5, 4);
    ASSERT_EQ(nearest.status, PlanResult::Status::Goal);
    ASSERT_EQ(sequence.status, PlanResult::Status::Goal);
    EXPECT_GT(nearest.goal.x(), x0);
    EXPECT_LT(sequence.goal.x(), x0);
    EXPECT_FALSE(w.blacklist.contains(sequence.goal));
    // The answer names the sequence's next viewpoint, the near one ahead (x = 13.0), so that the
    // flight passes the goal behind at speed towards it; the one-step rule names none.
    ASSERT_TRUE(sequence.next.has_value());
    EXPECT_GT(sequence.next->x(), x0);
    EXPECT_LT(sequence.next->x(), 15.0);
    EXPECT_FALSE(std::isnan(sequence.next_yaw));
    EXPECT_FALSE(nearest.next.has_value());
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

TEST(ScopeProximal, SecondaryTargetsTurnTheViewpointsYaw)
{
    // Pillars close together along the corridor, so the target node's neighbours own frontier
    // too. Without secondary targets the goal's yaw is its viewpoint's own (most gain); with them
    // the same goal is flown to with the yaw turned towards the neighbours, in at least one pose.
    World w(kCorridor, true);
    threePillars(w);
    auto viewpointYaw = [&](const Eigen::Vector3d &goal)
    {
        for (const FrontierCluster &c : w.frontier.clusters())
            for (const Viewpoint &vp : c.viewpoints)
                if ((vp.position - goal).norm() < 1e-9)
                    return vp.yaw;
        return std::nan("");
    };
    int turned = 0;
    for (double x : {6.0, 11.8, 13.5, 17.0})
    {
        ScopePlanner own(w.si), secondary(w.si);
        own.setSecondaryYaw(false);
        const PlanResult a = own.plan(w.context(at(x, 0.0)));
        const PlanResult b = secondary.plan(w.context(at(x, 0.0)));
        ASSERT_EQ(a.status, PlanResult::Status::Goal) << "x " << x;
        ASSERT_EQ(b.status, PlanResult::Status::Goal) << "x " << x;
        ASSERT_LT((a.goal - b.goal).norm(), 1e-9) << "the yaw rule must not change the goal";
        EXPECT_NEAR(a.yaw, viewpointYaw(a.goal), 1e-12) << "x " << x;
        turned += std::abs(std::remainder(a.yaw - b.yaw, 2.0 * M_PI)) > 1e-3;
    }
    EXPECT_GE(turned, 1) << "no pose where the secondary targets turn the yaw: the test shows nothing";
}

TEST(ScopeProximal, ViewpointToleranceTakesTheQuickestNearlyBestViewpoint)
{
    // Two pillars, the vehicle at rest at x = 12. A pillar's most informative viewpoint can be on
    // its far side (the paper's rule takes it). With viewpoint_tolerance 0.2 the goal is, of the
    // goal cluster's viewpoints with at least 0.8 of its most gain (and not under the vehicle),
    // the quickest to reach in a straight line from rest.
    World w(kCorridor, true);
    w.pillar(9.0, 1.5, 0.6);
    w.pillar(16.5, 1.5, 0.6);
    w.commit();
    const VehicleLimits &lim = w.problem.vehicle;
    const VehicleState s = at(12.0, 0.0);
    auto planWith = [&](double tol)
    {
        ScopePlanner p(w.si);
        p.setViewpointTolerance(tol);
        return p.plan(w.context(s));
    };
    const PlanResult most = planWith(0.0), quick = planWith(0.2);
    ASSERT_EQ(most.status, PlanResult::Status::Goal);
    ASSERT_EQ(quick.status, PlanResult::Status::Goal);
    auto time = [&](const Eigen::Vector3d &q)
    {
        const Eigen::Vector3d d = q - s.position;
        return d.norm() / lim.v_max + scopeInitTime(s.velocity, d.normalized(), lim.v_max, lim.a_max);
    };
    const FrontierCluster *home = nullptr;
    for (const FrontierCluster &c : w.frontier.clusters())
        for (const Viewpoint &vp : c.viewpoints)
            if ((vp.position - quick.goal).norm() < 1e-9)
                home = &c;
    ASSERT_NE(home, nullptr) << "the goal is no viewpoint of the map's clusters";
    int top = 0;
    for (const Viewpoint &vp : home->viewpoints)
        if ((vp.position - s.position).norm() >= 0.75)
            top = std::max(top, vp.gain);
    for (const Viewpoint &vp : home->viewpoints)
    {
        if ((vp.position - quick.goal).norm() < 1e-9)
            EXPECT_GE(vp.gain, 0.8 * top);
        else if (vp.gain >= 0.8 * top && (vp.position - s.position).norm() >= 0.75)
            EXPECT_GE(time(vp.position), time(quick.goal) - 1e-9)
                << "a quicker viewpoint at " << vp.position.transpose();
    }
    EXPECT_GT((quick.goal - most.goal).norm(), 0.5) << "the tolerance changed nothing: the test shows nothing";
    EXPECT_LT(time(quick.goal), time(most.goal));
}

TEST(ScopeProximal, CommitmentCarriesOverToTheReMadeClusterAndEndsWithIt)
{
    // Two unknown pillars; the vehicle takes one as its goal, then moves towards the other while
    // part of the goal's pillar is seen, so the frontier stage re-makes its cluster (new id). With
    // commit_radius the goal stands while the re-made cluster, sharing cells with the goal's,
    // offers a viewpoint within the radius of the goal; without it the id's end ends the
    // commitment and the other pillar, now nearer, is taken. When the goal's pillar is all seen
    // the commitment ends with it.
    auto run = [](double radius, bool clearAll)
    {
        World w(kCorridor, true);
        farPillars(w);
        ScopePlanner p(w.si);
        p.setCommitRadius(radius);
        VehicleState s = at(10.5, 0.0);
        const PlanResult r0 = p.plan(w.context(s));
        EXPECT_EQ(r0.status, PlanResult::Status::Goal);
        const double goalX = r0.goal.x() > 10.5 ? 15.0 : 6.0, otherX = 21.0 - goalX;
        const int goalCluster = fixtures::clusterAtX(w.frontier, goalX);
        EXPECT_GE(goalCluster, 0);
        // The upper third of the goal's pillar seen (or all of it).
        const GridGeometry &g = w.map.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Eigen::Vector3d c = g.center(g.cellOfIndex(i));
            if (w.map.state(i) == Voxel::Unknown && std::abs(c.x() - goalX) < 1.0 && (clearAll || c.z() > 1.4))
                w.map.set(g.cellOfIndex(i), Voxel::Free);
        }
        w.commit();
        EXPECT_EQ(w.frontier.find(goalCluster), nullptr) << "the cluster was not re-made: the test shows nothing";
        s.position.x() = otherX + 0.45 * (10.5 - otherX);  // now much nearer the other pillar
        PlanningContext ctx = w.context(s);
        ctx.remaining_s = 2.0;  // well before the goal
        PlanResult r1 = p.plan(ctx);
        return std::make_tuple(r0, r1, otherX);
    };
    {
        const auto [r0, r1, otherX] = run(1.0, false);
        EXPECT_EQ(r1.status, PlanResult::Status::Keep);
    }
    {
        const auto [r0, r1, otherX] = run(0.0, false);
        ASSERT_EQ(r1.status, PlanResult::Status::Goal);
        EXPECT_LT(std::abs(r1.goal.x() - otherX), 3.0);
    }
    {
        const auto [r0, r1, otherX] = run(1.0, true);
        ASSERT_EQ(r1.status, PlanResult::Status::Goal);
        EXPECT_LT(std::abs(r1.goal.x() - otherX), 3.0);
    }
}

TEST(ScopeProximal, TheGoalClosedInOnStaysUsableInsideMinGoalDistance)
{
    // A replan just before arrival (the commitment is over: less than replan_before_end left)
    // with the vehicle 0.4 m short of its goal, inside min_goal_distance. With approach_goal the
    // goal stands, so the vehicle reaches it and senses from it; without it the near goal is
    // skipped for another viewpoint (here one of the same ring, 0.5 m on). A vehicle past its
    // goal (flying away) does not keep it.
    auto replan = [](bool approach, double towards)
    {
        World w(kCorridor, true);
        farPillars(w);
        ScopePlanner p(w.si);
        p.setApproachGoal(approach);
        const PlanResult r0 = p.plan(w.context(at(10.5, 0.0)));
        EXPECT_EQ(r0.status, PlanResult::Status::Goal);
        const Eigen::Vector3d dir = (r0.goal - at(10.5, 0.0).position).normalized();
        VehicleState s;
        s.position = r0.goal - 0.4 * dir;
        s.velocity = towards * dir;
        PlanningContext ctx = w.context(s);
        ctx.remaining_s = 0.1;
        const PlanResult r1 = p.plan(ctx);
        return std::make_pair(r0, r1);
    };
    {
        const auto [r0, r1] = replan(true, 1.0);
        EXPECT_TRUE(r1.status == PlanResult::Status::Keep ||
                    (r1.status == PlanResult::Status::Goal && (r1.goal - r0.goal).norm() < 0.3));
    }
    for (const auto &[approach, towards] : {std::make_pair(false, 1.0), std::make_pair(true, -1.0)})
    {
        const auto [r0, r1] = replan(approach, towards);
        ASSERT_EQ(r1.status, PlanResult::Status::Goal) << "approach " << approach << ", towards " << towards;
        EXPECT_GT((r1.goal - r0.goal).norm(), 0.3);
    }
}
