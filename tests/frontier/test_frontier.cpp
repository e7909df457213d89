/* Unit tests of frontier/FrontierManager (cells, clusters, splitting, viewpoints, dormancy) and
   frontier/Blacklist, against brute force on small maps. */
#include "ompl_scope/frontier/Blacklist.h"
#include "ompl_scope/frontier/Frontier.h"
#include "tests/util/WalledTruth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

using namespace ompl_scope;

namespace
{
    const Box3 kBounds{{0, 0, 0}, {4, 4, 2}};

    // A 4 x 4 x 2 m room: walls, floor and ceiling, and an inner wall x in [2.0, 2.1], y < 2.5.
    TruthGrid roomTruth()
    {
        return fixtures::walledTruth(kBounds, [](int x, int y) { return x == 20 && y < 25; });
    }

    SensorConfig camConfig()
    {
        SensorConfig c;
        c.hfov_deg = 90;
        c.vfov_deg = 60;
        c.range = 2.5;
        c.width = 48;
        c.height = 36;
        return c;
    }

    FrontierConfig frontierConfig()
    {
        FrontierConfig f;
        f.min_cluster_size = 20;
        return f;
    }

    struct Pose
    {
        Eigen::Vector3d p;
        double yaw;
    };
    const std::vector<Pose> kPoses = {{{1.0, 1.0, 1.0}, 0.0},       {{1.0, 1.0, 1.0}, M_PI / 2},
                                      {{1.0, 3.0, 1.0}, -M_PI / 4}, {{3.0, 3.2, 1.0}, -M_PI / 2},
                                      {{3.0, 1.2, 1.0}, M_PI},      {{1.5, 2.0, 1.2}, 2.5}};

    bool bruteFlag(const ExplorationMap &m, const Cell &c)
    {
        const GridGeometry &g = m.geometry();
        if (!g.inside(c) || m.state(c) != Voxel::Free || !m.taskBox().contains(g.center(c)))
            return false;
        for (const Cell &d :
             {Cell(1, 0, 0), Cell(-1, 0, 0), Cell(0, 1, 0), Cell(0, -1, 0), Cell(0, 0, 1), Cell(0, 0, -1)})
            if (g.inside(c + d) && m.state(Cell(c + d)) == Voxel::Unknown)
                return true;
        return false;
    }

