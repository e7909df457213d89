/* Unit tests of planners/FalconZones: decomposition and connectivity graph on a hand-made grid. */
#include "ompl_scope/planners/falcon/FalconZones.h"

#include <gtest/gtest.h>

#include <set>

using namespace ompl_scope;

namespace
{
    // Two 5 m cells side by side: x in [0, 5) and [5, 10), y in [0, 5), z in [0, 2], 0.1 m voxels.
    const Box3 kBox{{0, 0, 0}, {10, 5, 2}};

    struct Grid
    {
        ExplorationMap map{GridGeometry::fromBox(kBox, 0.1), kBox};
        Grid() { map.trackClearance(0.2); }
        // Sets voxels with x in [x0, x1), every y and z, to v.
        void slab(double x0, double x1, Voxel v)
        {
            const GridGeometry &g = map.geometry();
            for (int k = 0; k < g.dims.z(); ++k)
                for (int j = 0; j < g.dims.y(); ++j)
                    for (int i = (int)std::lround(x0 / g.res); i < (int)std::lround(x1 / g.res); ++i)
                        map.set(Cell(i, j, k), v);
        }
    };

    std::vector<int> zonesOfCell(const FalconZones &z, int cell)
    {
        std::vector<int> out;
        for (int i = 0; i < (int)z.zones().size(); ++i)
            if (z.zones()[i].valid && z.zones()[i].cell == cell)
                out.push_back(i);
        return out;
    }

    bool hasEdge(const FalconZones &z, int a, int b, FalconEdgeType t)
    {
        for (const auto &e : z.zones()[a].edges)
            if (std::get<0>(e) == b && std::get<2>(e) == t)
                return true;
        return false;
    }
}  // namespace

TEST(FalconZones, HandMadeGridSplitsIntoFreeAndUnknownZones)
{
    Grid g;
    // Cell 0: free, cut in two by a wall at x in [2.0, 2.2). Cell 1: free up to x = 7.5, unknown beyond.
    g.slab(0.0, 7.5, Voxel::Free);
    g.slab(2.0, 2.2, Voxel::Occupied);
    g.map.commit();
    FalconZones z(g.map, FalconZoneConfig());
    ASSERT_EQ(z.cellCount(), 2);
    EXPECT_EQ(z.update(CellBox()), 2);  // the first update labels every cell

    const auto c0 = zonesOfCell(z, 0), c1 = zonesOfCell(z, 1);
    ASSERT_EQ(c0.size(), 2u);
    ASSERT_EQ(c1.size(), 2u);
    for (int id : c0)
        EXPECT_FALSE(z.zones()[id].unknown);
    // Largest first: x in [2.2, 5) (14 columns of samples) before [0, 2) (10 columns).
    const int left = z.zoneAt({1.0, 2.5, 1.0}, true), right = z.zoneAt({3.5, 2.5, 1.0}, true);
    EXPECT_EQ(right, c0[0]);
    EXPECT_EQ(left, c0[1]);
    EXPECT_EQ(z.zones()[right].samples, 14 * 25);
    EXPECT_EQ(z.zones()[left].samples, 10 * 25);
    // Centres lie inside their component, on the labelled slice.
    EXPECT_LT(z.zones()[left].center.x(), 2.0);
    EXPECT_GT(z.zones()[right].center.x(), 2.2);
    EXPECT_NEAR(z.zones()[left].center.z(), 1.05, 1e-9);

    const int free1 = z.zoneAt({6.0, 2.5, 1.0}, true), unk1 = z.zoneAt({9.0, 2.5, 1.0}, false);
    ASSERT_GE(free1, 0);
    ASSERT_GE(unk1, 0);
    EXPECT_FALSE(z.zones()[free1].unknown);
    EXPECT_TRUE(z.zones()[unk1].unknown);
    EXPECT_EQ(z.zones()[unk1].samples, 12 * 25);  // x in [7.6, 10) on the 0.2 m lattice

    // Edges: FREE across the cell border, a PORTAL inside cell 1; the walled-off zone has none.
    EXPECT_TRUE(hasEdge(z, right, free1, FalconEdgeType::Free));
    EXPECT_TRUE(hasEdge(z, free1, right, FalconEdgeType::Free));
    EXPECT_TRUE(hasEdge(z, free1, unk1, FalconEdgeType::Portal));
    EXPECT_TRUE(z.zones()[left].edges.empty());
    EXPECT_EQ(z.edgeCount(), 2u);

    // BFS graph distance: edge sums along the tree; the walled-off zone is unreachable.
    const auto d = z.bfsDistances(right);
    EXPECT_EQ(d[right], 0.0);
    EXPECT_GT(d[unk1], d[free1]);
    EXPECT_GT(d[free1], (z.zones()[free1].center - z.zones()[right].center).norm() - 1e-9);
    EXPECT_LT(d[left], 0.0);
}

TEST(FalconZones, SmallUnknownPatchesAreNoZones)
{
    Grid g;
    // Cell 1 is free except a 0.4 m strip of unknown (2 of 25 sample columns: 8 % < 10 %).
    g.slab(0.0, 9.6, Voxel::Free);
    g.map.commit();
    FalconZones z(g.map, FalconZoneConfig());
    z.update(CellBox());
    for (int id : zonesOfCell(z, 1))
        EXPECT_FALSE(z.zones()[id].unknown);
    EXPECT_EQ(zonesOfCell(z, 1).size(), 1u);
}

TEST(FalconZones, UpdateRelabelsOnlyTouchedCells)
{
    Grid g;
    g.slab(0.0, 7.5, Voxel::Free);
    g.slab(2.0, 2.2, Voxel::Occupied);
    g.map.commit();
    FalconZones z(g.map, FalconZoneConfig());
    z.update(CellBox());
    const auto before = z.zones();
    const int right = z.zoneAt({3.5, 2.5, 1.0}, true);

    // Cell 1's unknown part becomes free: only cell 1 is relabelled.
    g.slab(7.5, 10.0, Voxel::Free);
    const MapUpdate &u = g.map.commit();
    EXPECT_EQ(z.update(u.box), 1);
    for (int id : zonesOfCell(z, 0))
        EXPECT_EQ(z.zones()[id].version, before[id].version);  // kept, not recomputed
    const auto c1 = zonesOfCell(z, 1);
    ASSERT_EQ(c1.size(), 1u);
    EXPECT_FALSE(z.zones()[c1[0]].unknown);
    // The FREE edge to the recomputed zone exists once on each side; no dangling portal.
    EXPECT_TRUE(hasEdge(z, right, c1[0], FalconEdgeType::Free));
    EXPECT_EQ(z.edgeCount(), 1u);
    // The wall is removed: cell 0 becomes one zone, joined to cell 1.
    g.slab(2.0, 2.2, Voxel::Free);
    EXPECT_EQ(z.update(g.map.commit().box), 1);  // cell 1 is beyond the clearance margin
    ASSERT_EQ(zonesOfCell(z, 0).size(), 1u);
    EXPECT_EQ(z.edgeCount(), 1u);
}
