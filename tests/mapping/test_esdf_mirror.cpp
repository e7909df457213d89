/* Unit tests of mapping/OctomapMirror (occupied mirror, .bt round trip, atomic write) and
   mapping/Esdf (distances against brute force, incremental updates against a fresh field). */
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/mapping/OctomapMirror.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

using namespace ompl_scope;

namespace
{
    GridGeometry grid(const Box3 &b)
    {
        return GridGeometry::fromBox(b, 0.1);
    }

    DepthFrame randomFrame(std::mt19937 &rng, const GridGeometry &g, int rays)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const Box3 b = g.bounds();
        DepthFrame f;
        f.origin = b.min + Eigen::Vector3d(0.3 + (b.max.x() - b.min.x() - 0.6) * u(rng),
                                           0.3 + (b.max.y() - b.min.y() - 0.6) * u(rng),
                                           0.3 + (b.max.z() - b.min.z() - 0.6) * u(rng));
        for (int i = 0; i < rays; ++i)
        {
            const Eigen::Vector3d e = b.min + (b.max - b.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
            f.ends.push_back(e.cast<float>());
            f.hit.push_back(u(rng) < 0.6 ? 1 : 0);
        }
        return f;
    }

    octomap::point3d pt(const Eigen::Vector3d &p)
    {
        return octomap::point3d((float)p.x(), (float)p.y(), (float)p.z());
    }

    std::string tmpDir()
    {
        const std::string d =
            std::string(OMPL_SCOPE_BINARY_DIR) + "/test_esdf_mirror_tmp." + std::to_string(::getpid());
        std::string cmd = "mkdir -p '" + d + "'";
        EXPECT_EQ(std::system(cmd.c_str()), 0);
        return d;
    }

    bool exists(const std::string &p)
    {
        return std::ifstream(p).good();
    }

    // Brute-force distance (m) from c's centre to the nearest non-free grid cell centre, clamped.
    double bruteDistance(const ExplorationMap &m, const Cell &c, double maxDist)
    {
        const GridGeometry &g = m.geometry();
        if (m.state(c) != Voxel::Free)
            return 0.0;
        const int w = (int)std::ceil(maxDist / g.res) + 1;
        double best2 = 1e18;
        for (int z = -w; z <= w; ++z)
            for (int y = -w; y <= w; ++y)
                for (int x = -w; x <= w; ++x)
                {
                    const Cell q = c + Cell(x, y, z);
                    if (g.inside(q) && m.state(q) != Voxel::Free)
                        best2 = std::min(best2, (double)(x * x + y * y + z * z));
                }
        return std::min(std::sqrt(best2) * g.res, maxDist);
    }

    void expectEsdfMatches(const ExplorationMap &m, const Esdf &e, const char *what)
    {
        const GridGeometry &g = m.geometry();
        int mismatches = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Cell c = g.cellOfIndex(i);
            const double want = bruteDistance(m, c, e.maxDistance());
            if (std::abs(e.distance(c) - want) > 1e-4 && ++mismatches <= 5)
                ADD_FAILURE() << what << ": cell " << c.transpose() << " esdf " << e.distance(c) << " brute " << want;
        }
        EXPECT_EQ(mismatches, 0) << what;
    }

    // A free box of cells inside an otherwise unknown map.
    void setFreeBox(ExplorationMap &m, const Cell &lo, const Cell &hi, Voxel v = Voxel::Free)
    {
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                    m.set(Cell(x, y, z), v);
    }
}  // namespace

TEST(OctomapMirror, EveryOccupiedCellIsOccupiedInTheTree)
{
    const Box3 b{{-1, -1, 0}, {3, 3, 2}};
    ExplorationMap m(grid(b), b);
    OctomapMirror mirror(m);
    const GridGeometry &g = m.geometry();
    std::mt19937 rng(21);
    std::size_t rev = mirror.revision();
    for (int f = 0; f < 10; ++f)
    {
        mirror.apply(m.integrate(randomFrame(rng, g, 80)));
        EXPECT_GT(mirror.revision(), rev);
        rev = mirror.revision();
    }
    std::size_t occ = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
    {
        const octomap::OcTreeNode *n = mirror.tree()->search(pt(g.center(g.cellOfIndex(i))));
        if (m.state(i) == Voxel::Occupied)
        {
            ++occ;
            ASSERT_NE(n, nullptr) << i;
            EXPECT_TRUE(mirror.tree()->isNodeOccupied(n));
        }
        else
            EXPECT_TRUE(n == nullptr || !mirror.tree()->isNodeOccupied(n)) << i;
    }
    EXPECT_GT(occ, 200u);
    // An update with no newly occupied cell leaves the revision alone.
    MapUpdate none;
    mirror.apply(none);
    EXPECT_EQ(mirror.revision(), rev);
    mirror.reset();
    EXPECT_EQ(mirror.tree()->size(), 0u);
    EXPECT_GT(mirror.revision(), rev);
}

