/* Unit test of mapping/Esdf fed several frames' changes in one update, as the simulator does
   between planning calls: on a real camera walk (small steps and turns, the map changing at the
   edge of what is known every frame), the distances after each batch equal, cell for cell, those
   of a field updated after every frame. */
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "tests/util/SmallCamera.h"
#include "tests/util/WalledTruth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace ompl_scope;

namespace
{
    const Box3 kBounds{{0, 0, 0}, {8, 6, 2}};
}  // namespace

TEST(EsdfBatch, SeveralFramesInOneUpdateGiveThePerFrameDistances)
{
    // Two rooms joined by doorways, a pillar in the second: rooms, corners and a doorway saddle.
    const TruthGrid truth = fixtures::walledTruth(
        kBounds, [](int x, int y) { return (x == 30 && y < 40) || (x >= 55 && x < 60 && y >= 25 && y < 30); });
    const GridGeometry &g = truth.geometry();
    ExplorationMap map(g, kBounds);
    DepthCamera cam(fixtures::smallCamera());
    Esdf perFrame(map, 1.0), batched(map, 1.0);

    // A flight at 0.13 m per frame (2 m/s at 15 Hz) through the doorway and round the pillar,
    // turning as it goes, batches of 1 to 5 frames.
    const std::vector<Eigen::Vector3d> route = {{1.0, 1.0, 1.0}, {2.5, 3.0, 1.2}, {2.5, 4.8, 1.0}, {4.5, 4.8, 0.8},
                                                {6.5, 4.5, 1.0}, {7.0, 1.2, 1.2}, {4.5, 1.5, 1.0}, {4.5, 3.5, 1.0}};
    MapUpdate pending;
    int frames = 0, batches = 0, nextBatch = 1;
    std::size_t changedCells = 0;
    double yaw = 0.0;
    for (std::size_t leg = 0; leg + 1 < route.size(); ++leg)
    {
        const Eigen::Vector3d a = route[leg], b = route[leg + 1];
        const int steps = (int)std::ceil((b - a).norm() / 0.13);
        for (int k = 0; k < steps; ++k)
        {
            const Eigen::Vector3d p = a + (b - a) * ((double)k / steps);
            yaw = std::remainder(yaw + 0.09, 2.0 * M_PI);
            const MapUpdate &u = map.integrate(cam.capture(truth, p, yaw));
            changedCells += u.changed.size();
            perFrame.update(u);
            pending.append(u);
            ++frames;
            if (--nextBatch > 0)
                continue;
            batched.update(pending);
            pending = MapUpdate();
            nextBatch = 1 + (batches++ % 5);
            int differ = 0;
            for (int z = 0; z < g.dims.z(); ++z)
                for (int y = 0; y < g.dims.y(); ++y)
                    for (int x = 0; x < g.dims.x(); ++x)
                        differ += perFrame.distance(Cell(x, y, z)) != batched.distance(Cell(x, y, z));
            ASSERT_EQ(differ, 0) << "cells that differ after frame " << frames;
        }
    }
    // The walk is what the claim is about: many frames, many batches, a map known well beyond the
    // saturation distance, with free space behind the walls seen from both rooms.
    EXPECT_GT(frames, 120);
    EXPECT_GT(batches, 40);
    EXPECT_GT(changedCells, 60000u);
    EXPECT_GT(map.coverage(), 0.5 * kBounds.volume());
}