    // 26-connected components of the brute-force frontier cells.
    std::vector<std::set<std::size_t>> bruteComponents(const ExplorationMap &m)
    {
        const GridGeometry &g = m.geometry();
        std::vector<char> f(g.size(), 0), seen(g.size(), 0);
        for (std::size_t i = 0; i < g.size(); ++i)
            f[i] = bruteFlag(m, g.cellOfIndex(i));
        std::vector<std::set<std::size_t>> comps;
        for (std::size_t s = 0; s < g.size(); ++s)
        {
            if (!f[s] || seen[s])
                continue;
            std::set<std::size_t> comp;
            std::vector<std::size_t> stack{s};
            seen[s] = 1;
            while (!stack.empty())
            {
                const std::size_t i = stack.back();
                stack.pop_back();
                comp.insert(i);
                const Cell c = g.cellOfIndex(i);
                for (int dz = -1; dz <= 1; ++dz)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const Cell n = c + Cell(dx, dy, dz);
                            if (!g.inside(n))
                                continue;
                            const std::size_t j = g.index(n);
                            if (f[j] && !seen[j])
                            {
                                seen[j] = 1;
                                stack.push_back(j);
                            }
                        }
            }
            comps.push_back(std::move(comp));
        }
        return comps;
    }

    std::set<std::size_t> clusteredCells(const FrontierManager &fm)
    {
        std::set<std::size_t> s;
        for (const auto &c : fm.clusters())
            s.insert(c.cells.begin(), c.cells.end());
        return s;
    }

    void checkAgainstBruteForce(const ExplorationMap &m, const FrontierManager &fm, const char *when)
    {
        const GridGeometry &g = m.geometry();
        std::size_t n = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const bool want = bruteFlag(m, g.cellOfIndex(i));
            ASSERT_EQ(fm.isFrontier(i), want) << when << " cell " << g.cellOfIndex(i).transpose();
            n += want;
        }
        EXPECT_EQ(fm.frontierCells(), n) << when;
        // Clusters partition the big components; each cluster lies in one component.
        const auto comps = bruteComponents(m);
        std::map<std::size_t, int> compOf;
        for (std::size_t k = 0; k < comps.size(); ++k)
            for (std::size_t i : comps[k])
                compOf[i] = (int)k;
        std::set<std::size_t> want;
        for (const auto &c : comps)
            if ((int)c.size() >= fm.config().min_cluster_size)
                want.insert(c.begin(), c.end());
        std::size_t total = 0;
        std::set<int> ids;
        std::map<int, int> compOfGroup;
        for (const auto &c : fm.clusters())
        {
            EXPECT_TRUE(ids.insert(c.id).second) << when << ": duplicate id " << c.id;
            ASSERT_FALSE(c.cells.empty());
            total += c.cells.size();
            const int k = compOf.count(c.cells[0]) ? compOf[c.cells[0]] : -1;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            CellBox box;
            for (std::size_t i : c.cells)
            {
                ASSERT_TRUE(compOf.count(i)) << when << ": clustered cell is not a frontier cell";
                EXPECT_EQ(compOf[i], k) << when << ": cluster " << c.id << " spans two components";
                mean += g.center(g.cellOfIndex(i));
                box.extend(g.cellOfIndex(i));
            }
            mean /= (double)c.cells.size();
            EXPECT_LT((c.mean - mean).norm(), 1e-9) << when;
            EXPECT_EQ(c.box.min, box.min);
            EXPECT_EQ(c.box.max, box.max);
            EXPECT_EQ(fm.find(c.id), &c);
            // Pieces of one component share their group and vice versa.
            if (compOfGroup.count(c.group))
                EXPECT_EQ(compOfGroup[c.group], k) << when;
            compOfGroup[c.group] = k;
            // Samples are cluster cell centres, one per 0.3 m lattice box.
            std::set<std::tuple<long, long, long>> lattice;
            const std::set<std::size_t> own(c.cells.begin(), c.cells.end());
            for (const auto &s : c.samples)
            {
                EXPECT_TRUE(own.count(g.index(g.cellOf(s))));
                EXPECT_TRUE(lattice
                                .insert({(long)std::floor(s.x() / 0.3), (long)std::floor(s.y() / 0.3),
                                         (long)std::floor(s.z() / 0.3)})
                                .second);
            }
            std::set<std::tuple<long, long, long>> all;
            for (std::size_t i : c.cells)
            {
                const Eigen::Vector3d p = g.center(g.cellOfIndex(i));
                all.insert(
                    {(long)std::floor(p.x() / 0.3), (long)std::floor(p.y() / 0.3), (long)std::floor(p.z() / 0.3)});
            }
            EXPECT_EQ(lattice.size(), all.size());
        }
        const std::set<std::size_t> got = clusteredCells(fm);
        EXPECT_EQ(got.size(), total) << when << ": a cell is in two clusters";
        EXPECT_EQ(got, want) << when;
    }

    void checkViewpoints(const ExplorationMap &m, const FrontierManager &fm, double radius, int &withViewpoints)
    {
        for (int id : fm.added())
        {
            const FrontierCluster *c = fm.find(id);
            ASSERT_NE(c, nullptr);
            EXPECT_LE((int)c->viewpoints.size(), fm.config().max_viewpoints);
            withViewpoints += !c->viewpoints.empty();
            for (std::size_t k = 0; k < c->viewpoints.size(); ++k)
            {
                const Viewpoint &v = c->viewpoints[k];
                EXPECT_TRUE(m.sphereFree(v.position, radius + fm.config().vp_margin)) << v.position.transpose();
                EXPECT_EQ(v.gain, fm.visibleCount(v.position, v.yaw, c->samples));
                EXPECT_NEAR(v.yaw, FrontierManager::facingYaw(v.position, c->samples), 1e-12);
                EXPECT_GE(v.gain, 3);
                if (k > 0)
                    EXPECT_GE(c->viewpoints[k - 1].gain, v.gain) << "not sorted by gain";
            }
        }
    }

    MapUpdate everyKnownCell(const ExplorationMap &m)
    {
        MapUpdate u;
        const GridGeometry &g = m.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
            if (m.state(i) != Voxel::Unknown)
            {
                u.changed.push_back(i);
                u.box.extend(g.cellOfIndex(i));
            }
        return u;
    }

    // The room seen from the first three poses, with its frontier.
    struct SeenFromThreePoses
    {
        TruthGrid truth = roomTruth();
        ExplorationMap map{truth.geometry(), kBounds};
        DepthCamera cam{camConfig()};
        FrontierManager fm{map, cam, 0.2, frontierConfig()};
        SeenFromThreePoses()
        {
            for (int k = 0; k < 3; ++k)
                fm.update(map.integrate(cam.capture(truth, kPoses[k].p, kPoses[k].yaw)));
        }
        const FrontierCluster *lastWithViewpoints() const
        {
            const FrontierCluster *out = nullptr;
            for (const auto &c : fm.clusters())
                if (!c.viewpoints.empty())
                    out = &c;
            return out;
        }
    };
}  // namespace

