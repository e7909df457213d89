/* Time parameterisation: limits by finite differences, exact start/end, corner blending in an
   L corridor, reversing and misaligned initial velocities. */
#include "ompl_scope/trajectory/TimeParameterization.h"

#include <gtest/gtest.h>

#include <chrono>
#include <random>

using namespace ompl_scope;

namespace
{
    struct Box
    {
        Eigen::Vector3d lo, hi;
        double dist(const Eigen::Vector3d &p) const { return (p.cwiseMax(lo).cwiseMin(hi) - p).norm(); }
    };
    // Boxes inflated by the vehicle radius; segments sampled every 0.05 m.
    struct BoxWorld
    {
        std::vector<Box> boxes;
        double radius{0.2};
        bool point(const Eigen::Vector3d &p) const
        {
            for (const Box &b : boxes)
                if (b.dist(p) <= radius)
                    return false;
            return true;
        }
        bool segment(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
        {
            return sampledSegmentValid([this](const Eigen::Vector3d &p) { return point(p); }, a, b, 0.05);
        }
        SegmentValidFn fn() const
        {
            return [this](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return segment(a, b); };
        }
    };

    // Finite-difference checks of every sample against the limits (1% tolerance).
    void expectLimits(const Trajectory &tr, const VehicleLimits &lim)
    {
        const auto &s = tr.samples();
        const double dt = tr.dt();
        for (std::size_t k = 0; k + 1 < s.size(); ++k)
        {
            ASSERT_NEAR(s[k].t, k * dt, 1e-9);
            const Eigen::Vector3d v = (s[k + 1].p - s[k].p) / dt;
            ASSERT_LE(v.cwiseAbs().maxCoeff(), lim.v_max * 1.01) << "k=" << k;
            ASSERT_LE(std::abs(wrapYaw(s[k + 1].yaw - s[k].yaw)) / dt, lim.yaw_rate_max * 1.001) << "k=" << k;
            ASSERT_LE(s[k].v.cwiseAbs().maxCoeff(), lim.v_max * 1.001) << "k=" << k;
            ASSERT_LE(s[k].a.cwiseAbs().maxCoeff(), lim.a_max * 1.001) << "k=" << k;
            if (k > 0)
            {
                const Eigen::Vector3d a = (s[k + 1].p - 2 * s[k].p + s[k - 1].p) / (dt * dt);
                ASSERT_LE(a.cwiseAbs().maxCoeff(), lim.a_max * 1.02) << "k=" << k;
                const Eigen::Vector3d vc = (s[k + 1].p - s[k - 1].p) / (2 * dt);
                ASSERT_LE((vc - s[k].v).norm(), 0.05) << "k=" << k;  // stored v is the real one
            }
        }
    }

