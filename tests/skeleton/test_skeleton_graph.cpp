// Skeleton graph on hand-made distance fields: chains, junctions, incremental == rebuild.
#include "ompl_scope/skeleton/SkeletonGraph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace ompl_scope;

namespace
{
    // A free-space mask on a 0.1 m grid; the field is the exact distance to the nearest blocked
    // cell centre (brute force over a small grid), saturated at 2 m like the project's ESDF.
    struct Field
    {
        GridGeometry g;
        std::vector<char> free;
        std::vector<double> dist;
        Field(int nx, int ny, int nz)
        {
            g.origin = Eigen::Vector3d::Zero();
            g.res = 0.1;
            g.dims = Eigen::Vector3i(nx, ny, nz);
            free.assign(g.size(), 0);
        }
        void carve(const Cell &lo, const Cell &hi)
        {
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int x = lo.x(); x <= hi.x(); ++x)
                        free[g.index(Cell(x, y, z))] = 1;
        }
        void compute()
        {
            // Two-pass: distance to blocked cells via a bounded search window.
            dist.assign(g.size(), 0.0);
            const int R = 20;
            for (std::size_t i = 0; i < g.size(); ++i)
            {
                if (!free[i])
                    continue;
                const Cell c = g.cellOfIndex(i);
                int best = R * R;
                for (int dz = -R; dz <= R; ++dz)
                    for (int dy = -R; dy <= R; ++dy)
                        for (int dx = -R; dx <= R; ++dx)
                        {
                            const int d2 = dx * dx + dy * dy + dz * dz;
                            if (d2 >= best)
                                continue;
                            const Cell n = c + Cell(dx, dy, dz);
                            if (!g.inside(n) || !free[g.index(n)])
                                best = d2;
                        }
                dist[i] = std::min(2.0, std::sqrt((double)best) * g.res);
            }
        }
        bool segFree(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
        {
            const int n = (int)std::ceil((b - a).norm() / 0.05) + 1;
            for (int i = 0; i <= n; ++i)
            {
                const Cell c = g.cellOf(a + (b - a) * ((double)i / n));
                if (!g.inside(c) || dist[g.index(c)] < 0.2)
                    return false;
            }
            return true;
        }
    };

    SkeletonConfig cfg()
    {
        SkeletonConfig c;
        c.downsample = 2;
        c.d_thr = 0.8;
        c.d_conn = 1.5;
        c.theta_thr_deg = 30.0;
        c.min_clearance = 0.25;
        c.ridge_nodes = true;
        return c;
    }

    // A corridor along x with a branch along +y from its middle.
    Field tJunction()
    {
        Field f(100, 80, 16);
        f.carve(Cell(10, 10, 3), Cell(89, 19, 12));
        f.carve(Cell(45, 10, 3), Cell(54, 69, 12));
        f.compute();
        return f;
    }

    // The T junction's field and its graph, rebuilt (the graph reads the field it holds).
    struct TJunctionGraph
    {
        Field field = tJunction();
        FunctionDistanceSource source{field.g, [this](const Cell &c) { return field.dist[field.g.index(c)]; }};
        SkeletonGraph graph{
            source, [this](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return field.segFree(a, b); }, cfg()};
        TJunctionGraph() { graph.rebuild(); }
        // Ids of the live nodes, ascending.
        std::vector<int> aliveIds() const
        {
            std::vector<int> ids;
            for (int i = 0; i < (int)graph.nodes().size(); ++i)
                if (graph.nodes()[i].alive)
                    ids.push_back(i);
            return ids;
        }
    };
    // Every entry j > i of groupDistances(groups) is the least distance search() gives from group
    // i's nodes to a node of group j (ids beyond the graph count for nothing), and is finite.
    void expectLeastSearchDistances(const SkeletonGraph &g, const std::vector<std::vector<int>> &groups,
                                    const std::vector<std::vector<double>> &d)
    {
        for (std::size_t i = 0; i + 1 < groups.size(); ++i)
        {
            std::vector<std::pair<int, double>> src;
            for (int id : groups[i])
                src.emplace_back(id, 0.0);
            const GraphSearch full = g.search(src);
            for (std::size_t j = i + 1; j < groups.size(); ++j)
            {
                double least = SkeletonGraph::kInf;
                for (int id : groups[j])
                    if (id < (int)full.dist.size())
                        least = std::min(least, full.dist[id]);
                EXPECT_EQ(d[i][j], least) << "groups " << i << ", " << j;
                EXPECT_LT(d[i][j], SkeletonGraph::kInf);
            }
        }
    }
}  // namespace

