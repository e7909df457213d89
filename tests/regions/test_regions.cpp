// Probes, intersections, union-find, k-means, regions and S_iso against hand-computed values.
#include "ompl_scope/regions/RegionAnalysis.h"

#include <gtest/gtest.h>

using namespace ompl_scope;

namespace
{
    // 10 x 10 x 1 m map at 0.1 m, all unknown; the caller makes parts free / occupied.
    ExplorationMap makeMap()
    {
        GridGeometry g = GridGeometry::fromBox(Box3{{0, 0, 0}, {10, 10, 1}}, 0.1);
        return ExplorationMap(g, Box3{{0, 0, 0}, {10, 10, 1}});
    }
    void fill(ExplorationMap &m, double x0, double x1, double y0, double y1, Voxel v)
    {
        const GridGeometry &g = m.geometry();
        for (int z = 0; z < g.dims.z(); ++z)
            for (int y = 0; y < g.dims.y(); ++y)
                for (int x = 0; x < g.dims.x(); ++x)
                {
                    const Eigen::Vector3d c = g.center(Cell(x, y, z));
                    if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1)
                        m.set(Cell(x, y, z), v);
                }
        m.commit();
    }
    ProbeConfig pcfg()
    {
        ProbeConfig p;
        p.d_init = 1.0;
        p.D_max = 3.0;
        p.layer_dz = 1.0;  // one layer at z = 0.5
        p.layer_reach = 0.6;
        return p;
    }
}  // namespace

TEST(Probes, DepthsAgainstHandValues)
{
    ExplorationMap m = makeMap();
    fill(m, 4.0, 6.0, 4.0, 6.0, Voxel::Free);      // known free square around the origin (5, 5)
    fill(m, 7.0, 10.0, 4.8, 5.2, Voxel::Free);     // +x: known again from x = 7
    fill(m, 3.6, 4.0, 4.0, 6.0, Voxel::Occupied);  // -x: a wall right at the free square's edge
    const Box3 bounds{{0, 0, 0}, {10, 10, 1}};
    // Origin 0.5 m inside the free square: +x enters unknown at 6.0 (t = 1.0), -x meets the wall.
    const auto probes = castProbes(m, bounds, Eigen::Vector3d(5.0, 5.0, 0.5), pcfg());
    ASSERT_EQ(probes.size(), 8u);
    const Probe &east = probes[0], &west = probes[4], &north = probes[2];
    // East: unknown from x = 6.0 to x = 7.0 (known again): depth 1.0.
    EXPECT_TRUE(east.valid);
    EXPECT_NEAR(east.depth, 1.0, 0.1);
    EXPECT_NEAR(east.a.x(), 6.0, 0.1);
    // West: the obstacle comes first: invalid.
    EXPECT_FALSE(west.valid);
    // North: unknown from y = 6.0 with nothing known beyond: clamped at D_max = 3.
    EXPECT_TRUE(north.valid);
    EXPECT_NEAR(north.depth, 3.0, 1e-9);
    // From (5, 5) with d_init = 0.5: no unknown within reach in any direction: all invalid.
    ProbeConfig p = pcfg();
    p.d_init = 0.5;
    for (const Probe &q : castProbes(m, bounds, Eigen::Vector3d(5.0, 5.0, 0.5), p))
        EXPECT_FALSE(q.valid);
    // Leaving the map ends a probe: from (9.5, 2.5) east enters unknown... the map edge at 10.
    ExplorationMap m2 = makeMap();
    fill(m2, 9.0, 9.8, 2.0, 3.0, Voxel::Free);
    const auto edge = castProbes(m2, bounds, Eigen::Vector3d(9.5, 2.5, 0.5), pcfg());
    EXPECT_TRUE(edge[0].valid);
    EXPECT_NEAR(edge[0].depth, 0.2, 0.1);
}

