// SCOPE's cost terms against the paper's equations, the RSP target on a hand-made graph, and the
// planner's declared parameters.
#include "ompl_scope/planners/scope/ScopePlanner.h"

#include "ompl_scope/collision/StateSpace.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_scope;

TEST(ScopeCost, InitTimeMatchesEquation)
{
    const double vmax = 2.0, amax = 3.0;
    const Eigen::Vector3d d0(1, 0, 0);
    // At rest: (v_max)^2 / (2 v_max a_max).
    EXPECT_NEAR(scopeInitTime(Eigen::Vector3d::Zero(), d0, vmax, amax), 4.0 / 12.0, 1e-12);
    // Already at v_max along d0: nothing.
    EXPECT_NEAR(scopeInitTime(Eigen::Vector3d(2, 0, 0), d0, vmax, amax), 0.0, 1e-12);
    // 1 m/s backwards: (2 - 1)^2 / 12 + 2 * 1 / 3.
    EXPECT_NEAR(scopeInitTime(Eigen::Vector3d(-1, 0, 0), d0, vmax, amax), 1.0 / 12.0 + 2.0 / 3.0, 1e-12);
    // Sideways velocity projects to 0: like rest.
    EXPECT_NEAR(scopeInitTime(Eigen::Vector3d(0, 1.5, 0), d0, vmax, amax), 4.0 / 12.0, 1e-12);
}

TEST(ScopeCost, PositionCostMatchesEquation)
{
    const double vmax = 2.0, amax = 3.0, vz = 2.0;
    // Straight 4 m from rest: L / v + t_init.
    std::vector<Eigen::Vector3d> straight{{0, 0, 0}, {4, 0, 0}};
    EXPECT_NEAR(scopePositionCost(straight, Eigen::Vector3d::Zero(), vmax, amax, vz), 2.0 + 4.0 / 12.0, 1e-12);
    // A right-angle turn after 2 m, then 2 m and 1 m up: L = 2 + sqrt(5); t_init (rest) ;
    // turn: v_c = v_max * cos(angle); dz = 1.
    std::vector<Eigen::Vector3d> turn{{0, 0, 0}, {2, 0, 0}, {2, 2, 1}};
    const Eigen::Vector3d d1 = Eigen::Vector3d(0, 2, 1).normalized();
    const double vc = vmax * d1.x();  // 0: perpendicular
    const double tTurn = (vmax - std::abs(vc)) * (vmax - std::abs(vc)) / (2 * vmax * amax);
    const double expect = (2.0 + std::sqrt(5.0)) / vmax + 4.0 / 12.0 + tTurn + 1.0 / vz;
    EXPECT_NEAR(scopePositionCost(turn, Eigen::Vector3d::Zero(), vmax, amax, vz), expect, 1e-12);
    // A reversal costs the braking term 2 |v_c| / a_max.
    std::vector<Eigen::Vector3d> back{{0, 0, 0}, {2, 0, 0}, {0, 0, 0}};
    const double tBack = 0.0 + 2.0 * vmax / amax;  // (v_max - v_max)^2 term is 0
    EXPECT_NEAR(scopePositionCost(back, Eigen::Vector3d(2, 0, 0), vmax, amax, vz), 4.0 / vmax + tBack, 1e-12);
}

TEST(ScopeCost, NextLegIsTheCheapestOnwardViewpoint)
{
    const double vmax = 2.0, amax = 3.0;
    // A at 0, B at 2, C at 5 on the x axis, each arrived at along +x.
    const std::vector<Eigen::Vector3d> vp{{0, 0, 0}, {2, 0, 0}, {5, 0, 0}};
    const std::vector<Eigen::Vector3d> dir(3, Eigen::Vector3d(1, 0, 0));
    const std::vector<double> next = scopeNextLegTimes(vp, dir, vmax, amax);
    ASSERT_EQ(next.size(), 3u);
    EXPECT_NEAR(next[0], 1.0, 1e-12);  // on to B: 2 m straight ahead
    // B: on to C (1.5 s ahead) beats back to A (1 s plus the reversal 2 v / a).
    EXPECT_NEAR(next[1], 1.5, 1e-12);
    // C: everything is behind; B is nearer: 1.5 s + 4/3 s.
    EXPECT_NEAR(next[2], 1.5 + 4.0 / 3.0, 1e-12);
    // Alone, or with a coincident viewpoint only: no second leg.
    EXPECT_EQ(scopeNextLegTimes({{1, 1, 1}}, {Eigen::Vector3d::Zero()}, vmax, amax)[0], 0.0);
    EXPECT_EQ(scopeNextLegTimes({{1, 1, 1}, {1, 1, 1}}, std::vector<Eigen::Vector3d>(2, Eigen::Vector3d::Zero()), vmax,
                                amax)[0],
              0.0);
}