TEST(SkeletonGraph, CorridorGivesAChain)
{
    // A straight corridor 1 m wide, 1 m high and 8 m long.
    Field f(100, 30, 16);
    f.carve(Cell(10, 10, 3), Cell(89, 19, 12));
    f.compute();
    FunctionDistanceSource src(f.g, [&](const Cell &c) { return f.dist[f.g.index(c)]; });
    SkeletonGraph g(
        src, [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return f.segFree(a, b); }, cfg());
    g.rebuild();
    ASSERT_GE(g.numNodes(), 5u);
    // A chain: one component, every degree <= 2, exactly two ends, n - 1 edges.
    int ends = 0;
    for (const auto &n : g.nodes())
        if (n.alive)
        {
            EXPECT_LE(n.adj.size(), 2u);
            EXPECT_NEAR(n.position.y(), 1.5, 0.15);
            ends += n.adj.size() == 1;
        }
    EXPECT_EQ(ends, 2);
    EXPECT_EQ(g.numEdges(), g.numNodes() - 1);
    const auto comp = g.components();
    for (std::size_t i = 0; i < comp.size(); ++i)
        if (g.nodes()[i].alive)
            EXPECT_EQ(
                comp[i],
                comp[std::find_if(g.nodes().begin(), g.nodes().end(), [](const SkeletonNode &n) { return n.alive; }) -
                     g.nodes().begin()]);
}

TEST(SkeletonGraph, TJunctionHasADegreeThreeNode)
{
    const TJunctionGraph t;
    const SkeletonGraph &g = t.graph;
    int deg3 = 0;
    for (const auto &n : g.nodes())
        if (n.alive && n.adj.size() >= 3)
        {
            ++deg3;
            EXPECT_NEAR(n.position.x(), 5.0, 1.0);
            EXPECT_NEAR(n.position.y(), 1.5, 1.0);
        }
    EXPECT_GE(deg3, 1);
    // Shortest paths: d_skel from one end to the branch end is about the corridor distance.
    int west = -1, north = -1;
    for (int i = 0; i < (int)g.nodes().size(); ++i)
        if (g.nodes()[i].alive)
        {
            if (west < 0 || g.nodes()[i].position.x() < g.nodes()[west].position.x())
                west = i;
            if (north < 0 || g.nodes()[i].position.y() > g.nodes()[north].position.y())
                north = i;
        }
    const GraphSearch s = g.search({{west, 0.0}});
    const double straight =
        std::abs(g.nodes()[west].position.x() - 5.0) + std::abs(g.nodes()[north].position.y() - 1.5);
    EXPECT_LT(s.dist[north], straight * 1.3 + 0.5);
    EXPECT_GT(s.dist[north], (g.nodes()[north].position - g.nodes()[west].position).norm() - 1e-9);
    const auto hops = g.hopsFrom({west});
    EXPECT_LE(hops[north], (int)s.pathTo(north).size() - 1);
    EXPECT_GE(hops[north], 2);
}