    void expectEnds(const Trajectory &tr, const Waypoints &w, const Eigen::Vector3d &v0, double yawGoal)
    {
        ASSERT_FALSE(tr.empty());
        EXPECT_LE((tr.samples().front().p - w.front()).norm(), 1e-12);
        EXPECT_LE((tr.samples().front().v - v0).norm(), 1e-12);
        const TrajectorySample &e = tr.samples().back();
        EXPECT_LE((e.p - w.back()).norm(), 1e-9);
        EXPECT_LE(e.v.norm(), 1e-12);
        EXPECT_NEAR(wrapYaw(e.yaw - yawGoal), 0.0, 1e-9);
        const TrajectorySample past = tr.sample(tr.duration() + 5.0);
        EXPECT_LE((past.p - w.back()).norm(), 1e-9);
        EXPECT_LE(past.v.norm(), 1e-12);
    }
}  // namespace

TEST(TimeParameterization, RandomPolylinesAndVelocitiesRespectLimits)
{
    VehicleLimits lim;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    TimeParameterization tp([](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, lim);
    int modes[5] = {0, 0, 0, 0, 0};
    for (int trial = 0; trial < 300; ++trial)
    {
        Waypoints w{Eigen::Vector3d(U(rng), U(rng), U(rng))};
        const int n = 1 + trial % 7;
        for (int i = 0; i < n; ++i)
            w.push_back(w.back() + Eigen::Vector3d(U(rng), U(rng), 0.3 * U(rng)) * (trial % 3 == 0 ? 1.0 : 4.0));
        Eigen::Vector3d v0(U(rng), U(rng), U(rng));
        v0 *= lim.v_max * (trial % 4 == 0 ? 0.0 : 1.0);
        if (trial % 5 == 0)
            v0 = lim.v_max * Eigen::Vector3d(1, -1, 0);  // at the per-axis limit
        const double yaw0 = 3 * U(rng), yawG = 3 * U(rng);
        auto tr = tp.compute(w, v0, yaw0, yawG);
        ASSERT_TRUE(tr) << "trial " << trial;
        ++modes[(int)tp.stats().start];
        SCOPED_TRACE(trial);
        expectEnds(*tr, w, v0, yawG);
        expectLimits(*tr, lim);
        EXPECT_NEAR(tr->samples().front().yaw, wrapYaw(yaw0), 1e-9);
    }
    EXPECT_GT(modes[(int)TimeParamStats::Start::blend], 10);
    EXPECT_GT(modes[(int)TimeParamStats::Start::at_rest], 10);
}

TEST(TimeParameterization, LCorridorBlendsCornerWithoutStopping)
{
    // Corridor 1 m wide along x to x = 10, then along y; walls as boxes, floor/ceiling too.
    BoxWorld world;
    world.boxes = {{{-5, 0.5, -1}, {9.5, 15, 4}},  // inner block
                   {{-5, -5, -1}, {15, -0.5, 4}},  // outer wall below
                   {{10.5, -5, -1}, {15, 15, 4}},  // outer wall right
                   {{-5, -5, -2}, {15, 15, 0}},
                   {{-5, -5, 3}, {15, 15, 5}}};
    const Waypoints w{{0, 0, 1.5}, {10, 0, 1.5}, {10, 10, 1.5}};
    ASSERT_TRUE(world.segment(w[0], w[1]) && world.segment(w[1], w[2]));
    VehicleLimits lim;
    TimeParameterization tp(world.fn(), lim);
    const auto t0 = std::chrono::steady_clock::now();
    auto tr = tp.compute(w, Eigen::Vector3d::Zero(), 0.0, M_PI / 2);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(tr);
    expectEnds(*tr, w, Eigen::Vector3d::Zero(), M_PI / 2);
    expectLimits(*tr, lim);
    double best = 1e9, speedAtCorner = 0.0, minClear = 1e9;
    const auto &s = tr->samples();
    for (std::size_t k = 0; k < s.size(); ++k)
    {
        if ((s[k].p - w[1]).norm() < best)
            best = (s[k].p - w[1]).norm(), speedAtCorner = s[k].v.norm();
        for (const Box &b : world.boxes)
            minClear = std::min(minClear, b.dist(s[k].p));
        if (k > 0)
            ASSERT_TRUE(world.segment(s[k - 1].p, s[k].p)) << "sample " << k;
    }
    EXPECT_GT(speedAtCorner, 0.5);
    EXPECT_GT(minClear, world.radius);
    EXPECT_EQ(tp.stats().corner_stops, 0);
    std::printf("L corridor: T=%.2fs length=%.2fm corner speed %.2f m/s, shrunk %d, %.3f ms\n", tr->duration(),
                tr->length(), speedAtCorner, tp.stats().blends_shrunk, ms);
}

TEST(TimeParameterization, ReversingInitialVelocity)
{
    VehicleLimits lim;
    BoxWorld world;  // open space
    TimeParameterization tp(world.fn(), lim);
    const Waypoints w{{0, 0, 1}, {5, 0, 1}, {5, 4, 1}};
    const Eigen::Vector3d v0(-2.0, 0.5, 0.0);
    auto tr = tp.compute(w, v0, 0.0, 1.0);
    ASSERT_TRUE(tr);
    expectEnds(*tr, w, v0, 1.0);
    expectLimits(*tr, lim);
    EXPECT_NE(tp.stats().start, TimeParamStats::Start::aligned);
    // Braking along v0 must be validated too: a wall right behind leaves no manoeuvre.
    world.boxes = {{{-0.5, -5, -5}, {-0.3, 5, 5}}};
    TimeParameterization blocked(world.fn(), lim);
    EXPECT_FALSE(blocked.compute(w, Eigen::Vector3d(-2.0, 0, 0), 0.0, 0.0));
}

TEST(TimeParameterization, MisalignedVelocityAndShortPaths)
{
    VehicleLimits lim;
    TimeParameterization tp([](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, lim);
    for (const Waypoints &w :
         {Waypoints{{0, 0, 0}}, Waypoints{{0, 0, 0}, {0.1, 0, 0}}, Waypoints{{0, 0, 0}, {0, 3, 0}}})
        for (const Eigen::Vector3d &v0 : {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 2, 2), Eigen::Vector3d(0, 0, 0)})
        {
            auto tr = tp.compute(w, v0, 0.0, 3.0);
            ASSERT_TRUE(tr);
            expectEnds(*tr, w, v0, 3.0);
            expectLimits(*tr, lim);
            // yaw needs |3| / 1.57 s at least
            EXPECT_GE(tr->duration(), 3.0 / lim.yaw_rate_max - 1e-9);
        }
}

TEST(TimeParameterization, TypicalPathIsFlownNearFullSpeed)
{
    // A 17 m path with four corners of 30-60 degrees, entered with a sideways velocity: the
    // blends keep the vehicle fast (its speed is timed in benchmarks/micro, not here).
    VehicleLimits lim;
    BoxWorld world;
    TimeParameterization tp(world.fn(), lim);
    const Waypoints w{{0, 0, 1}, {4, 1, 1}, {6, 5, 1.5}, {10, 6, 1.5}, {12, 10, 1}};
    auto tr = tp.compute(w, Eigen::Vector3d(1, -1, 0), 0.0, 1.0);
    ASSERT_TRUE(tr);
    expectEnds(*tr, w, Eigen::Vector3d(1, -1, 0), 1.0);
    expectLimits(*tr, lim);
    EXPECT_GT(tr->length(), pathLength(w) - 1.0);  // blends cut corners, a little
    EXPECT_GT(tr->length() / tr->duration(), 1.5);
}

namespace
{
    // Index of the sample nearest to p.
    std::size_t nearestSample(const Trajectory &tr, const Eigen::Vector3d &p)
    {
        std::size_t g = 0;
        for (std::size_t k = 1; k < tr.size(); ++k)
            if ((tr.samples()[k].p - p).norm() < (tr.samples()[g].p - p).norm())
                g = k;
        return g;
    }
}  // namespace

TEST(TimeParameterization, PassThroughKeepsSpeedAtTheGoalAndStopsInTheCorridor)
{
    // The L corridor: the goal is the corner, the tail runs 2 m up the second leg.
    BoxWorld world;
    world.boxes = {{{-5, 0.5, -1}, {9.5, 15, 4}},
                   {{-5, -5, -1}, {15, -0.5, 4}},
                   {{10.5, -5, -1}, {15, 15, 4}},
                   {{-5, -5, -2}, {15, 15, 0}},
                   {{-5, -5, 3}, {15, 15, 5}}};
    const Eigen::Vector3d goal(10, 0, 1.5);
    const Waypoints toGoal{{0, 0, 1.5}, goal}, w{{0, 0, 1.5}, goal, {10, 2, 1.5}};
    VehicleLimits lim;
    TimeParameterization tp(world.fn(), lim);
    auto stop = tp.compute(toGoal, Eigen::Vector3d::Zero(), 0.0, 1.0);
    ASSERT_TRUE(stop);
    EXPECT_LE(stop->samples()[nearestSample(*stop, goal)].v.norm(), 1e-12);  // at rest at the goal

    PassThrough pass;
    pass.goal = goal;
    pass.next_yaw = M_PI / 2;
    auto tr = tp.compute(w, Eigen::Vector3d(1.0, 0, 0), 0.0, 1.0, pass);
    ASSERT_TRUE(tr);
    expectLimits(*tr, lim);
    const std::size_t g = nearestSample(*tr, goal);
    const TrajectorySample &at = tr->samples()[g];
    EXPECT_LE((at.p - goal).norm(), pass.tolerance + 1e-3);
    EXPECT_GT(at.v.norm(), 0.8);  // a 90 degree turn within 0.1 m of the corner, not a stop
    EXPECT_NEAR(tr->goalTime(), at.t, 1e-12);
    EXPECT_NEAR(tp.stats().goal_time, at.t, 1e-12);
    EXPECT_LT(tr->goalTime(), tr->duration());
    EXPECT_LT(tr->goalTime(), stop->duration());    // reaches the goal sooner than stopping there
    EXPECT_NEAR(wrapYaw(at.yaw - 1.0), 0.0, 1e-9);  // the goal's view when passing it
    // Safety: every step in the corridor, at rest at the tail's end, turned towards next_yaw.
    const auto &s = tr->samples();
    for (std::size_t k = 1; k < s.size(); ++k)
        ASSERT_TRUE(world.segment(s[k - 1].p, s[k].p)) << "sample " << k;
    EXPECT_LE((s.back().p - w.back()).norm(), 1e-9);
    EXPECT_LE(s.back().v.norm(), 1e-12);
    EXPECT_GT(s.back().yaw, 1.0 + 0.1);
    EXPECT_LE(s.back().yaw, M_PI / 2 + 1e-9);
}

TEST(TimeParameterization, PassThroughOnAStraightLineKeepsFullSpeed)
{
    VehicleLimits lim;
    TimeParameterization tp([](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, lim);
    const Eigen::Vector3d goal(3, 0, 1);
    PassThrough pass;
    pass.goal = goal;
    auto tr = tp.compute({{0, 0, 1}, goal, {5, 0, 1}}, Eigen::Vector3d(2, 0, 0), 0.0, 0.0, pass);
    ASSERT_TRUE(tr);
    expectLimits(*tr, lim);
    EXPECT_GT(tr->samples()[nearestSample(*tr, goal)].v.norm(), 0.99 * lim.v_max);
    EXPECT_NEAR(tr->goalTime(), 1.5, 0.05);
    EXPECT_LE(tr->samples().back().v.norm(), 1e-12);
    EXPECT_NEAR(tr->samples().back().yaw, 0.0, 1e-12);  // no next yaw: the goal yaw is held
}

TEST(TimeParameterization, PassThroughRefusesAGoalYawItCannotReachInTime)
{
    VehicleLimits lim;
    TimeParameterization tp([](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, lim);
    PassThrough pass;
    pass.goal = {0.5, 0, 1};
    // 0.5 m at 2 m/s: a quarter second, far too short for a half turn at 1.57 rad/s.
    EXPECT_FALSE(tp.compute({{0, 0, 1}, pass.goal, {2.5, 0, 1}}, Eigen::Vector3d(2, 0, 0), 0.0, 3.0, pass));
    EXPECT_TRUE(tp.stats().yaw_late);
    // Stopping at the goal is always possible: the trajectory hovers there while it turns.
    auto stop = tp.compute({{0, 0, 1}, pass.goal}, Eigen::Vector3d(2, 0, 0), 0.0, 3.0);
    ASSERT_TRUE(stop);
    EXPECT_NEAR(stop->samples().back().yaw, 3.0, 1e-9);
    EXPECT_FALSE(tp.stats().yaw_late);
}