TEST(FrontierManager, IncrementalMatchesBruteForceAndFromScratch)
{
    const TruthGrid truth = roomTruth();
    ExplorationMap map(truth.geometry(), kBounds);
    DepthCamera cam(camConfig());
    FrontierManager fm(map, cam, 0.2, frontierConfig());
    int withViewpoints = 0;
    std::size_t maxClusters = 0;
    std::set<int> everSeen;
    for (std::size_t k = 0; k < kPoses.size(); ++k)
    {
        fm.update(map.integrate(cam.capture(truth, kPoses[k].p, kPoses[k].yaw)));
        EXPECT_EQ(fm.updates(), k + 1);
        checkAgainstBruteForce(map, fm, ("after frame " + std::to_string(k)).c_str());
        checkViewpoints(map, fm, 0.2, withViewpoints);
        maxClusters = std::max(maxClusters, fm.clusters().size());
        // added/removed are consistent with the live clusters.
        for (int id : fm.added())
            EXPECT_NE(fm.find(id), nullptr);
        for (int id : fm.removed())
            EXPECT_EQ(fm.find(id), nullptr);
        // find() gives each live cluster itself, and nothing for every id no longer live.
        std::set<int> live;
        for (const FrontierCluster &c : fm.clusters())
        {
            EXPECT_EQ(fm.find(c.id), &c) << "cluster " << c.id << " after frame " << k;
            live.insert(c.id);
            everSeen.insert(c.id);
        }
        for (int id : everSeen)
            if (!live.count(id))
                EXPECT_EQ(fm.find(id), nullptr) << "cluster " << id << " after frame " << k;
        EXPECT_EQ(fm.find(-1), nullptr);
        EXPECT_EQ(fm.find(1 << 20), nullptr);
    }
    EXPECT_GE(maxClusters, 2u);
    EXPECT_GT(everSeen.size(), maxClusters);  // some clusters were remade
    EXPECT_GT(withViewpoints, 0);
    // From scratch: one update listing every known cell gives the same clustered cells.
    FrontierManager scratch(map, cam, 0.2, frontierConfig());
    scratch.update(everyKnownCell(map));
    checkAgainstBruteForce(map, scratch, "from scratch");
    EXPECT_EQ(clusteredCells(scratch), clusteredCells(fm));
    EXPECT_EQ(scratch.frontierCells(), fm.frontierCells());
    // An empty update changes nothing.
    const std::size_t n = fm.clusters().size();
    fm.update(MapUpdate());
    EXPECT_EQ(fm.clusters().size(), n);
    EXPECT_TRUE(fm.added().empty());
    EXPECT_TRUE(fm.removed().empty());
    // reset() forgets everything.
    fm.reset();
    EXPECT_TRUE(fm.clusters().empty());
    for (int id : everSeen)
        EXPECT_EQ(fm.find(id), nullptr);
    EXPECT_EQ(fm.frontierCells(), 0u);
    EXPECT_EQ(fm.updates(), 0u);
}

