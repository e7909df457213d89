// FrontierAssignment on a real pipeline (depth camera, map, frontier stage, ESDF, skeleton graph):
// the node aggregates it keeps incrementally equal, bit for bit, those summed again over every
// cluster, frame after frame, and a fresh assignment follows the nearest-seeing-node rule.
#include "ompl_scope/skeleton/FrontierAssignment.h"

#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/skeleton/DistanceSource.h"
#include "tests/util/SmallCamera.h"
#include "tests/util/WalledTruth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

using namespace ompl_scope;

namespace
{
    const Box3 kBounds{{0, 0, 0}, {8, 6, 2}};

    // An 8 x 6 x 2 m box with two inner walls that leave doorways.
    TruthGrid twoRooms()
    {
        return fixtures::walledTruth(kBounds, [](int x, int y) { return (x == 30 && y < 40) || (x == 55 && y > 20); });
    }

    // Truth, map, camera and frontier stage of the two rooms.
    struct Pipeline
    {
        TruthGrid truth = twoRooms();
        ExplorationMap map{truth.geometry(), kBounds};
        DepthCamera cam{fixtures::smallCamera()};
        FrontierManager frontier{map, cam, 0.2, config()};
        static FrontierConfig config()
        {
            FrontierConfig fc;
            fc.min_cluster_size = 20;
            return fc;
        }
    };

    void expectSame(const std::vector<NodeFrontier> &a, const std::vector<NodeFrontier> &b, const std::string &what)
    {
        ASSERT_EQ(a.size(), b.size()) << what;
        for (std::size_t n = 0; n < a.size(); ++n)
        {
            EXPECT_EQ(a[n].count, b[n].count) << what << ", node " << n;
            // Exact: the same samples added in the same order.
            EXPECT_EQ(a[n].sum.x(), b[n].sum.x()) << what << ", node " << n;
            EXPECT_EQ(a[n].sum.y(), b[n].sum.y()) << what << ", node " << n;
            EXPECT_EQ(a[n].sum.z(), b[n].sum.z()) << what << ", node " << n;
            EXPECT_EQ(a[n].clusters, b[n].clusters) << what << ", node " << n;
        }
    }
    // The rule written out plainly: each sample of every cluster with a viewpoint goes to the
    // nearest (distance, id) node within range that sees it, else to the nearest within twice the
    // range, among the live nodes near the cluster; per-node counts and clusters of that.
    std::vector<NodeFrontier> byTheRule(const SkeletonGraph &graph, const FrontierManager &frontier,
                                        const FrontierAssignment &assign, const GridGeometry &g, double range)
    {
        std::vector<NodeFrontier> out(graph.nodes().size());
        std::vector<const FrontierCluster *> clusters;
        for (const FrontierCluster &c : frontier.clusters())
            if (!c.viewpoints.empty())
                clusters.push_back(&c);
        std::sort(clusters.begin(), clusters.end(), [](auto *a, auto *b) { return a->id < b->id; });
        for (const FrontierCluster *c : clusters)
        {
            const double reach = 2.0 * range + (g.center(c->box.max) - g.center(c->box.min)).norm() * 0.5;
            for (const Eigen::Vector3d &p : c->samples)
            {
                std::vector<std::pair<double, int>> order;
                for (int id = 0; id < (int)graph.nodes().size(); ++id)
                {
                    const SkeletonNode &n = graph.nodes()[id];
                    const double d = (n.position - p).norm();
                    if (n.alive && (n.position - c->mean).norm() <= reach && d <= 2.0 * range)
                        order.emplace_back(d, id);
                }
                std::sort(order.begin(), order.end());
                int pick = order.empty() ? -1 : order.front().second;
                for (const auto &o : order)
                    if (o.first <= range && assign.sees(graph.nodes()[o.second].position, p))
                    {
                        pick = o.second;
                        break;
                    }
                if (pick < 0)
                    continue;
                ++out[pick].count;
                if (out[pick].clusters.empty() || out[pick].clusters.back().first != c->id)
                    out[pick].clusters.emplace_back(c->id, 0);
                ++out[pick].clusters.back().second;
            }
        }
        return out;
    }
}  // namespace