TEST(ScopeCost, OpenPathTakesTheCheapestOrderWithItsTurns)
{
    const double vmax = 2.0, amax = 2.0;  // a reversal costs 2 v / a = 2 s, a right angle v / 2a = 0.5 s
    // From 0 on the x axis through 2, 4 and -3.
    const std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {-3, 0, 0}};
    // Arrived along +x: 0 -> 2 -> 4 -> -3 (11 m, one reversal) = 7.5 s beats 0 -> -3 -> 2 -> 4
    // (10 m, two reversals) = 9 s.
    EXPECT_NEAR(scopeOpenPathTime(pts, 0, Eigen::Vector3d(1, 0, 0), vmax, amax), 7.5, 1e-12);
    // Arrived along -x: 0 -> -3 -> 2 -> 4 with one reversal = 7 s.
    EXPECT_NEAR(scopeOpenPathTime(pts, 0, Eigen::Vector3d(-1, 0, 0), vmax, amax), 7.0, 1e-12);
    // From 4 arrived along +x: everything is behind; 4 -> 2 -> 0 -> -3 (7 m, one reversal) = 5.5 s.
    EXPECT_NEAR(scopeOpenPathTime(pts, 2, Eigen::Vector3d(1, 0, 0), vmax, amax), 5.5, 1e-12);
    // A right angle: (0,0) -> (0,2) arrived along +x = 1 s + 0.5 s.
    const std::vector<Eigen::Vector3d> corner{{0, 0, 0}, {0, 2, 0}};
    EXPECT_NEAR(scopeOpenPathTime(corner, 0, Eigen::Vector3d(1, 0, 0), vmax, amax), 1.5, 1e-12);
    // One point, or a coincident one: nothing to fly.
    EXPECT_EQ(scopeOpenPathTime({{1, 1, 1}}, 0, Eigen::Vector3d(1, 0, 0), vmax, amax), 0.0);
    EXPECT_EQ(scopeOpenPathTime({{1, 1, 1}, {1, 1, 1}}, 1, Eigen::Vector3d(1, 0, 0), vmax, amax), 0.0);
}

TEST(ScopeRoute, SpanSkipsSeenNodesAndTheDetourToTheCandidateNode)
{
    // Five nodes 0..4; the vehicle sees nodes 0..2; the viewpoint is seen from node 3 (and 4).
    auto seenFromVehicle = [](std::size_t i) { return i <= 2; };
    auto seesVp = [](std::size_t i) { return i >= 3; };
    auto vpFromVehicle = [] { return false; };
    // Without trimming: nodes 2, 3, 4 (two leading nodes skipped).
    auto span = scopeRouteSpan(5, seenFromVehicle, seesVp, vpFromVehicle, false);
    EXPECT_EQ(span.first, 2u);
    EXPECT_EQ(span.second, 5u);
    // Trimmed: node 4 is a detour, the viewpoint is seen from node 3.
    span = scopeRouteSpan(5, seenFromVehicle, seesVp, vpFromVehicle, true);
    EXPECT_EQ(span.first, 2u);
    EXPECT_EQ(span.second, 4u);
    // At most three leading nodes are skipped (bounded segment tests).
    span = scopeRouteSpan(
        6, [](std::size_t) { return true; }, [](std::size_t) { return false; }, vpFromVehicle, false);
    EXPECT_EQ(span.first, 3u);
    // One node left and the viewpoint in sight: fly straight to it.
    span = scopeRouteSpan(
        2, [](std::size_t) { return true; }, [](std::size_t) { return false; }, [] { return true; }, true);
    EXPECT_EQ(span.first, span.second);
    // ... but not without trimming.
    span = scopeRouteSpan(
        2, [](std::size_t) { return true; }, [](std::size_t) { return false; }, [] { return true; }, false);
    EXPECT_EQ(span.second - span.first, 1u);
}