TEST(FrontierManager, SetUpdatesAndShrinkingComponents)
{
    // set()-driven updates: components growing, merging, shrinking below the minimum, vanishing.
    ExplorationMap map(GridGeometry::fromBox(kBounds, 0.1), kBounds);
    DepthCamera cam(camConfig());
    FrontierManager fm(map, cam, 0.2, frontierConfig());
    auto slab = [&](Cell lo, Cell hi, Voxel v)
    {
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                    map.set(Cell(x, y, z), v);
        fm.update(map.commit());
    };
    slab({5, 5, 5}, {12, 12, 8}, Voxel::Free);
    checkAgainstBruteForce(map, fm, "box");
    ASSERT_FALSE(fm.clusters().empty());
    slab({14, 5, 5}, {15, 6, 5}, Voxel::Free);  // small separate piece (< min size)
    checkAgainstBruteForce(map, fm, "small piece");
    slab({13, 5, 5}, {13, 6, 5}, Voxel::Free);  // joins it to the box
    checkAgainstBruteForce(map, fm, "merged");
    slab({5, 5, 5}, {12, 12, 8}, Voxel::Occupied);  // the box becomes solid
    checkAgainstBruteForce(map, fm, "box occupied");
    slab({4, 4, 4}, {16, 13, 9}, Voxel::Free);
    checkAgainstBruteForce(map, fm, "around");
    slab({0, 0, 0}, {39, 39, 19}, Voxel::Free);  // everything known: no frontier
    checkAgainstBruteForce(map, fm, "all known");
    EXPECT_TRUE(fm.clusters().empty());
    EXPECT_EQ(fm.frontierCells(), 0u);
}

TEST(FrontierManager, WideFrontierIsSplitAlongItsAxis)
{
    // A straight 6.4 m line of free cells (2 x 64) inside unknown: every cell is a frontier cell.
    const Box3 b{{0, 0, 0}, {8, 2, 1}};
    ExplorationMap map(GridGeometry::fromBox(b, 0.1), b);
    for (int x = 10; x < 74; ++x)
        for (int y = 10; y < 12; ++y)
            map.set(Cell(x, y, 5), Voxel::Free);
    const MapUpdate u = map.commit();
    DepthCamera cam(camConfig());
    for (double split : {2.0, 1.0, 0.6})
    {
        FrontierConfig cfg = frontierConfig();
        cfg.split_xy = split;
        FrontierManager fm(map, cam, 0.2, cfg);
        fm.update(u);
        checkAgainstBruteForce(map, fm, "line");
        // Hand count: 6.4 m (worst sample 3.15 m from the mean) halves into 3.2 m (1.55),
        // 1.6 m (0.75) and 0.8 m (0.35) pieces.
        const std::size_t want = split == 2.0 ? 2 : split == 1.0 ? 4 : 8;
        ASSERT_EQ(fm.clusters().size(), want) << "split_xy " << split;
        const int group = fm.clusters()[0].group;
        for (const auto &c : fm.clusters())
        {
            EXPECT_EQ(c.group, group);
            for (const auto &s : c.samples)
                EXPECT_LE((s - c.mean).head<2>().norm(), split + 1e-9);
            // Each piece is a contiguous run along x.
            std::set<int> xs;
            for (std::size_t i : c.cells)
                xs.insert(map.geometry().cellOfIndex(i).x());
            EXPECT_EQ((int)xs.size(), *xs.rbegin() - *xs.begin() + 1);
            EXPECT_EQ(c.cells.size(), 2 * xs.size());
            EXPECT_TRUE(c.viewpoints.empty());  // nothing around is known free: dormant
        }
    }
}

