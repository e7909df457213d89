/* Unit tests of sensing/DepthCamera: wall depths, range, field of view, frustum, yaw, noise. */
#include "ompl_scope/sensing/DepthCamera.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_scope;

namespace
{
    // 6 x 4 x 3 m at 0.1 m; optional wall: the cells of x in [3.0, 3.1).
    TruthGrid truth(bool wall)
    {
        TruthGrid t(GridGeometry::fromBox(Box3{{0, 0, 0}, {6, 4, 3}}, 0.1));
        if (wall)
            for (int z = 0; z < 30; ++z)
                for (int y = 0; y < 40; ++y)
                    t.setOccupied(Cell(30, y, z));
        return t;
    }

    SensorConfig smallConfig()
    {
        SensorConfig c;
        c.hfov_deg = 90;
        c.vfov_deg = 60;
        c.range = 5.0;
        c.width = 21;
        c.height = 15;
        return c;
    }

    const Eigen::Vector3d kP(1.05, 2.05, 1.55);

    Eigen::Vector3d dirOf(const DepthFrame &f, std::size_t i)
    {
        return (f.ends[i].cast<double>() - f.origin).normalized();
    }
}  // namespace

TEST(DepthCamera, WallAtKnownDistance)
{
    const TruthGrid t = truth(true);
    const SensorConfig cfg = smallConfig();
    DepthCamera cam(cfg);
    const DepthFrame f = cam.capture(t, kP, 0.0);
    ASSERT_EQ(f.ends.size(), 21u * 15u);
    ASSERT_EQ(f.hit.size(), f.ends.size());
    EXPECT_EQ(f.origin, kP);
    // Centre ray (row 7, column 10) looks straight along +x: depth 3.0 - 1.05.
    const std::size_t centre = 7 * 21 + 10;
    EXPECT_EQ(f.hit[centre], 1);
    const Eigen::Vector3d e = f.ends[centre].cast<double>();
    EXPECT_NEAR(e.x(), 3.0, 1e-3);
    EXPECT_NEAR(e.y(), kP.y(), 1e-6);
    EXPECT_NEAR(e.z(), kP.z(), 1e-6);
    EXPECT_NEAR((e - kP).norm(), 1.95, 1e-3);
    // Every ray reaches the wall within range: a hit in a wall cell at depth 1.95 / cos(angle).
    for (std::size_t i = 0; i < f.ends.size(); ++i)
    {
        const Eigen::Vector3d end = f.ends[i].cast<double>();
        ASSERT_EQ(f.hit[i], 1) << i;
        EXPECT_TRUE(t.occupiedAt(end)) << i;
        const Eigen::Vector3d d = dirOf(f, i);
        EXPECT_NEAR((end - kP).norm(), 1.95 / d.x(), 2e-3) << i;
    }
}

TEST(DepthCamera, RaysPastRangeEndAtRangeWithoutHit)
{
    const TruthGrid t = truth(true);
    SensorConfig cfg = smallConfig();
    cfg.range = 1.5;  // the wall is 1.95 m ahead
    DepthCamera cam(cfg);
    const DepthFrame f = cam.capture(t, kP, 0.0);
    for (std::size_t i = 0; i < f.ends.size(); ++i)
    {
        EXPECT_EQ(f.hit[i], 0) << i;
        EXPECT_NEAR((f.ends[i].cast<double>() - kP).norm(), 1.5, 1e-5) << i;
    }
    // Looking at the map edge (yaw pi, 1.05 m away): rays stop just inside the map, no hit.
    const DepthFrame back = cam.capture(t, kP, M_PI);
    for (std::size_t i = 0; i < back.ends.size(); ++i)
    {
        EXPECT_EQ(back.hit[i], 0);
        const Eigen::Vector3d end = back.ends[i].cast<double>();
        EXPECT_TRUE(t.geometry().bounds().contains(end)) << i;
        EXPECT_LT((end - kP).norm(), 1.5 + 1e-6);
    }
    EXPECT_NEAR(back.ends[7 * 21 + 10].x(), 0.0, 1e-4);
}