TEST(OctomapMirror, IncrementalInnerNodesEqualAWholeTreeUpdate)
{
    // apply() refreshes only the inner nodes above new leaves; after every frame the tree must
    // equal, node for node (inner ones included), one given the same leaves and a whole-tree
    // updateInnerOccupancy(), which is what FCL's traversal reads.
    const Box3 b{{-1.05, -1, 0}, {3, 3, 2}};
    ExplorationMap m(grid(b), b);
    OctomapMirror mirror(m);
    const GridGeometry &g = m.geometry();
    octomap::OcTree ref(g.res);
    std::mt19937 rng(5);
    for (int f = 0; f < 12; ++f)
    {
        const MapUpdate &u = m.integrate(randomFrame(rng, g, 60));
        mirror.apply(u);
        for (std::size_t i : u.changed)
            if (m.state(i) == Voxel::Occupied)
                ref.setNodeValue(pt(g.center(g.cellOfIndex(i)) - mirror.offset()), ref.getClampingThresMaxLog(), true);
        ref.updateInnerOccupancy();
        const octomap::OcTree &t = *mirror.tree();
        ASSERT_EQ(t.size(), ref.size()) << "frame " << f;
        auto a = t.begin_tree(), e = t.end_tree();
        auto r = ref.begin_tree();
        std::size_t inner = 0;
        for (; a != e; ++a, ++r)
        {
            ASSERT_EQ(a.getKey(), r.getKey());
            ASSERT_EQ(a.getDepth(), r.getDepth());
            ASSERT_EQ(a->getLogOdds(), r->getLogOdds()) << "frame " << f << " depth " << a.getDepth();
            inner += a.isLeaf() ? 0 : 1;
        }
        EXPECT_GT(inner, 16u);
    }
}

TEST(OctomapMirror, WriteBinaryRoundTripsFreeOccupiedUnknown)
{
    const Box3 b{{-1, -1, 0}, {3, 3, 2}};
    ExplorationMap m(grid(b), b);
    OctomapMirror mirror(m);
    const GridGeometry &g = m.geometry();
    std::mt19937 rng(22);
    for (int f = 0; f < 8; ++f)
        mirror.apply(m.integrate(randomFrame(rng, g, 100)));
    // A solid free block too, so the writer's pruning is exercised.
    setFreeBox(m, Cell(0, 0, 0), Cell(7, 7, 7));
    mirror.apply(m.commit());
    const std::string dir = tmpDir(), path = dir + "/map.bt";
    mirror.writeBinary(path);
    ASSERT_TRUE(exists(path));
    EXPECT_FALSE(exists(path + ".tmp." + std::to_string(::getpid())));
    octomap::OcTree t(0.1);
    ASSERT_TRUE(t.readBinary(path));
    EXPECT_NEAR(t.getResolution(), 0.1, 1e-9);
    std::size_t counts[3] = {0, 0, 0};
    for (std::size_t i = 0; i < g.size(); ++i)
    {
        const octomap::OcTreeNode *n = t.search(pt(g.center(g.cellOfIndex(i))));
        const Voxel v = m.state(i);
        ++counts[(int)v];
        if (v == Voxel::Unknown)
            ASSERT_EQ(n, nullptr) << i;
        else
        {
            ASSERT_NE(n, nullptr) << i;
            ASSERT_EQ(t.isNodeOccupied(n), v == Voxel::Occupied) << i;
        }
    }
    EXPECT_GT(counts[0], 1000u);
    EXPECT_GT(counts[1], 1000u);
    EXPECT_GT(counts[2], 100u);
    std::remove(path.c_str());
    ::rmdir(dir.c_str());
}

