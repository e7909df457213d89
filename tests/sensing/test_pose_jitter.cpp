/* Pose jitter is a pose error: the camera senses from the true pose, the frame reports the jittered
   one with every hit shifted by the same offset (so the map is wrong by the jitter, not exact). */
#include "ompl_scope/sensing/DepthCamera.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

TEST(PoseJitter, FrameIsTheTrueFrameShiftedByThePoseError)
{
    // 6 x 4 x 3 m at 0.1 m with a wall in the cells of x in [3.0, 3.1).
    TruthGrid t(GridGeometry::fromBox(Box3{{0, 0, 0}, {6, 4, 3}}, 0.1));
    for (int z = 0; z < 30; ++z)
        for (int y = 0; y < 40; ++y)
            t.setOccupied(Cell(30, y, z));
    SensorConfig clean;
    clean.hfov_deg = 60;
    clean.vfov_deg = 40;
    clean.width = 11;
    clean.height = 7;
    SensorConfig jittered = clean;
    jittered.pose_jitter = 0.05;
    const Eigen::Vector3d p(1.05, 2.05, 1.55);
    const DepthFrame a = DepthCamera(clean, 3).capture(t, p, 0.0);
    const DepthFrame b = DepthCamera(jittered, 3).capture(t, p, 0.0);
    const Eigen::Vector3d err = b.origin - p;
    ASSERT_GT(err.norm(), 1e-4);
    ASSERT_EQ(a.ends.size(), b.ends.size());
    int hits = 0;
    for (std::size_t i = 0; i < a.ends.size(); ++i)
    {
        ASSERT_EQ(a.hit[i], b.hit[i]);
        hits += a.hit[i];
        // Same ray from the true pose, reported at the believed pose.
        EXPECT_LT((b.ends[i].cast<double>() - a.ends[i].cast<double>() - err).norm(), 1e-5);
    }
    EXPECT_EQ(hits, (int)a.ends.size());
    // So the wall lands where the error puts it: off the true x = 3.0 by the error's x.
    const std::size_t centre = 3 * 11 + 5;
    EXPECT_NEAR(b.ends[centre].x(), 3.0 + err.x(), 1e-3);
}
