/* Unit tests of planners/FalconTour: FALCON's coverage-path matrix and tour on a hand-made scene. */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/planners/falcon/FalconTour.h"

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    // A 25 x 5 m corridor, five 5 m cells in a row: known free for x < 18.5, unknown beyond.
    const Box3 kBox{{0, 0, 0}, {25, 5, 2}};

    struct Corridor
    {
        ExplorationMap map{GridGeometry::fromBox(kBox, 0.1), kBox};
        OctomapMirror mirror{map};
        ob::SpaceInformationPtr si{std::make_shared<ob::SpaceInformation>(makeExplorationStateSpace(kBox))};
        std::shared_ptr<MapValidityChecker> checker;
        Corridor()
        {
            map.trackClearance(0.2);
            const GridGeometry &g = map.geometry();
            for (std::size_t i = 0; i < g.size(); ++i)
            {
                const Cell c = g.cellOfIndex(i);
                if (c.x() < 185)
                    map.set(c, Voxel::Free);
            }
            mirror.apply(map.commit());
            checker = std::make_shared<MapValidityChecker>(si, map, mirror, 0.2);
        }
    };
}  // namespace

TEST(FalconTour, CoveragePathOnHandMadeScene)
{
    Corridor s;
    FalconZones zones(s.map, FalconZoneConfig());
    zones.update(CellBox());
    const int c1 = zones.zoneAt({7.5, 2.5, 1}, true), c2 = zones.zoneAt({12.5, 2.5, 1}, true),
              c3 = zones.zoneAt({16.0, 2.5, 1}, true), u3 = zones.zoneAt({19.5, 2.5, 1}, false),
              u4 = zones.zoneAt({22.5, 2.5, 1}, false);
    ASSERT_TRUE(c1 >= 0 && c2 >= 0 && c3 >= 0 && u3 >= 0 && u4 >= 0);
    const auto &Z = zones.zones();
    ASSERT_TRUE(Z[u3].unknown && Z[u4].unknown && !Z[c3].unknown);
    // The unknown zone of cell 4 is reached through cell 3's portal and an UNKNOWN edge.
    const auto d = zones.bfsDistances(c1);
    ASSERT_GE(d[u4], 0.0);

    FalconPaths paths(*s.checker, s.map, FalconCostLimits{}, FalconPathBudgets{});
    VehicleState st;
    st.position = Eigen::Vector3d(1.05, 2.45, 1.05);
    FalconTourConfig cfg;
    const std::vector<int> active{c3, u4, c1, u3, c2};  // scrambled on purpose
    const tsp::CostMatrix m = falconCoverageMatrix(zones, paths, st, active, cfg);
    ASSERT_EQ(m.size(), 6);
    // The same matrix with the searches on two threads.
    WorkerPool pool(2);
    FalconPaths threaded(*s.checker, s.map, FalconCostLimits{}, FalconPathBudgets{});
    threaded.setWorkers(&pool);
    const tsp::CostMatrix m2 = falconCoverageMatrix(zones, threaded, st, active, cfg);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            EXPECT_EQ(m2(i, j), m(i, j)) << i << ", " << j;
    EXPECT_EQ(threaded.searches(), paths.searches());
    // Column 0 is zero: the tour is open.
    for (int i = 1; i < 6; ++i)
        EXPECT_EQ(m(i, 0), 0.0);
    // Pose to a free zone within 15 m: straight path time from rest, d / v + v / (2a).
    const double d1 = (Z[c1].center - st.position).norm();
    EXPECT_NEAR(m(0, 3), d1 / 2.0 + 1.0 / 3.0, 1e-9);
    // Pose to the free zone beyond 15 m: 1000 + d; to an unknown zone: 2 (1000 + d).
    const double d3 = (Z[c3].center - st.position).norm();
    ASSERT_GT(d3, 15.0);
    EXPECT_NEAR(m(0, 1), 1000.0 + d3, 1e-9);
    EXPECT_NEAR(m(0, 2), 2.0 * (1000.0 + (Z[u4].center - st.position).norm()), 1e-9);
    // Free zone to free zone within the radius: path time of the 1 m A* (here straight).
    const double d12 = (Z[c1].center - Z[c2].center).norm();
    EXPECT_NEAR(m(3, 5), d12 / 2.0 + 1.0 / 3.0, 1e-9);
    EXPECT_NEAR(m(5, 3), m(3, 5), 1e-12);
    // Touching unknown: the BFS graph distance over v, doubled.
    const auto g3 = zones.bfsDistances(c3);
    EXPECT_NEAR(m(1, 4), 2.0 * g3[u3] / 2.0, 1e-9);

    const FalconCoveragePath cp = falconCoveragePath(m, active, tsp::SolverOptions());
    const std::vector<int> expect{c1, c2, c3, u3, u4};
    EXPECT_EQ(cp.zones, expect);
    ASSERT_EQ(cp.legs.size(), 5u);
    EXPECT_NEAR(cp.legs[0], m(0, 3), 1e-12);
}

TEST(FalconTour, LocalOrderVisitsNextZoneFrontiersBeforeTheNextCpZone)
{
    Corridor s;
    FalconZones zones(s.map, FalconZoneConfig());
    zones.update(CellBox());
    const int c1 = zones.zoneAt({7.5, 2.5, 1}, true), c2 = zones.zoneAt({12.5, 2.5, 1}, true),
              c3 = zones.zoneAt({16.0, 2.5, 1}, true);
    FalconPaths paths(*s.checker, s.map, FalconCostLimits{}, FalconPathBudgets{});
    VehicleState st;
    st.position = Eigen::Vector3d(2.55, 2.45, 1.05);
    // Three clusters: two in the next CP zone (c1), one in c2 (not part of the local problem).
    std::vector<FrontierCluster> cl(3);
    const Eigen::Vector3d at[3] = {{8.55, 2.45, 1.05}, {6.05, 2.45, 1.05}, {12.05, 2.45, 1.05}};
    std::vector<FalconFrontier> fr;
    for (int i = 0; i < 3; ++i)
    {
        cl[i].id = i;
        cl[i].viewpoints.push_back(Viewpoint{at[i], 0.0, 20});
        FalconFrontier f;
        f.cluster = &cl[i];
        f.zone = zones.zoneAt(at[i], true);
        f.cell = zones.cellOf(at[i]);
        fr.push_back(f);
    }
    ASSERT_EQ(fr[0].zone, c1);
    ASSERT_EQ(fr[2].zone, c2);
    const std::vector<int> active{c1, c2, c3};
    const FalconCoveragePath cp = falconCoveragePath(falconCoverageMatrix(zones, paths, st, active, FalconTourConfig()),
                                                     active, tsp::SolverOptions());
    ASSERT_EQ(cp.zones, active);
    int next = -2;
    std::size_t n = 0;
    const auto seq = falconLocalOrder(zones, paths, st, fr, cp, FalconTourConfig(), tsp::SolverOptions(), next, n);
    // Pose, two frontiers, CP zones c2 and c3; the nearer frontier first, then the farther one.
    EXPECT_EQ(n, 5u);
    EXPECT_EQ(seq, (std::vector<int>{1, 0}));
    EXPECT_EQ(next, c2);
    // The same order with the searches on two threads.
    WorkerPool pool(2);
    paths.setWorkers(&pool);
    int next2 = -2;
    EXPECT_EQ(falconLocalOrder(zones, paths, st, fr, cp, FalconTourConfig(), tsp::SolverOptions(), next2, n), seq);
    EXPECT_EQ(next2, c2);
}