TEST(OctomapMirror, FailedWriteThrowsAndLeavesNoFile)
{
    const Box3 b{{0, 0, 0}, {2, 2, 1}};
    ExplorationMap m(grid(b), b);
    OctomapMirror mirror(m);
    std::mt19937 rng(23);
    mirror.apply(m.integrate(randomFrame(rng, m.geometry(), 50)));
    const std::string path = std::string(OMPL_SCOPE_BINARY_DIR) + "/no_such_dir_for_test_esdf_mirror/map.bt";
    EXPECT_THROW(mirror.writeBinary(path), std::runtime_error);
    EXPECT_FALSE(exists(path));
    EXPECT_FALSE(exists(path + ".tmp." + std::to_string(::getpid())));
    // A write over an existing file replaces it completely.
    const std::string dir = tmpDir(), good = dir + "/map.bt";
    {
        std::ofstream(good) << "old contents";
    }
    mirror.writeBinary(good);
    octomap::OcTree t(0.1);
    EXPECT_TRUE(t.readBinary(good));
    std::remove(good.c_str());
    ::rmdir(dir.c_str());
}

TEST(Esdf, FreeBoxInsideUnknownMatchesBruteForce)
{
    const Box3 b{{0, 0, 0}, {3, 3, 2}};
    ExplorationMap m(grid(b), b);
    setFreeBox(m, Cell(6, 6, 4), Cell(23, 23, 15));
    m.commit();
    Esdf e(m, 0.5);
    EXPECT_EQ(e.maxDistance(), 0.5);
    expectEsdfMatches(m, e, "fresh");
    // Hand values: a face cell is 0.1 from the unknown, the centre saturates; outside reads 0.
    EXPECT_NEAR(e.distance(Cell(6, 15, 10)), 0.1, 1e-6);
    EXPECT_NEAR(e.distance(Cell(8, 15, 10)), 0.3, 1e-6);
    EXPECT_NEAR(e.distance(Cell(15, 15, 10)), 0.5, 1e-6);
    EXPECT_EQ(e.distance(Cell(2, 2, 2)), 0.0);
    EXPECT_EQ(e.distance(Cell(-1, 15, 10)), 0.0);
    EXPECT_NEAR(e.distanceAt(m.geometry().center(Cell(8, 15, 10))), 0.3, 1e-6);
    // An occupied cell in the middle.
    m.set(Cell(15, 15, 10), Voxel::Occupied);
    e.update(m.commit());
    EXPECT_NEAR(e.distance(Cell(15, 15, 10)), 0.0, 1e-9);
    EXPECT_NEAR(e.distance(Cell(17, 16, 10)), std::sqrt(5.0) * 0.1, 1e-5);
    expectEsdfMatches(m, e, "after one occupied cell");
}

TEST(Esdf, IncrementalUpdatesEqualAFreshField)
{
    const Box3 b{{0, 0, 0}, {3, 3, 2}};
    ExplorationMap m(grid(b), b);
    setFreeBox(m, Cell(5, 5, 3), Cell(14, 14, 12));
    m.commit();
    Esdf e(m, 0.6);
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int step = 0; step < 8; ++step)
    {
        // Grow the free region (unknown -> free), drop some obstacles and free some back.
        const Cell lo(int(u(rng) * 20), int(u(rng) * 20), int(u(rng) * 10));
        setFreeBox(m, lo, lo + Cell(8, 8, 7));
        for (int k = 0; k < 30; ++k)
        {
            const Cell c(int(u(rng) * 30), int(u(rng) * 30), int(u(rng) * 20));
            const double x = u(rng);
            m.set(c, x < 0.5 ? Voxel::Occupied : x < 0.7 ? Voxel::Unknown : Voxel::Free);
        }
        const MapUpdate &upd = m.commit();
        e.update(upd);
        if (!upd.box.empty())
        {
            EXPECT_TRUE(e.changedBox().contains(upd.box.min));
            EXPECT_TRUE(e.changedBox().contains(upd.box.max));
        }
        expectEsdfMatches(m, e, ("incremental step " + std::to_string(step)).c_str());
    }
    // A ray-integrated update as the simulator makes them.
    e.update(m.integrate(randomFrame(rng, m.geometry(), 120)));
    expectEsdfMatches(m, e, "after integrate");
    Esdf fresh(m, 0.6);
    const GridGeometry &g = m.geometry();
    for (std::size_t i = 0; i < g.size(); ++i)
        ASSERT_NEAR(e.distance(g.cellOfIndex(i)), fresh.distance(g.cellOfIndex(i)), 1e-5) << i;
    // reset() rebuilds from the current map.
    e.reset();
    expectEsdfMatches(m, e, "after reset");
}