TEST(SkeletonGraph, IncrementalMatchesRebuild)
{
    // Rooms and corridors revealed in steps; after each step update() only inside the changed
    // box. The final incremental graph must cover the rebuild's nodes and components.
    Field f(120, 80, 16);
    std::vector<std::pair<Cell, Cell>> steps = {{Cell(10, 10, 3), Cell(49, 29, 12)},   // room A
                                                {Cell(50, 17, 3), Cell(79, 24, 12)},   // corridor
                                                {Cell(80, 10, 3), Cell(109, 49, 12)},  // room B
                                                {Cell(20, 30, 3), Cell(27, 69, 12)}};  // branch
    SkeletonConfig c = cfg();
    FunctionDistanceSource src(f.g, [&](const Cell &q) { return f.dist[f.g.index(q)]; });
    auto segFree = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return f.segFree(a, b); };
    SkeletonGraph inc(src, segFree, c);
    for (const auto &s : steps)
    {
        f.carve(s.first, s.second);
        f.compute();
        // The field changes up to its saturation distance (2 m = 20 cells) around the carve.
        inc.update(CellBox{s.first, s.second}.inflated(Cell::Constant(21)).clipped(f.g));
    }
    SkeletonGraph full(src, segFree, c);
    full.rebuild();
    ASSERT_GT(full.numNodes(), 5u);
    auto nearest = [](const SkeletonGraph &g, const Eigen::Vector3d &p)
    {
        int best = -1;
        for (int i = 0; i < (int)g.nodes().size(); ++i)
            if (g.nodes()[i].alive &&
                (best < 0 || (g.nodes()[i].position - p).norm() < (g.nodes()[best].position - p).norm()))
                best = i;
        return best;
    };
    for (const auto &n : full.nodes())
        if (n.alive)
        {
            const int m = nearest(inc, n.position);
            ASSERT_GE(m, 0);
            EXPECT_LE((inc.nodes()[m].position - n.position).norm(), c.d_thr + 1e-9);
        }
    // Same connectivity: one component each (the revealed space is connected).
    auto count = [](const SkeletonGraph &g)
    {
        const auto comp = g.components();
        return comp.empty() ? 0 : *std::max_element(comp.begin(), comp.end()) + 1;
    };
    EXPECT_EQ(count(full), 1);
    EXPECT_EQ(count(inc), count(full));
    // Nodes keep their d_thr spacing.
    for (std::size_t i = 0; i < inc.nodes().size(); ++i)
        for (std::size_t j = i + 1; j < inc.nodes().size(); ++j)
            if (inc.nodes()[i].alive && inc.nodes()[j].alive)
                EXPECT_GE((inc.nodes()[i].position - inc.nodes()[j].position).norm(), c.d_thr - 1e-9);
}

TEST(SkeletonGraph, BoundedSearchGivesTheBoundedDijkstrasDistances)
{
    // The T junction: from every node, the nodes within 3 m and their d_skel equal search()'s,
    // with one scratch reused across all the searches.
    const TJunctionGraph t;
    const SkeletonGraph &g = t.graph;
    ASSERT_GE(g.numNodes(), 8u);
    SearchScratch scratch;
    int partial = 0;
    for (int s = 0; s < (int)g.nodes().size(); ++s)
    {
        if (!g.nodes()[s].alive)
        {
            EXPECT_TRUE(g.boundedSearch(s, 3.0, scratch).empty());
            continue;
        }
        const GraphSearch full = g.search({{s, 0.0}}, 3.0);
        const auto near = g.boundedSearch(s, 3.0, scratch);
        std::vector<std::pair<int, double>> expected;
        for (int v = 0; v < (int)full.dist.size(); ++v)
            if (full.dist[v] < SkeletonGraph::kInf)
                expected.emplace_back(v, full.dist[v]);
        EXPECT_EQ(near, expected) << "source " << s;
        partial += expected.size() < g.numNodes();
    }
    // The bound cut the graph for some sources, so the test saw both kinds of node.
    EXPECT_GT(partial, 0);
}