TEST(Probes, SegmentIntersection)
{
    using V = Eigen::Vector2d;
    EXPECT_TRUE(segmentsIntersect(V(0, 0), V(2, 2), V(0, 2), V(2, 0)));
    EXPECT_FALSE(segmentsIntersect(V(0, 0), V(1, 0), V(0, 1), V(1, 1)));
    EXPECT_TRUE(segmentsIntersect(V(0, 0), V(2, 0), V(1, 0), V(3, 0)));  // collinear overlap
    EXPECT_FALSE(segmentsIntersect(V(0, 0), V(1, 0), V(2, 0), V(3, 0)));
    Probe a, b;
    a.valid = b.valid = true;
    a.a = V(0, 0);
    a.b = V(2, 2);
    b.a = V(0, 2);
    b.b = V(2, 0);
    EXPECT_EQ(countIntersections({a}, {b}), 1);
    b.layer = 1;
    EXPECT_EQ(countIntersections({a}, {b}), 0);  // other layer
}

TEST(Regions, UnionFindAndKMeans)
{
    UnionFind uf(5);
    uf.unite(0, 1);
    uf.unite(3, 4);
    uf.unite(1, 4);
    EXPECT_EQ(uf.find(0), uf.find(3));
    EXPECT_NE(uf.find(2), uf.find(0));
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 5; ++i)
        pts.emplace_back(i * 0.1, 0, 0);
    for (int i = 0; i < 5; ++i)
        pts.emplace_back(10 + i * 0.1, 0, 0);
    const auto lab = kMeans(pts, 2);
    for (int i = 1; i < 5; ++i)
        EXPECT_EQ(lab[i], lab[0]);
    for (int i = 6; i < 10; ++i)
        EXPECT_EQ(lab[i], lab[5]);
    EXPECT_NE(lab[0], lab[5]);
}

TEST(Regions, AlgorithmOneAndIsolation)
{
    EXPECT_DOUBLE_EQ(isolationScore(0.5, 0.1, 2, 5.0), 1.0 / (1.0 + 1.0 + 0.5));
    // Nodes 10, 11 cross probes twice and are close on the graph: one region. Node 12 crosses
    // node 11 once only (below N_thr = 2): its own region, and N_ext counts that crossing.
    auto probe = [](Eigen::Vector2d a, Eigen::Vector2d b, int dir)
    {
        Probe p;
        p.valid = true;
        p.a = a;
        p.b = b;
        p.dir = dir;
        p.depth = (b - a).norm();
        return p;
    };
    using V = Eigen::Vector2d;
    RegionInput n10{10, {0, 0, 0}, {probe(V(0, 0), V(2, 2), 1), probe(V(0, 1), V(2, 1), 0)}};
    RegionInput n11{11, {2, 0, 0}, {probe(V(2, 0), V(0, 2), 3), probe(V(1, 0), V(1, 3), 2)}};
    RegionInput n12{12, {1, 5, 0}, {probe(V(1, 5), V(1, 2.5), 6)}};
    RegionConfig c;
    c.N_thr = 2;
    c.D_prox = 5.0;
    c.T_size = 8;
    c.alpha = 0.5;
    c.beta = 0.1;
    auto dskel = [](int a, int b) { return std::abs(a - b) * 2.0; };
    RegionResult r = analyzeRegions({n10, n11, n12}, dskel, c);
    ASSERT_EQ(r.regions.size(), 2u);
    EXPECT_EQ(r.regionOf.at(10), r.regionOf.at(11));
    EXPECT_NE(r.regionOf.at(10), r.regionOf.at(12));
    const Region &a = r.regions[r.regionOf.at(10)], &b = r.regions[r.regionOf.at(12)];
    EXPECT_EQ(a.n_ext, 1);  // the (11, 12) crossing
    EXPECT_EQ(b.n_ext, 1);
    EXPECT_NEAR(b.d_avg, 2.5, 1e-9);  // one direction, depth 2.5
    EXPECT_NEAR(b.s_iso, 1.0 / (1.0 + 0.5 + 0.25), 1e-9);
    // The same pair far apart on the graph (d_skel >= D_prox): no strong connection.
    RegionResult far = analyzeRegions(
        {n10, n11, n12}, [](int, int) { return 100.0; }, c);
    EXPECT_EQ(far.regions.size(), 3u);
    // T_size = 1: the joined region is split by k-means.
    c.T_size = 1;
    EXPECT_EQ(analyzeRegions({n10, n11, n12}, dskel, c).regions.size(), 3u);
}

