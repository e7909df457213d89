/* Tests of the observability sweep: what rays from reachable viewpoints can ever see. */
#include "ompl_scope/world/Observability.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

namespace
{
    Box3 box(double x0, double y0, double z0, double x1, double y1, double z1)
    {
        return Box3{Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
    }

    /** A 4 x 4 x 2 m open space (rays leave at the grid's edge) with a sealed hollow cube of 1 m
        (cells 20..29 in x and y, 5..14 in z, only its faces occupied) in one corner. */
    TruthGrid hallWithSealedCube()
    {
        TruthGrid grid(GridGeometry::fromBox(box(0, 0, 0, 4, 4, 2), 0.1));
        for (std::size_t i = 0; i < grid.data().size(); ++i)
        {
            const Cell c = grid.geometry().cellOfIndex(i);
            const bool inCube = (c.x() >= 20 && c.x() <= 29 && c.y() >= 20 && c.y() <= 29 && c.z() >= 5 && c.z() <= 14);
            const bool cubeFace =
                inCube && (c.x() == 20 || c.x() == 29 || c.y() == 20 || c.y() == 29 || c.z() == 5 || c.z() == 14);
            if (cubeFace)
                grid.setOccupied(c);
        }
        return grid;
    }
}  // namespace

TEST(Observability, SealedCubeInteriorIsNeverObservable)
{
    const TruthGrid grid = hallWithSealedCube();
    const Box3 task = grid.geometry().bounds();
    ObservabilityOptions o;
    o.clearance = 0.2;
    o.spacing = 0.3;
    o.vfov_deg = 180.0;  // every elevation: only the cube hides anything
    const ObservabilityReport r = analyseObservability(grid, task, Eigen::Vector3d(1, 1, 1), o);
    const double interior = 8 * 8 * 8 * 1e-3;  // hollow inside of the cube
    EXPECT_NEAR(r.task_box_m3, 32.0, 1e-9);
    EXPECT_NEAR(r.occupied_m3 + r.free_m3, 32.0, 1e-9);
    // Everything but the cube's inside is seen.
    EXPECT_NEAR(r.observable_m3, 32.0 - interior, 0.02);
    EXPECT_LT(r.observable_m3, 32.0 - interior + 1e-9);
    EXPECT_GT(r.viewpoints, 50u);
    // The free volume the vehicle reaches excludes the cube's inside and a 0.2 m skin.
    EXPECT_LT(r.reachable_free_m3, r.free_m3 - interior);
}

TEST(Observability, VerticalFieldOfViewAndViewpointBoxLimitWhatIsSeen)
{
    // A walled shaft 1 x 1 x 6 m, viewpoints only in its bottom 0.6 m: a camera that looks
    // nearly level sees less of the shaft than one that looks straight up, and the shaft's top
    // is seen only when viewpoints may leave the bottom box.
    TruthGrid grid(GridGeometry::fromBox(box(0, 0, 0, 1, 1, 6), 0.1));
    for (std::size_t i = 0; i < grid.data().size(); ++i)
    {
        const Cell c = grid.geometry().cellOfIndex(i);
        if ((c.array() == 0).any() || c.x() == 9 || c.y() == 9 || c.z() == 59)
            grid.setOccupied(c);
    }
    const Box3 task = box(0, 0, 0, 1, 1, 6);
    ObservabilityOptions o;
    o.clearance = 0.2;
    o.spacing = 0.2;
    o.range = 7.0;
    const Eigen::Vector3d start(0.5, 0.5, 0.3);
    const Box3 low = box(0, 0, 0, 1, 1, 0.6);
    // Viewpoints in low, counted over low: the level camera misses floor cells the wide one sees.
    o.vfov_deg = 10.0;
    const ObservabilityReport narrow = analyseObservability(grid, low, start, o);
    o.vfov_deg = 180.0;
    const ObservabilityReport wide = analyseObservability(grid, low, start, o);
    EXPECT_GT(wide.observable_m3, narrow.observable_m3);
    EXPECT_EQ(wide.viewpoints, narrow.viewpoints);
    // Over the whole shaft: viewpoints anywhere see at least as much, from more places.
    const ObservabilityReport inBox = analyseObservability(grid, task, start, o);
    o.viewpoints_in_task_box = false;
    const ObservabilityReport anywhere = analyseObservability(grid, task, start, o);
    EXPECT_EQ(inBox.viewpoints, anywhere.viewpoints);  // the task box is the whole shaft here
    EXPECT_GT(anywhere.observable_m3, 0.8 * task.volume());
}

TEST(Observability, BlockedStartSeesNothing)
{
    const TruthGrid grid = hallWithSealedCube();
    const ObservabilityReport r =
        analyseObservability(grid, grid.geometry().bounds(), Eigen::Vector3d(2.05, 2.5, 1.0));  // in a cube face
    EXPECT_EQ(r.viewpoints, 0u);
    EXPECT_EQ(r.observable_m3, 0.0);
    EXPECT_EQ(r.reachable_free_m3, 0.0);
}