TEST(DepthCamera, FieldOfViewOfTheRayGrid)
{
    const TruthGrid t = truth(false);
    SensorConfig cfg = smallConfig();
    cfg.range = 1.0;
    DepthCamera cam(cfg);
    const DepthFrame f = cam.capture(t, Eigen::Vector3d(3.05, 2.05, 1.55), 0.0);
    const double tanH = std::tan(M_PI / 4), tanV = std::tan(M_PI / 6);
    // Pixel-centre pinhole: the outermost rays sit half a pixel inside the frustum edge, i.e.
    // at tan = (1 - 1/width) * tan(hfov/2); the frustum edge itself is hfov/2 (see inFrustum).
    const double wantH = std::atan((1.0 - 1.0 / 21) * tanH), wantV = std::atan((1.0 - 1.0 / 15) * tanV);
    const Eigen::Vector3d left = dirOf(f, 7 * 21 + 0), right = dirOf(f, 7 * 21 + 20);
    const Eigen::Vector3d down = dirOf(f, 0 * 21 + 10), up = dirOf(f, 14 * 21 + 10);
    EXPECT_NEAR(std::atan2(left.y(), left.x()), wantH, 1e-6);  // column 0 looks left (+y)
    EXPECT_NEAR(std::atan2(right.y(), right.x()), -wantH, 1e-6);
    EXPECT_NEAR(std::atan2(up.z(), up.x()), wantV, 1e-6);  // last row looks up
    EXPECT_NEAR(std::atan2(down.z(), down.x()), -wantV, 1e-6);
    // The outermost rays are within half a pixel of hfov/2 and vfov/2.
    EXPECT_NEAR(std::atan2(left.y(), left.x()), M_PI / 4, 0.5 * (M_PI / 2) / 21 + 1e-9);
    EXPECT_NEAR(std::atan2(up.z(), up.x()), M_PI / 6, 0.5 * (M_PI / 3) / 15 + 1e-9);
    // Pinhole: rays of one column share their tan(azimuth) on the image plane (x = 1).
    for (int r = 0; r < 15; ++r)
    {
        const Eigen::Vector3d d = dirOf(f, r * 21 + 3);
        EXPECT_NEAR(d.y() / d.x(), -(2.0 * 3.5 / 21 - 1.0) * tanH, 1e-6);
    }
}

TEST(DepthCamera, InFrustumAgreesWithRayDirections)
{
    const TruthGrid t = truth(false);
    SensorConfig cfg = smallConfig();
    cfg.range = 1.0;
    DepthCamera cam(cfg);
    const Eigen::Vector3d p(3.05, 2.05, 1.55);
    for (double yaw : {0.0, 0.7, -2.0})
    {
        const DepthFrame f = cam.capture(t, p, yaw);
        for (std::size_t i = 0; i < f.ends.size(); ++i)
        {
            const Eigen::Vector3d d = dirOf(f, i);
            EXPECT_TRUE(cam.inFrustum(p, yaw, p + 0.5 * d)) << i;
            EXPECT_TRUE(cam.inFrustum(p, yaw, p + 0.99 * d)) << i;
            EXPECT_FALSE(cam.inFrustum(p, yaw, p + 1.01 * d)) << i;  // beyond range
            EXPECT_FALSE(cam.inFrustum(p, yaw, p - 0.5 * d)) << i;   // behind
        }
        // Just inside / outside the horizontal and vertical edges.
        const double cy = std::cos(yaw), sy = std::sin(yaw);
        auto world = [&](double fwd, double left, double up) -> Eigen::Vector3d
        { return p + Eigen::Vector3d(cy * fwd - sy * left, sy * fwd + cy * left, up); };
        EXPECT_TRUE(cam.inFrustum(p, yaw, world(0.5, 0.5 * std::tan(M_PI / 4 - 0.01), 0)));
        EXPECT_FALSE(cam.inFrustum(p, yaw, world(0.5, 0.5 * std::tan(M_PI / 4 + 0.01), 0)));
        EXPECT_TRUE(cam.inFrustum(p, yaw, world(0.5, 0, -0.5 * std::tan(M_PI / 6 - 0.01))));
        EXPECT_FALSE(cam.inFrustum(p, yaw, world(0.5, 0, -0.5 * std::tan(M_PI / 6 + 0.01))));
    }
}

TEST(DepthCamera, YawRotatesTheFrustum)
{
    const TruthGrid t = truth(false);
    SensorConfig cfg = smallConfig();
    cfg.range = 1.0;
    DepthCamera cam(cfg);
    const Eigen::Vector3d p(3.05, 2.05, 1.55);
    const DepthFrame f0 = cam.capture(t, p, 0.0), f1 = cam.capture(t, p, M_PI / 2);
    ASSERT_EQ(f0.ends.size(), f1.ends.size());
    for (std::size_t i = 0; i < f0.ends.size(); ++i)
    {
        const Eigen::Vector3d a = dirOf(f0, i), b = dirOf(f1, i);
        EXPECT_NEAR(b.x(), -a.y(), 1e-5);
        EXPECT_NEAR(b.y(), a.x(), 1e-5);
        EXPECT_NEAR(b.z(), a.z(), 1e-5);
    }
    // A point ahead at yaw 0 is behind at yaw pi, and to the side at yaw pi/2.
    const Eigen::Vector3d q = p + Eigen::Vector3d(0.8, 0, 0);
    EXPECT_TRUE(cam.inFrustum(p, 0.0, q));
    EXPECT_FALSE(cam.inFrustum(p, M_PI, q));
    EXPECT_FALSE(cam.inFrustum(p, M_PI / 2, q));
    EXPECT_TRUE(cam.inFrustum(p, M_PI / 2, p + Eigen::Vector3d(0, 0.8, 0)));
}