TEST(Regions, PairCacheGivesTheSameRegionsAsFreshAnalyses)
{
    // A chain of 30 nodes along x whose probes cross their neighbours': one union-find group, split
    // by k-means (T_size 4). Calls with the pair cache, as the planner makes them (only node 7's
    // probes recast), against fresh calls: the same regions whether node 7 moved 1.2 m sideways or not.
    auto chain = [](double shift7)
    {
        std::vector<RegionInput> in;
        for (int i = 0; i < 30; ++i)
        {
            const double x = i * 1.0, y = i == 7 ? shift7 : 0.0;
            RegionInput r;
            r.node = 100 + i;
            r.centroid = Eigen::Vector3d(x, y + 0.3 * (i % 3), 1.0);
            // Rising lines at even nodes, falling ones at odd nodes: neighbours cross four times.
            const double rise = i % 2 == 0 ? 1.0 : -1.0;
            for (int s = 0; s < 2; ++s)
            {
                Probe p;
                p.valid = true;
                p.dir = s;
                p.a = Eigen::Vector2d(x - 1.5, y - rise + 0.3 * s);
                p.b = Eigen::Vector2d(x + 1.5, y + rise + 0.3 * s);
                p.depth = (p.b - p.a).norm();
                r.probes.push_back(p);
            }
            r.fresh = i == 7;
            in.push_back(r);
        }
        return in;
    };
    RegionConfig c;
    c.N_thr = 2;
    c.D_prox = 5.0;
    c.T_size = 4;
    auto dskel = [](int a, int b) { return std::abs(a - b) * 1.0; };
    auto same = [](const RegionResult &a, const RegionResult &b)
    {
        ASSERT_EQ(a.regions.size(), b.regions.size());
        for (std::size_t r = 0; r < a.regions.size(); ++r)
        {
            EXPECT_EQ(a.regions[r].nodes, b.regions[r].nodes);
            EXPECT_EQ(a.regions[r].n_ext, b.regions[r].n_ext);
            EXPECT_EQ(a.regions[r].s_iso, b.regions[r].s_iso);
        }
        EXPECT_EQ(a.regionOf, b.regionOf);
    };
    IntersectionCache pairs;
    for (double shift : {0.0, 0.0, 1.2, 1.2, 0.0})
    {
        const std::vector<RegionInput> in = chain(shift);
        const RegionResult cached = analyzeRegions(in, dskel, c, &pairs);
        const RegionResult fresh = analyzeRegions(in, dskel, c);
        same(cached, fresh);
        EXPECT_GE(cached.regions.size(), 8u);  // 30 nodes in groups of at most 4
        EXPECT_FALSE(pairs.empty());
    }
    // A node absent from the last call comes back marked as not fresh (with the probes it had
    // before): the cache holds none of its pairs, so they must be looked for as a fresh node's.
    std::vector<RegionInput> without = chain(0.0);
    without.erase(without.begin() + 12);
    for (RegionInput &r : without)
        r.fresh = false;
    same(analyzeRegions(without, dskel, c, &pairs), analyzeRegions(without, dskel, c));
    std::vector<RegionInput> back = chain(0.0);
    for (RegionInput &r : back)
        r.fresh = false;
    const RegionResult cached = analyzeRegions(back, dskel, c, &pairs);
    const RegionResult fresh = analyzeRegions(back, dskel, c);
    same(cached, fresh);
    EXPECT_EQ(cached.regionOf.count(112), 1u);
    ASSERT_EQ(pairs.nodes.size(), 30u);
    EXPECT_EQ(pairs.nodes.front(), 100);
}
