/* Unit tests of sim/Flight.h: the flown trajectory's switch, the blocked-path test and braking. */
#include "ompl_scope/sim/Flight.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

namespace
{
    // States every dt over [0, T], each filled in by state(s) from its time s.t.
    template <typename State>
    Trajectory sampled(double T, State &&state)
    {
        Trajectory t;
        for (int i = 0; i * t.dt() <= T + 1e-9; ++i)
        {
            TrajectorySample s;
            s.t = i * t.dt();
            state(s);
            t.push_back(s);
        }
        return t;
    }

    // Straight flight along +x at 2 m/s for 2 s from the origin.
    Trajectory line()
    {
        return sampled(2.0,
                       [](TrajectorySample &s)
                       {
                           s.p = Eigen::Vector3d(2.0 * s.t, 0, 1);
                           s.v = Eigen::Vector3d(2.0, 0, 0);
                       });
    }
}  // namespace

TEST(Flight, BlockedAfterSeesAnObstacleAheadButNotBehindOrInTheEscapeZone)
{
    Flight f;
    f.cur = line();
    // A wall at x in [3.0, 3.2]: ahead of t = 0, behind at t = 1.7 (x = 3.4).
    auto valid = [](const Eigen::Vector3d &p) { return p.x() < 3.0 || p.x() > 3.2; };
    EXPECT_TRUE(f.blockedAfter(0.0, 0.3, valid));
    EXPECT_FALSE(f.blockedAfter(1.7, 0.3, valid));
    // At t = 1.45 (x = 2.9) the wall is within the 0.3 m escape zone: a path may start there.
    EXPECT_FALSE(f.blockedAfter(1.45, 0.35, [](const Eigen::Vector3d &p) { return p.x() < 3.0 || p.x() > 3.2; }));
    EXPECT_TRUE(f.blockedAfter(1.35, 0.1, valid));
    // A scheduled next trajectory is checked too (and the current one only up to the switch).
    f.next = hoverAt(Eigen::Vector3d(3.1, 0, 1), 0.0);
    f.nextStart = 1.0;
    f.hasNext = true;
    EXPECT_TRUE(f.blockedAfter(0.0, 0.3, valid));
    f.next = hoverAt(Eigen::Vector3d(5.0, 0, 1), 0.0);
    EXPECT_FALSE(f.blockedAfter(0.0, 0.3, [](const Eigen::Vector3d &p) { return p.x() < 2.5 || p.x() > 2.7; }))
        << "the current trajectory after the switch at 1 s (x = 2) is not flown";
}

TEST(Flight, BrakeFromStopsAtTheAccelerationLimit)
{
    TrajectorySample s;
    s.p = Eigen::Vector3d(1, 2, 1);
    s.v = Eigen::Vector3d(1.2, -1.6, 0);  // 2 m/s
    s.yaw = 0.4;
    const Trajectory b = brakeFrom(s, 3.0);
    // v^2 / (2 a) = 4 / 6 m along the velocity, in v / a = 2/3 s.
    EXPECT_NEAR(b.duration(), 2.0 / 3.0, b.dt() + 1e-9);
    const TrajectorySample e = b.sample(b.duration());
    EXPECT_NEAR((e.p - s.p).norm(), 4.0 / 6.0, 1e-9);
    EXPECT_NEAR((e.p - s.p).normalized().dot(s.v.normalized()), 1.0, 1e-9);
    EXPECT_NEAR(e.v.norm(), 0.0, 1e-9);
    for (const auto &x : b.samples())
    {
        EXPECT_DOUBLE_EQ(x.yaw, 0.4);
        EXPECT_LE(x.v.norm(), 2.0 + 1e-9);
    }
    for (std::size_t i = 1; i < b.samples().size(); ++i)
        EXPECT_LE((b.samples()[i].v - b.samples()[i - 1].v).norm() / b.dt(), 3.0 + 1e-6);
    // At rest: a single state where it is.
    TrajectorySample r;
    r.p = Eigen::Vector3d(0, 0, 1);
    const Trajectory z = brakeFrom(r, 3.0);
    EXPECT_EQ(z.size(), 1u);
}