TEST(FrontierAssignment, KeptAggregatesEqualARecountEveryFrame)
{
    Pipeline pl;
    const TruthGrid &truth = pl.truth;
    const GridGeometry &g = truth.geometry();
    ExplorationMap &map = pl.map;
    DepthCamera &cam = pl.cam;
    FrontierManager &frontier = pl.frontier;
    Esdf esdf(map, 1.0);
    EsdfDistanceSource source(esdf, g);
    SkeletonConfig skc;
    skc.downsample = 2;
    skc.d_thr = 0.6;
    skc.d_conn = 1.5;
    skc.min_clearance = 0.3;
    skc.z_min = 0.5;
    skc.z_max = 1.5;
    SkeletonGraph graph(
        source, [&map](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return map.segmentFree(a, b); }, skc);
    FrontierAssignment assign(map, 2.5);

    // A walk through both doorways with turns on the spot, then a seeded random walk over the
    // free space (the map keeps changing at the edges of what is known).
    std::vector<std::pair<Eigen::Vector3d, double>> poses = {
        {{1.5, 1.5, 1.0}, 0.0}, {{1.5, 1.5, 1.0}, 1.6},  {{2.0, 4.5, 1.0}, 0.0},  {{3.5, 4.5, 1.0}, -0.8},
        {{4.5, 3.0, 1.0}, 0.0}, {{4.5, 1.0, 1.0}, 0.4},  {{6.5, 1.0, 1.0}, 1.6},  {{6.5, 4.5, 1.0}, 3.1},
        {{4.0, 1.5, 1.0}, 3.1}, {{1.0, 4.8, 1.2}, -1.6}, {{7.2, 5.0, 0.8}, -2.4}, {{2.5, 2.5, 1.0}, 0.8}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.4, 7.6), uy(0.4, 5.6), uz(0.5, 1.5), uyaw(-3.1, 3.1);
    while (poses.size() < 40)
    {
        const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
        if (!truth.occupied(g.cellOf(p)) && std::abs(p.x() - 3.05) > 0.3 && std::abs(p.x() - 5.55) > 0.3)
            poses.emplace_back(p, uyaw(rng));
    }
    int recomputedTotal = 0, maxActivated = 0, droppedNodes = 0;
    const int m = (int)std::ceil(esdf.maxDistance() / g.res) + 1;
    for (std::size_t k = 0; k < poses.size(); ++k)
    {
        const MapUpdate &u = map.integrate(cam.capture(truth, poses[k].first, poses[k].second));
        frontier.update(u);
        esdf.update(u);
        graph.update(u.box.inflated(Cell::Constant(m)).clipped(g), u.box.inflated(Cell::Constant(3)).clipped(g));
        for (int id : graph.removed())
            droppedNodes += assign.activated(id);
        recomputedTotal += assign.update(graph, frontier);
        const std::string what = "after frame " + std::to_string(k);
        ASSERT_EQ(assign.nodes().size(), graph.nodes().size()) << what;
        expectSame(assign.nodes(), assign.recount(frontier), what);
        // No kept cluster lost its node unnoticed (the clusters of removed nodes are remade).
        ASSERT_TRUE(assign.consistent(graph)) << what;
        // Activated nodes are live.
        for (int id : assign.activatedIds())
            EXPECT_TRUE(graph.nodes()[id].alive) << what << ", node " << id;
        maxActivated = std::max(maxActivated, (int)assign.activatedIds().size());
    }
    // The walk exercised what the incremental path must handle: clusters remade and dropped,
    // activated nodes removed, several nodes activated at once.
    EXPECT_GT(recomputedTotal, (int)poses.size());
    EXPECT_GT(droppedNodes, 0);
    EXPECT_GE(maxActivated, 3);
    // A fresh assignment of the final frontier follows the rule sample by sample.
    FrontierAssignment fresh(map, 2.5);
    fresh.update(graph, frontier);
    const std::vector<NodeFrontier> rule = byTheRule(graph, frontier, fresh, g, 2.5);
    int assigned = 0;
    for (std::size_t n = 0; n < rule.size(); ++n)
    {
        EXPECT_EQ(fresh.nodes()[n].count, rule[n].count) << "node " << n;
        EXPECT_EQ(fresh.nodes()[n].clusters, rule[n].clusters) << "node " << n;
        assigned += rule[n].count;
    }
    EXPECT_GT(assigned, 50);
}

TEST(FrontierAssignment, AClusterWhoseNodeGoesIsRemadeWithNoNewNodeNearIt)
{
    // One frame of frontier, and a hand-made field with a single peak at the camera: one node,
    // which takes every sample. Then the peak goes: the node is removed and no node is added, so
    // only the removed node's own record says which clusters must be remade.
    Pipeline pl;
    const GridGeometry &g = pl.truth.geometry();
    const Eigen::Vector3d eye(1.5, 1.5, 1.0);
    pl.frontier.update(pl.map.integrate(pl.cam.capture(pl.truth, eye, 0.3)));
    bool peak = true;
    FunctionDistanceSource source(
        g, [&](const Cell &c) { return peak ? std::max(0.0, 1.0 - (g.center(c) - eye).norm()) : 0.0; });
    SkeletonConfig skc;
    skc.downsample = 2;
    skc.min_clearance = 0.1;
    SkeletonGraph graph(
        source, [](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, skc);
    const CellBox all{Cell::Zero(), g.dims - Cell::Ones()};
    graph.update(all);
    ASSERT_EQ(graph.numNodes(), 1u);
    FrontierAssignment assign(pl.map, 2.5);
    assign.update(graph, pl.frontier);
    ASSERT_FALSE(assign.activatedIds().empty());
    const int node = assign.activatedIds().front();

    peak = false;
    graph.update(all);
    ASSERT_EQ(graph.numNodes(), 0u);
    ASSERT_TRUE(graph.added().empty());
    ASSERT_EQ(graph.removed(), std::vector<int>{node});
    EXPECT_GT(assign.update(graph, pl.frontier), 0);
    EXPECT_TRUE(assign.consistent(graph));
    EXPECT_TRUE(assign.activatedIds().empty());
}