TEST(FrontierManager, MarkVisitedMakesOldClustersDormantOnly)
{
    SeenFromThreePoses w;
    FrontierManager &fm = w.fm;
    const FrontierCluster *target = w.lastWithViewpoints();
    ASSERT_NE(target, nullptr) << "no cluster with viewpoints";
    const int id = target->id;
    const Eigen::Vector3d p = target->viewpoints.front().position + Eigen::Vector3d(0.3, 0.2, 0.1);  // 0.37 m away
    const double yaw = FrontierManager::facingYaw(p, target->samples);
    ASSERT_GT(fm.visibleCount(p, yaw, target->samples), 0) << "the target is not in view from the test pose";
    // Fresh (born in the last updates): left alone.
    EXPECT_EQ(fm.markVisited(p, yaw, 10), 0);
    EXPECT_FALSE(fm.find(id)->viewpoints.empty());
    // Age everything by 10 empty updates; then a far point marks nothing, a near one marks it.
    for (int k = 0; k < 10; ++k)
        fm.update(MapUpdate());
    EXPECT_EQ(fm.markVisited(Eigen::Vector3d(-5, -5, -5), yaw, 10), 0);
    // Retired: a viewpoint within 0.5 m and a sample in view.
    std::map<int, bool> retire;
    for (const auto &c : fm.clusters())
    {
        bool n = false;
        for (const auto &v : c.viewpoints)
            n = n || (v.position - p).norm() < 0.5;
        retire[c.id] = n && fm.visibleCount(p, yaw, c.samples) > 0;
    }
    int expected = 0;
    for (const auto &kv : retire)
        expected += kv.second;
    EXPECT_GE(expected, 1);
    EXPECT_EQ(fm.markVisited(p, yaw, 10), expected);
    EXPECT_TRUE(fm.find(id)->viewpoints.empty());
    for (const auto &c : fm.clusters())
        EXPECT_EQ(c.viewpoints.empty(), retire[c.id] || c.viewpoints.empty());
    // Already dormant: not counted again.
    EXPECT_EQ(fm.markVisited(p, yaw, 10), 0);
    // A cluster younger than minAge is not marked even next to its viewpoint.
    for (const auto &c : fm.clusters())
        if (!c.viewpoints.empty())
        {
            const Eigen::Vector3d q = c.viewpoints.front().position;
            const int cid = c.id;
            EXPECT_EQ(fm.markVisited(q, c.viewpoints.front().yaw, 100), 0);
            EXPECT_FALSE(fm.find(cid)->viewpoints.empty());
            break;
        }
}

TEST(FrontierManager, MarkVisitedKeepsClustersTheCameraDidNotFace)
{
    SeenFromThreePoses w;
    FrontierManager &fm = w.fm;
    for (int k = 0; k < 10; ++k)
        fm.update(MapUpdate());
    const FrontierCluster *target = w.lastWithViewpoints();
    ASSERT_NE(target, nullptr) << "no cluster with viewpoints";
    const int id = target->id;
    const Eigen::Vector3d p = target->viewpoints.front().position;
    const double facing = FrontierManager::facingYaw(p, target->samples);
    // Arrived at its viewpoint but facing away from it: no sample in view, so it stays a target.
    const double away = facing + M_PI;
    ASSERT_EQ(fm.visibleCount(p, away, target->samples), 0) << "the camera's field of view covers the back";
    fm.markVisited(p, away, 10);
    ASSERT_NE(fm.find(id), nullptr);
    EXPECT_FALSE(fm.find(id)->viewpoints.empty());
    // Facing it from the same spot: retired.
    ASSERT_GT(fm.visibleCount(p, facing, target->samples), 0);
    EXPECT_GE(fm.markVisited(p, facing, 10), 1);
    EXPECT_TRUE(fm.find(id)->viewpoints.empty());
}

TEST(FrontierManager, ViewpointsFromBelowWhenNothingLevelWithTheFrontierIsKnown)
{
    // Known free from the floor to z = 2.2 over the whole map, unknown above: the frontier is
    // the top layer, and no sphere level with it is known free (the cells above are unknown).
    const Box3 b{{0, 0, 0}, {4, 4, 4}};
    ExplorationMap map(GridGeometry::fromBox(b, 0.1), b);
    for (int z = 0; z < 22; ++z)
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 40; ++x)
                map.set(Cell(x, y, z), Voxel::Free);
    const MapUpdate u = map.commit();
    DepthCamera cam(camConfig());
    for (int levels : {0, 3})
    {
        FrontierConfig cfg = frontierConfig();
        cfg.vp_extra_levels = levels;
        FrontierManager fm(map, cam, 0.2, cfg);
        fm.update(u);
        checkAgainstBruteForce(map, fm, "slab");
        ASSERT_FALSE(fm.clusters().empty());
        for (const auto &c : fm.clusters())
        {
            EXPECT_NEAR(c.mean.z(), 2.15, 1e-9);
            if (levels == 0)
            {
                EXPECT_TRUE(c.viewpoints.empty()) << "cluster " << c.id;
                continue;
            }
            ASSERT_FALSE(c.viewpoints.empty()) << "cluster " << c.id;
            for (const auto &v : c.viewpoints)
            {
                // Looked at from a level below, within the FoV, from known free space.
                EXPECT_LT(v.position.z(), c.mean.z() - 0.5);
                EXPECT_TRUE(map.sphereFree(v.position, 0.2 + cfg.vp_margin));
                EXPECT_GE(v.gain, 3);
            }
        }
    }
}