TEST(Flight, ReplanBeforeEndCountsFromTheGoalPassage)
{
    Flight f;
    f.cur = line();  // ends at t = 2 s
    // Ends at its goal: remaining() is the time to the end, whatever the planner's threshold.
    EXPECT_NEAR(f.remaining(0.5), 1.5, 1e-9);
    EXPECT_NEAR(f.remainingFor(0.5, 0.5), 1.5, 1e-9);
    EXPECT_NEAR(f.untilEnd(0.5), 1.5, 1e-9);
    // Passes its goal at t = 1 s and flies on along its tail to t = 2 s.
    f.cur.setGoalTime(1.0);
    EXPECT_NEAR(f.remaining(0.5), 0.5, 1e-9);
    EXPECT_NEAR(f.untilEnd(0.5), 1.5, 1e-9);
    // A planner asked 0.5 s before the end is asked as the goal is passed ...
    EXPECT_NEAR(f.remainingFor(0.5, 0.5), 1.0, 1e-9);
    EXPECT_NEAR(f.remainingFor(1.0, 0.5), 0.5, 1e-9);
    // ... and never beyond the tail's end.
    EXPECT_NEAR(f.remainingFor(0.5, 3.0), 1.5, 1e-9);
}

namespace
{
    // A quarter circle of radius 2 m about the origin at 2 m/s (z = 1).
    Trajectory arc()
    {
        return sampled(M_PI / 2,
                       [](TrajectorySample &s)
                       {
                           s.p = Eigen::Vector3d(2.0 * std::cos(s.t), 2.0 * std::sin(s.t), 1);
                           s.v = Eigen::Vector3d(-2.0 * std::sin(s.t), 2.0 * std::cos(s.t), 0);
                       });
    }
}  // namespace

TEST(Flight, BrakeAlongStopsOnTheCurvedPathWhereTheStraightStopLeavesIt)
{
    Flight f;
    f.cur = arc();
    // The free space is a 0.1 m corridor about the arc: the straight stop runs off it.
    auto valid = [](const Eigen::Vector3d &p) { return std::abs(p.head<2>().norm() - 2.0) < 0.05; };
    const TrajectorySample s = f.peek(0.3);
    EXPECT_FALSE(trajectoryFree(brakeFrom(s, 3.0), 0.0, valid));
    const Trajectory b = brakeAlong(f, 0.3, 3.0);
    EXPECT_TRUE(trajectoryFree(b, 0.0, valid));
    // The straight stop's time and distance, measured along the arc.
    EXPECT_NEAR(b.duration(), 2.0 / 3.0, b.dt() + 1e-9);
    const TrajectorySample e = b.sample(b.duration());
    EXPECT_NEAR(2.0 * std::atan2(e.p.y(), e.p.x()) - 2.0 * 0.3, 4.0 / 6.0, 0.01);
    EXPECT_NEAR(e.v.norm(), 0.0, 1e-9);
    for (std::size_t i = 0; i < b.samples().size(); ++i)
    {
        const TrajectorySample &x = b.samples()[i];
        EXPECT_NEAR(x.p.head<2>().norm(), 2.0, 1e-3);
        EXPECT_DOUBLE_EQ(x.yaw, s.yaw);
        if (i > 0)
            EXPECT_LE(x.v.norm(), b.samples()[i - 1].v.norm() + 1e-12) << "slows down monotonically";
    }
    // Braking from rest, or with the flight at its end, stays where it is.
    EXPECT_EQ(brakeAlong(f, 5.0, 3.0).size(), 1u);
}

TEST(Flight, TrajectoryFreeIgnoresTheEscapeZoneOnly)
{
    const Trajectory t = line();  // x from 0 to 4
    EXPECT_TRUE(trajectoryFree(t, 0.3, [](const Eigen::Vector3d &p) { return p.x() > 0.2; }));
    EXPECT_FALSE(trajectoryFree(t, 0.1, [](const Eigen::Vector3d &p) { return p.x() > 0.2; }));
    EXPECT_FALSE(trajectoryFree(t, 0.3, [](const Eigen::Vector3d &p) { return p.x() < 3.99; }))
        << "the last state counts";
}