TEST(DepthCamera, NoiseAndDropoutOnlyWhenSetAndDeterministicPerSeed)
{
    const TruthGrid t = truth(true);
    const SensorConfig clean = smallConfig();
    DepthCamera a(clean, 1), b(clean, 99);
    const DepthFrame fa = a.capture(t, kP, 0.1), fb = b.capture(t, kP, 0.1), fa2 = a.capture(t, kP, 0.1);
    ASSERT_EQ(fa.ends.size(), fb.ends.size());
    for (std::size_t i = 0; i < fa.ends.size(); ++i)
    {
        EXPECT_EQ(fa.ends[i], fb.ends[i]);  // the seed drives the noise only
        EXPECT_EQ(fa.ends[i], fa2.ends[i]);
    }
    auto noisy = [&](SensorConfig c, std::uint32_t seed) { return DepthCamera(c, seed).capture(t, kP, 0.1); };
    SensorConfig n = clean;
    n.noise_sigma = 0.05;
    const DepthFrame n1 = noisy(n, 5), n1b = noisy(n, 5), n2 = noisy(n, 6);
    ASSERT_EQ(n1.ends.size(), fa.ends.size());
    int differs = 0, seedDiffers = 0;
    for (std::size_t i = 0; i < n1.ends.size(); ++i)
    {
        EXPECT_EQ(n1.ends[i], n1b.ends[i]);
        differs += (n1.ends[i] - fa.ends[i]).norm() > 1e-3;
        seedDiffers += (n1.ends[i] - n2.ends[i]).norm() > 1e-3;
        // Noise moves a hit along its own ray.
        EXPECT_NEAR(dirOf(n1, i).dot(dirOf(fa, i)), 1.0, 1e-5);
    }
    EXPECT_GT(differs, (int)n1.ends.size() / 2);
    EXPECT_GT(seedDiffers, (int)n1.ends.size() / 2);
    SensorConfig d = clean;
    d.dropout = 0.5;
    const DepthFrame d1 = noisy(d, 5), d1b = noisy(d, 5), d2 = noisy(d, 6);
    EXPECT_GT(d1.ends.size(), fa.ends.size() / 4);
    EXPECT_LT(d1.ends.size(), 3 * fa.ends.size() / 4);
    ASSERT_EQ(d1.ends.size(), d1b.ends.size());
    for (std::size_t i = 0; i < d1.ends.size(); ++i)
        EXPECT_EQ(d1.ends[i], d1b.ends[i]);
    EXPECT_NE(d1.ends.size() == d2.ends.size() && std::equal(d1.ends.begin(), d1.ends.end(), d2.ends.begin()), true);
    SensorConfig j = clean;
    j.pose_jitter = 0.05;
    const DepthFrame j1 = noisy(j, 5);
    EXPECT_GT((j1.origin - kP).norm(), 1e-6);
    EXPECT_EQ(j1.origin, noisy(j, 5).origin);
}

TEST(DepthCamera, ThreadsDoNotChangeTheFrames)
{
    // Noise, dropouts and jitter draw from one generator in ray order: a camera casting on a
    // pool must give the same frames, draw for draw, as one casting alone.
    SensorConfig c = smallConfig();
    c.width = 64;
    c.height = 48;
    c.noise_sigma = 0.02;
    c.noise_sigma_per_m = 0.01;
    c.dropout = 0.1;
    c.pose_jitter = 0.02;
    const TruthGrid t = truth(true);
    DepthCamera one(c, 9), many(c, 9);
    WorkerPool pool(2);
    many.setWorkers(&pool);
    for (double yaw : {0.0, 0.7, -2.5, 3.1})
    {
        const DepthFrame a = one.capture(t, kP, yaw), b = many.capture(t, kP, yaw);
        EXPECT_EQ(a.origin, b.origin);
        ASSERT_EQ(a.ends.size(), b.ends.size()) << "yaw " << yaw;
        EXPECT_EQ(a.hit, b.hit);
        for (std::size_t i = 0; i < a.ends.size(); ++i)
            ASSERT_EQ(a.ends[i], b.ends[i]) << "yaw " << yaw << " ray " << i;
    }
}