namespace
{
    // A grid field that is 1 everywhere (so each cell is a plateau maximum), with nodes placed by
    // the d_thr spacing: a line of nodes along x with free edges.
    struct LineField
    {
        GridGeometry g;
        LineField()
        {
            g.origin = Eigen::Vector3d::Zero();
            g.res = 0.1;
            g.dims = Eigen::Vector3i(200, 3, 3);
        }
    };
}  // namespace

TEST(ScopeRsp, TargetOnHandMadeGraph)
{
    // A 20 m line of nodes 1 m apart. Regions: A around x = 3 and B around x = 6 on one side of the
    // vehicle (x = 10), C around x = 17 on the other. Open path from the vehicle: the nearest
    // region first only if it leads on; here going to C (7 m) then A/B (14 m) is 21 m, while
    // B (4) -> A (3) -> C (14) is 21 m... so make C nearer: vehicle at x = 13.
    LineField f;
    FunctionDistanceSource src(f.g, [](const Cell &c) { return c.y() == 1 && c.z() == 1 ? 1.0 : 0.5; });
    SkeletonConfig cfg;
    cfg.downsample = 1;
    cfg.d_thr = 1.0;
    cfg.d_conn = 1.05;
    cfg.min_clearance = 0.8;
    cfg.ridge_nodes = false;
    SkeletonGraph g(
        src, [](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, cfg);
    g.rebuild();
    ASSERT_GE(g.numNodes(), 19u);
    auto nodeAt = [&](double x)
    {
        int best = -1;
        for (int i = 0; i < (int)g.nodes().size(); ++i)
            if (g.nodes()[i].alive &&
                (best < 0 || std::abs(g.nodes()[i].position.x() - x) < std::abs(g.nodes()[best].position.x() - x)))
                best = i;
        return best;
    };
    const std::vector<std::vector<int>> regs = {{nodeAt(2), nodeAt(3)}, {nodeAt(6)}, {nodeAt(17), nodeAt(18)}};
    // Vehicle at x = 13: C (4 m away) then B, A: 4 + 11 + 3 = 18; B first: 7 + 3 + 15 = 25.
    const GraphSearch gs = g.search({{nodeAt(13), 0.0}});
    auto choice = regionSequenceTarget(g, gs, regs);
    EXPECT_EQ(choice.first, 2);
    EXPECT_EQ(choice.second, nodeAt(17));  // C's node nearest to the vehicle by d_skel
    // Vehicle at x = 8: B (2) -> A (3) -> C (11) = 16 beats C first (9 + 11 + 3 = 23).
    const GraphSearch gs2 = g.search({{nodeAt(8), 0.0}});
    choice = regionSequenceTarget(g, gs2, regs);
    EXPECT_EQ(choice.first, 1);
    EXPECT_EQ(choice.second, nodeAt(6));
}

TEST(ScopePlanner, DeclaresThePapersParameters)
{
    auto space = makeExplorationStateSpace(Box3{{-1, -1, -1}, {1, 1, 1}});
    auto si = std::make_shared<ExplorationSpaceInformation>(space);
    ScopePlanner p(si);
    for (const char *name :
         {"downsample", "d_thr", "d_conn", "theta_thr", "d_init", "d_max", "d_prox", "n_thr", "t_size", "alpha", "beta",
          "iso_threshold", "k", "use_pir", "use_rsp", "use_pp", "graph", "trim_route", "lookahead"})
        EXPECT_TRUE(p.params().hasParam(name)) << name;
    EXPECT_TRUE(p.params().setParam("graph", "gvd"));
    EXPECT_EQ(p.getGraph(), "gvd");
    EXPECT_TRUE(p.params().setParam("use_pir", "0"));
    EXPECT_FALSE(p.getUsePir());
    EXPECT_TRUE(p.needsEsdf());
}