TEST(Blacklist, ContainsWithinRadiusOnly)
{
    Blacklist b(0.3);
    EXPECT_FALSE(b.contains(Eigen::Vector3d::Zero()));
    b.add(Eigen::Vector3d(1, 1, 1));
    EXPECT_EQ(b.size(), 1u);
    EXPECT_TRUE(b.contains(Eigen::Vector3d(1, 1, 1)));
    EXPECT_TRUE(b.contains(Eigen::Vector3d(1.29, 1, 1)));
    EXPECT_TRUE(b.contains(Eigen::Vector3d(1.17, 1.17, 1.17)));  // 0.294 away
    EXPECT_FALSE(b.contains(Eigen::Vector3d(1.31, 1, 1)));
    EXPECT_FALSE(b.contains(Eigen::Vector3d(1.18, 1.18, 1.18)));  // 0.312 away
    b.add(Eigen::Vector3d(3, 0, 0), 1.0);
    EXPECT_TRUE(b.contains(Eigen::Vector3d(3, 0.99, 0)));
    EXPECT_FALSE(b.contains(Eigen::Vector3d(3, 1.01, 0)));
    EXPECT_FALSE(b.contains(Eigen::Vector3d(1, 1, 1.5)));
    b.clear();
    EXPECT_EQ(b.size(), 0u);
    EXPECT_FALSE(b.contains(Eigen::Vector3d(1, 1, 1)));
}

TEST(FrontierManager, ClusterWithViewpointNearFindsTheFirstClusterOfferingOne)
{
    SeenFromThreePoses w;
    FrontierManager &fm = w.fm;
    int withViewpoints = 0;
    for (const auto &c : fm.clusters())
    {
        if (c.viewpoints.empty())
            continue;
        ++withViewpoints;
        const Eigen::Vector3d vp = c.viewpoints.back().position;
        const FrontierCluster *f = fm.clusterWithViewpointNear(vp + Eigen::Vector3d(0.2, 0, 0), 0.3);
        ASSERT_NE(f, nullptr);
        // The first cluster in clusters() order with a viewpoint that close: c or one before it.
        EXPECT_LE(f - fm.clusters().data(), &c - fm.clusters().data());
        bool close = false;
        for (const auto &v : f->viewpoints)
            close = close || (v.position - vp).norm() < 0.3 + 0.2 + 1e-9;
        EXPECT_TRUE(close);
    }
    EXPECT_GE(withViewpoints, 1);
    EXPECT_EQ(fm.clusterWithViewpointNear(Eigen::Vector3d(-20, -20, -20), 1.0), nullptr);
}

// The viewpoint candidates of a cluster are judged on the worker threads: the clusters and their
// viewpoints (order, position, heading, gain) are those the caller's thread alone computes.
TEST(FrontierManager, ViewpointsAreTheSameOnTwoThreads)
{
    const TruthGrid truth = roomTruth();
    ExplorationMap map(truth.geometry(), kBounds);
    DepthCamera cam(camConfig());
    FrontierManager alone(map, cam, 0.2, frontierConfig()), pooled(map, cam, 0.2, frontierConfig());
    WorkerPool pool(2);
    pooled.setWorkers(&pool);
    std::size_t compared = 0;
    for (std::size_t k = 0; k < kPoses.size(); ++k)
    {
        const MapUpdate &u = map.integrate(cam.capture(truth, kPoses[k].p, kPoses[k].yaw));
        alone.update(u);
        pooled.update(u);
        ASSERT_EQ(alone.clusters().size(), pooled.clusters().size()) << "frame " << k;
        for (std::size_t i = 0; i < alone.clusters().size(); ++i)
        {
            const FrontierCluster &a = alone.clusters()[i], &b = pooled.clusters()[i];
            EXPECT_EQ(a.id, b.id);
            ASSERT_EQ(a.viewpoints.size(), b.viewpoints.size()) << "frame " << k << ", cluster " << a.id;
            for (std::size_t v = 0; v < a.viewpoints.size(); ++v)
            {
                EXPECT_EQ(a.viewpoints[v].position, b.viewpoints[v].position);
                EXPECT_EQ(a.viewpoints[v].yaw, b.viewpoints[v].yaw);
                EXPECT_EQ(a.viewpoints[v].gain, b.viewpoints[v].gain);
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 50u);
}
