/* Unit tests of planners/FalconCost: FALCON's path-time cost against hand-computed values. */
#include "ompl_scope/planners/falcon/FalconCost.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_scope;

namespace
{
    const FalconCostLimits kLim{2.0, 3.0, 1.57, 1.57, 1.0};
    const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();
}  // namespace

TEST(FalconCost, AccelerationPenaltyByHand)
{
    // (v - u)^2 / (2 v a) with v = 2, a = 3: from rest 4 / 12.
    EXPECT_NEAR(falconAccelerationPenalty(0.0, 2.0, 3.0), 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(falconAccelerationPenalty(1.0, 2.0, 3.0), 1.0 / 12.0, 1e-12);
    EXPECT_NEAR(falconAccelerationPenalty(2.0, 2.0, 3.0), 0.0, 1e-12);
    // Reversing at 1 m/s: 1/12 plus braking and re-accelerating 2 * 1 / 3.
    EXPECT_NEAR(falconAccelerationPenalty(-1.0, 2.0, 3.0), 1.0 / 12.0 + 2.0 / 3.0, 1e-12);
}

TEST(FalconCost, TrapezoidalYawTimeByHand)
{
    // yd = ydd = 1.57: the peak rate is reached for turns of at least yd^2 / ydd = 1.57 rad.
    EXPECT_NEAR(falconYawTime(M_PI, 1.57, 1.57), M_PI / 1.57 + 1.0, 1e-12);
    EXPECT_NEAR(falconYawTime(0.5, 1.57, 1.57), 2.0 * std::sqrt(0.5 / 1.57), 1e-12);
    // Wrapped: a turn of 2 pi - 0.5 is a turn of 0.5 the other way.
    EXPECT_NEAR(falconYawTime(2 * M_PI - 0.5, 1.57, 1.57), 2.0 * std::sqrt(0.5 / 1.57), 1e-12);
    EXPECT_NEAR(falconYawTime(0.0, 1.57, 1.57), 0.0, 1e-12);
}

TEST(FalconCost, StraightPathFromRestAndAtCruise)
{
    const Waypoints p{{0, 0, 1}, {4, 0, 1}};
    // 4 m at 2 m/s plus the start from rest 1/3 s.
    EXPECT_NEAR(falconPathTime(p, kZero, 0.0, 0.0, kLim), 2.0 + 1.0 / 3.0, 1e-12);
    // Already at cruise speed along the path: no penalty.
    EXPECT_NEAR(falconPathTime(p, Eigen::Vector3d(2, 0, 0), 0.0, 0.0, kLim), 2.0, 1e-12);
    // Flying the other way at 2 m/s: reversal 2 * 2 / 3 plus the full (2 - 2)^2 term (0).
    EXPECT_NEAR(falconPathTime(p, Eigen::Vector3d(-2, 0, 0), 0.0, 0.0, kLim), 2.0 + 4.0 / 3.0, 1e-12);
}

TEST(FalconCost, CornersAndClimbs)
{
    // A right-angle corner: from rest 1/3, at the corner u = v cos 90 = 0: another 1/3.
    const Waypoints l{{0, 0, 1}, {2, 0, 1}, {2, 2, 1}};
    EXPECT_NEAR(falconPathTime(l, kZero, 0.0, 0.0, kLim), 2.0 + 2.0 / 3.0, 1e-12);
    // A U-turn: at the corner u = -2: (2 - 2)^2 / 12 + 2 * 2 / 3.
    const Waypoints u{{0, 0, 1}, {2, 0, 1}, {0, 0, 1}};
    EXPECT_NEAR(falconPathTime(u, kZero, 0.0, 0.0, kLim), 2.0 + 1.0 / 3.0 + 4.0 / 3.0, 1e-12);
    // A 45 degree bend: u = 2 cos 45 = sqrt 2: (2 - sqrt 2)^2 / 12.
    const Waypoints b{{0, 0, 1}, {2, 0, 1}, {3, 1, 1}};
    const double expect = (2.0 + std::sqrt(2.0)) / 2.0 + 1.0 / 3.0 + std::pow(2.0 - std::sqrt(2.0), 2) / 12.0;
    EXPECT_NEAR(falconPathTime(b, kZero, 0.0, 0.0, kLim), expect, 1e-12);
    // A climb of 2 m adds 2 m / (1 m/s) to 2 m / (2 m/s) and the start 1/3.
    const Waypoints z{{0, 0, 0}, {0, 0, 2}};
    EXPECT_NEAR(falconPathTime(z, kZero, 0.0, 0.0, kLim), 1.0 + 2.0 + 1.0 / 3.0, 1e-12);
}

TEST(FalconCost, YawDominatesShortMoves)
{
    // 0.2 m at cruise takes 0.1 s; turning by pi takes pi / 1.57 + 1.
    const Waypoints p{{0, 0, 1}, {0.2, 0, 1}};
    EXPECT_NEAR(falconPathTime(p, Eigen::Vector3d(2, 0, 0), 0.0, M_PI, kLim), M_PI / 1.57 + 1.0, 1e-12);
    // A single point costs the yaw time only.
    EXPECT_NEAR(falconPathTime(Waypoints{{0, 0, 1}}, kZero, 0.0, 0.5, kLim), 2.0 * std::sqrt(0.5 / 1.57), 1e-12);
}