TEST(SkeletonGraph, SearchesAwayFromTheTouchedPositionsStandAfterAnUpdate)
{
    // Room A, then a corridor and room B revealed: every bounded search whose source has no
    // touched() position within its bound gives the same nodes and distances after the update.
    Field f(120, 80, 16);
    f.carve(Cell(10, 10, 3), Cell(49, 29, 12));
    f.carve(Cell(20, 30, 3), Cell(27, 69, 12));
    f.compute();
    FunctionDistanceSource src(f.g, [&](const Cell &q) { return f.dist[f.g.index(q)]; });
    SkeletonGraph g(
        src, [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return f.segFree(a, b); }, cfg());
    g.rebuild();
    const double bound = 1.5;
    SearchScratch scratch;
    std::vector<std::vector<std::pair<int, double>>> before(g.nodes().size());
    for (int s = 0; s < (int)g.nodes().size(); ++s)
        before[s] = g.boundedSearch(s, bound, scratch);
    f.carve(Cell(50, 17, 3), Cell(79, 24, 12));
    f.carve(Cell(80, 10, 3), Cell(109, 49, 12));
    f.compute();
    g.update(CellBox{Cell(50, 10, 3), Cell(109, 49, 12)}.inflated(Cell::Constant(21)).clipped(f.g));
    ASSERT_FALSE(g.touched().empty());
    int kept = 0, changed = 0;
    for (int s = 0; s < (int)before.size(); ++s)
    {
        if (!g.nodes()[s].alive)
            continue;
        bool near = false;
        for (const Eigen::Vector3d &t : g.touched())
            near = near || (t - g.nodes()[s].position).norm() <= bound;
        const auto after = g.boundedSearch(s, bound, scratch);
        if (near)
            changed += after != before[s];
        else
        {
            EXPECT_EQ(after, before[s]) << "source " << s;
            ++kept;
        }
    }
    // Both kinds occurred: sources far from the change, and searches the change did alter.
    EXPECT_GT(kept, 0);
    EXPECT_GT(changed, 0);
}

TEST(SkeletonGraph, SearchUntilSettledGivesTheTargetsFullDistances)
{
    // From the west end, targets near and far on the T junction: their distances and paths are the
    // full search's, and with only near targets the search stops before the far nodes.
    const TJunctionGraph t;
    const SkeletonGraph &g = t.graph;
    const std::vector<int> alive = t.aliveIds();
    ASSERT_GE(alive.size(), 8u);
    const int west =
        *std::min_element(alive.begin(), alive.end(),
                          [&](int a, int b) { return g.nodes()[a].position.x() < g.nodes()[b].position.x(); });
    const GraphSearch full = g.search({{west, 0.0}});
    std::vector<int> byDist = alive;
    std::sort(byDist.begin(), byDist.end(), [&](int a, int b) { return full.dist[a] < full.dist[b]; });
    const std::vector<int> near(byDist.begin() + 1, byDist.begin() + 3);
    const std::vector<int> mixed{byDist[2], byDist.back(), byDist[byDist.size() / 2]};
    for (const auto &targets : {near, mixed})
    {
        const GraphSearch part = g.searchUntilSettled({{west, 0.0}}, targets);
        for (int t : targets)
        {
            EXPECT_EQ(part.dist[t], full.dist[t]) << "target " << t;
            EXPECT_EQ(part.pathTo(t), full.pathTo(t)) << "target " << t;
        }
    }
    // Stopped early: the farthest node is not reached when only the near ones are asked for.
    EXPECT_EQ(g.searchUntilSettled({{west, 0.0}}, near).dist[byDist.back()], SkeletonGraph::kInf);
}

