/* Unit tests of the ESDF's shortcuts: MapValidityChecker::segmentFreeInGrid with the field gives the
   answer of the cell-by-cell test on every segment, and Esdf::distances the values of distance()
   on every column, packed columns included, on a map a camera walk made (rooms, a doorway, a
   pillar, unknown space behind the walls). */
#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "tests/util/SmallCamera.h"
#include "tests/util/WalledTruth.h"

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <random>
#include <vector>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    const Box3 kBounds{{0, 0, 0}, {8, 6, 2}};

    // Map, mirror, checker and ESDF after a walk through two rooms joined by a doorway.
    struct Walked
    {
        TruthGrid truth = fixtures::walledTruth(
            kBounds, [](int x, int y) { return (x == 30 && y < 40) || (x >= 55 && x < 60 && y >= 25 && y < 30); });
        ExplorationMap map{truth.geometry(), kBounds};
        OctomapMirror mirror{map};
        ob::SpaceInformationPtr si{std::make_shared<ob::SpaceInformation>(makeExplorationStateSpace(kBounds))};
        std::shared_ptr<MapValidityChecker> checker{std::make_shared<MapValidityChecker>(si, map, mirror, 0.2)};
        // Saturation 1 m with a short hysteresis, so that columns far from the walk get packed.
        Esdf esdf{map, 1.0, 0.5};

        // Walks the route's first legs legs (frames 0.13 m apart), the ESDF updated every frame.
        void walk(std::size_t legs)
        {
            const std::vector<Eigen::Vector3d> route = {{1.0, 1.0, 1.0}, {2.5, 3.0, 1.2}, {2.5, 4.8, 1.0},
                                                        {4.5, 4.8, 0.8}, {6.5, 4.5, 1.0}, {7.0, 1.2, 1.2}};
            DepthCamera cam(fixtures::smallCamera());
            double yaw = 0.0;
            for (std::size_t leg = 0; leg < legs && leg + 1 < route.size(); ++leg)
            {
                const Eigen::Vector3d a = route[leg], b = route[leg + 1];
                const int steps = (int)std::ceil((b - a).norm() / 0.13);
                for (int k = 0; k < steps; ++k)
                {
                    yaw = std::remainder(yaw + 0.09, 2.0 * M_PI);
                    const MapUpdate &u = map.integrate(cam.capture(truth, a + (b - a) * ((double)k / steps), yaw));
                    mirror.apply(u);
                    esdf.update(u);
                }
            }
        }
    };
}  // namespace

TEST(FieldSegments, TheFieldGivesTheCellByCellAnswerOnEverySegment)
{
    Walked w;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.0, 8.0), uy(0.0, 6.0), uz(0.0, 2.0), ul(0.0, 3.5);
    std::uniform_real_distribution<double> ua(-M_PI, M_PI), uel(-0.4, 0.4);
    int free = 0, blocked = 0, longFree = 0;
    for (std::size_t legs : {2u, 5u})
    {
        w.walk(legs);
        std::vector<Eigen::Vector3d> freeCells;
        const GridGeometry &g = w.map.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
            if (w.map.state(i) == Voxel::Free)
                freeCells.push_back(g.center(g.cellOfIndex(i)));
        ASSERT_GT(freeCells.size(), 10000u);
        std::uniform_int_distribution<std::size_t> pick(0, freeCells.size() - 1);
        std::uniform_real_distribution<double> jitter(-0.05, 0.05);
        for (int i = 0; i < 6000; ++i)
        {
            // Segments up to 3.5 m (the skeleton's edges are at most 3 m) in any direction, from
            // a known free point (two in three) or anywhere in the box: inside rooms, through
            // walls and doorways, into unknown space and across the box's faces.
            const Eigen::Vector3d a =
                i % 3 == 2 ?
                    Eigen::Vector3d(ux(rng), uy(rng), uz(rng)) :
                    Eigen::Vector3d(freeCells[pick(rng)] + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
            const double az = ua(rng), el = uel(rng), len = ul(rng);
            const Eigen::Vector3d b =
                a + len * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
            const bool plain = w.checker->segmentFreeInGrid(a, b);
            ASSERT_EQ(plain, w.checker->segmentFreeInGrid(a, b, w.esdf))
                << "segment (" << a.transpose() << ") - (" << b.transpose() << ") after " << legs << " legs";
            (plain ? free : blocked) += 1;
            longFree += plain && len > 2.0;
        }
    }
    // Both answers occur often, and long free segments (where the field skips the most) too.
    EXPECT_GT(free, 1000);
    EXPECT_GT(blocked, 1500);
    EXPECT_GT(longFree, 100) << free << " free, " << blocked << " blocked";
}

TEST(FieldSegments, ColumnReadsEqualCellReadsPackedColumnsIncluded)
{
    Walked w;
    w.walk(5);
    // The walk leaves columns packed behind it, which the column read must decode as distance() does.
    ASSERT_GT(w.esdf.columnCounts().y(), 0);
    const GridGeometry &g = w.map.geometry();
    int differ = 0, nonzero = 0;
    std::vector<double> out(64);
    for (int step : {1, 3})
        for (int z0 : {-4, 0, 1, 2})
            for (int y = -2; y < g.dims.y() + 2; ++y)
                for (int x = -2; x < g.dims.x() + 2; ++x)
                {
                    // Columns that start below the grid and run past its top, at a stride of 2.
                    const int count = (g.dims.z() + 6 - z0) / step;
                    w.esdf.distances(Cell(x, y, z0), step, count, out.data(), 2);
                    for (int k = 0; k < count; ++k)
                    {
                        const double d = w.esdf.distance(Cell(x, y, z0 + k * step));
                        differ += out[(std::size_t)(2 * k)] != d;
                        nonzero += d > 0.0;
                    }
                }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(nonzero, 10000);
}

TEST(FieldSegments, TheFieldNeverOverstatesTheClearanceByTheMargin)
{
    // freeRadius() takes half a cell off the field's distance for the field's own error: DynamicEDT3D
    // propagates obstacle references between neighbours, which can miss the nearest obstacle. Here
    // the field is held against the exact distance to the nearest non-free centre in the grid,
    // saturated as the field is, on sampled free cells of the walked map.
    Walked w;
    w.walk(5);
    const GridGeometry &g = w.map.geometry();
    std::vector<Cell> freeCells, blocked;
    for (std::size_t i = 0; i < g.size(); ++i)
        (w.map.state(i) == Voxel::Free ? freeCells : blocked).push_back(g.cellOfIndex(i));
    ASSERT_GT(freeCells.size(), 10000u);
    const int reach = (int)std::ceil(w.esdf.maxDistance() / g.res) + 1;
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::size_t> pick(0, freeCells.size() - 1);
    double worst = -1.0;
    int below = 0;
    for (int k = 0; k < 3000; ++k)
    {
        const Cell c = freeCells[pick(rng)];
        double exact = w.esdf.maxDistance();
        for (int dz = -reach; dz <= reach; ++dz)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx)
                {
                    const Cell o = c + Cell(dx, dy, dz);
                    if (g.inside(o) && w.map.state(o) != Voxel::Free)
                        exact = std::min(exact, g.res * Cell(dx, dy, dz).cast<double>().norm());
                }
        const double d = w.esdf.distance(c);
        worst = std::max(worst, d - exact);
        below += d < exact - 1e-6;
    }
    EXPECT_LE(worst, 0.5 * g.res) << "the field overstates a clearance by more than the margin";
    RecordProperty("worst_overstatement_m", std::to_string(worst));
    RecordProperty("understated_cells", below);
}