TEST(SkeletonGraph, GroupDistancesAreTheLeastFullSearchDistances)
{
    // Groups of nodes on the T junction, one of them with a dead id: every entry is the least
    // distance search() gives from one group's nodes to the other's.
    const TJunctionGraph t;
    const SkeletonGraph &g = t.graph;
    const std::vector<int> alive = t.aliveIds();
    ASSERT_GE(alive.size(), 8u);
    const int m = (int)alive.size();
    const std::vector<std::vector<int>> groups{{alive[0], alive[m - 1]},
                                               {alive[m / 2]},
                                               {alive[1], alive[m / 3], alive[m - 2]},
                                               {alive[2 * m / 3], (int)g.nodes().size() + 5}};
    const std::vector<std::vector<double>> d = g.groupDistances(groups);
    ASSERT_EQ(d.size(), groups.size());
    EXPECT_TRUE(d.back().empty());
    expectLeastSearchDistances(g, groups, d);
}

TEST(SkeletonGraph, GroupDistancesOnARingAreTheLeastFullSearchDistances)
{
    // A square ring corridor with a stub off one side: two ways round between most node pairs,
    // chains of two-edge nodes between the groups, a junction and a dead end. Groups of one or two
    // nodes spread round the ring, every pair of them compared with search().
    Field f(100, 100, 16);
    f.carve(Cell(10, 10, 3), Cell(89, 19, 12));
    f.carve(Cell(10, 80, 3), Cell(89, 89, 12));
    f.carve(Cell(10, 10, 3), Cell(19, 89, 12));
    f.carve(Cell(80, 10, 3), Cell(89, 89, 12));
    f.carve(Cell(45, 20, 3), Cell(54, 45, 12));
    f.compute();
    FunctionDistanceSource source{f.g, [&f](const Cell &c) { return f.dist[f.g.index(c)]; }};
    SkeletonGraph g{source, [&f](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return f.segFree(a, b); },
                    cfg()};
    g.rebuild();
    std::vector<int> alive;
    int twoEdges = 0;
    for (int i = 0; i < (int)g.nodes().size(); ++i)
        if (g.nodes()[i].alive)
        {
            alive.push_back(i);
            twoEdges += g.nodes()[i].adj.size() == 2;
        }
    const int m = (int)alive.size();
    ASSERT_GE(m, 16);
    ASSERT_GE(twoEdges, m / 2);  // chains of two-edge nodes between the groups
    std::vector<std::vector<int>> groups;
    for (int k = 0; k < 6; ++k)
        groups.push_back(k % 2 ? std::vector<int>{alive[k * m / 6]} :
                                 std::vector<int>{alive[k * m / 6], alive[(k * m / 6 + m / 2) % m]});
    const std::vector<std::vector<double>> d = g.groupDistances(groups);
    ASSERT_EQ(d.size(), groups.size());
    expectLeastSearchDistances(g, groups, d);
}

TEST(SkeletonGraph, WithinGivesEveryLiveNodeInRangeByDistance)
{
    const TJunctionGraph t;
    const SkeletonGraph &g = t.graph;
    const std::vector<int> alive = t.aliveIds();
    ASSERT_GE(alive.size(), 8u);
    // Centres inside the graph's extent, beyond it (below, above and to the side of every node),
    // and radii from one bucket to past the whole graph.
    const std::vector<Eigen::Vector3d> centres{{5.0, 1.5, 0.8}, {0.0, 0.0, -3.0}, {5.0, 7.0, 6.0}, {20.0, 1.5, 0.8}};
    for (const Eigen::Vector3d &p : centres)
        for (double r : {0.5, 1.5, 3.0, 12.0})
        {
            std::vector<std::pair<double, int>> brute;
            for (int id : alive)
            {
                const double d = (g.nodes()[id].position - p).norm();
                if (d <= r)
                    brute.emplace_back(d, id);
            }
            std::sort(brute.begin(), brute.end());
            std::vector<int> want;
            for (const auto &b : brute)
                want.push_back(b.second);
            EXPECT_EQ(g.within(p, r), want) << "p = " << p.transpose() << ", r = " << r;
        }
    // The farthest query reaches every node.
    EXPECT_EQ(g.within(Eigen::Vector3d(5.0, 1.5, 0.8), 12.0).size(), alive.size());
}
