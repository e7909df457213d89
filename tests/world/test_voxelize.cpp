/* Tests of the truth grid: voxelisation, dilation, ray-proofness, reachable free volume. */
#include "ompl_scope/world/Loaders.h"
#include "ompl_scope/world/Observability.h"
#include "ompl_scope/world/Scene.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

using namespace ompl_scope;

namespace
{
    const double kInf = std::numeric_limits<double>::infinity();

    std::string mapPath(const std::string &name)
    {
        const std::string p = std::string(OMPL_SCOPE_SOURCE_DIR) + "/../shared/maps/" + name;
        EXPECT_TRUE(std::filesystem::exists(p)) << "shared map missing: " << p;
        return p;
    }

    /** Amanatides-Woo 3-D DDA: ray parameter at which the ray p + t d (|d| = 1) enters the
        first occupied cell, or inf when none within [0, range]. */
    double ddaFirstHit(const TruthGrid &grid, const Eigen::Vector3d &p, const Eigen::Vector3d &d, double range)
    {
        const GridGeometry &g = grid.geometry();
        Cell c = g.cellOf(p);
        Cell step;
        Eigen::Vector3d tMax, tDelta;
        for (int a = 0; a < 3; ++a)
        {
            step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
            const double bound = g.origin[a] + g.res * (c[a] + (d[a] > 0 ? 1 : 0));
            tMax[a] = step[a] ? (bound - p[a]) / d[a] : kInf;
            tDelta[a] = step[a] ? g.res / std::abs(d[a]) : kInf;
        }
        double t = 0.0;
        while (t <= range)
        {
            if (grid.occupied(c))
                return t;
            int a = 0;
            tMax.minCoeff(&a);
            t = tMax[a];
            c[a] += step[a];
            tMax[a] += tDelta[a];
        }
        return kInf;
    }

    /** n nearly uniform unit directions (Fibonacci sphere). */
    std::vector<Eigen::Vector3d> sphereDirections(int n)
    {
        std::vector<Eigen::Vector3d> dirs;
        const double golden = M_PI * (3.0 - std::sqrt(5.0));
        for (int i = 0; i < n; ++i)
        {
            const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
            dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
        }
        return dirs;
    }

    TriangleMesh worldMesh(const std::string &stem)
    {
        TriangleMesh m = loadStl(mapPath(stem + ".stl"));
        const SceneTransform tf = loadEpeeTransform(mapPath(stem + ".yaml"));
        for (auto &v : m.vertices)
            v = tf.toWorld(v);
        return m;
    }

    /** Exact first hit of a ray with a mesh (Moeller-Trumbore), inf when none. */
    double exactFirstHit(const TriangleMesh &m, const Eigen::Vector3d &p, const Eigen::Vector3d &d)
    {
        double best = kInf;
        for (const auto &t : m.triangles)
        {
            const Eigen::Vector3d a = m.vertices[t[0]], e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
            const Eigen::Vector3d h = d.cross(e2);
            const double det = e1.dot(h);
            if (std::abs(det) < 1e-12)
                continue;
            const Eigen::Vector3d s = p - a;
            const double u = s.dot(h) / det;
            const Eigen::Vector3d q = s.cross(e1);
            const double v = d.dot(q) / det, tt = e2.dot(q) / det;
            if (u >= 0 && v >= 0 && u + v <= 1 && tt >= 0)
                best = std::min(best, tt);
        }
        return best;
    }

    Box3 box(double x0, double y0, double z0, double x1, double y1, double z1)
    {
        return Box3{Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
    }
}  // namespace

TEST(Voxelize, BoxMeshMarksItsShell)
{
    // An unaligned box (shell of cells 0..4) and one whose faces lie on cell boundaries: those
    // faces go to the cells inside the solid, so the box [0.1, 0.5] gives the shell of cells 1..4.
    struct Case
    {
        double lo, hi;
        int c0, c1;
        std::size_t count;
    };
    for (const Case &k : {Case{0.05, 0.45, 0, 4, 98}, Case{0.1, 0.5, 1, 4, 56}})
    {
        TriangleMesh m;
        m.addBox(Eigen::Vector3d::Constant(k.lo), Eigen::Vector3d::Constant(k.hi));
        EXPECT_EQ(m.triangles.size(), 12u);
        TruthGrid grid(GridGeometry::fromBox(box(0, 0, 0, 0.8, 0.8, 0.8), 0.1));
        voxelizeMesh(m, grid);
        EXPECT_EQ(grid.countOccupied(), k.count);  // n^3 - (n-2)^3
        for (std::size_t i = 0; i < grid.data().size(); ++i)
        {
            const Cell c = grid.geometry().cellOfIndex(i);
            const bool in = (c.array() >= k.c0).all() && (c.array() <= k.c1).all();
            const bool face = (c.array() == k.c0).any() || (c.array() == k.c1).any();
            EXPECT_EQ(grid.occupied(c), in && face) << c.transpose();
        }
    }
    TriangleMesh two;
    two.addBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
    two.append(two);
    EXPECT_EQ(two.triangles.size(), 24u);
    EXPECT_EQ(two.triangles[12], two.triangles[0] + Eigen::Vector3i::Constant(8));
}

TEST(Voxelize, DilateAndPoints)
{
    TruthGrid grid(GridGeometry::fromBox(box(0, 0, 0, 1, 1, 1), 0.1));
    voxelizePoints({Eigen::Vector3d(0.55, 0.55, 0.55), Eigen::Vector3d(5, 5, 5)}, grid);  // 2nd is outside
    EXPECT_EQ(grid.countOccupied(), 1u);
    EXPECT_TRUE(grid.occupiedAt(Eigen::Vector3d(0.5, 0.5, 0.5)));
    TruthGrid g2 = grid;
    grid.dilate(1);
    EXPECT_EQ(grid.countOccupied(), 27u);
    g2.dilate(2);
    EXPECT_EQ(g2.countOccupied(), 125u);
    TruthGrid corner(grid.geometry());
    corner.setOccupied(Cell(0, 0, 9));
    corner.dilate(1);
    EXPECT_EQ(corner.countOccupied(), 8u);  // clipped at the grid's faces
    EXPECT_TRUE(corner.occupied(Cell(1, 1, 8)));
}

TEST(Voxelize, ThinWallsStopEveryRay)
{
    // Zero-thickness walls, oblique and grid-aligned (on a cell boundary, and a 45 degree wall
    // through cell corners like the office's y = x + 0.5): no DDA segment across one may slip through.
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> walls = {
        {Eigen::Vector3d(1, 0.7, 0.3), Eigen::Vector3d(0.013, -0.02, 0.007)},
        {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0)},
        {Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(0, 0.5, 0)},
        {Eigen::Vector3d(0.2, 0.1, 1), Eigen::Vector3d(0, 0, 0.3)}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.2, 1.2), off(0.05, 1.0);
    for (const auto &w : walls)
    {
        const Eigen::Vector3d n = w.first.normalized();
        const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
        TriangleMesh m;
        for (const auto &c : {Eigen::Vector2d(-1.5, -1.5), Eigen::Vector2d(1.5, -1.5), Eigen::Vector2d(1.5, 1.5),
                              Eigen::Vector2d(-1.5, 1.5)})
            m.vertices.push_back(w.second + c.x() * e1 + c.y() * e2);
        m.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
        TruthGrid grid(GridGeometry::fromBox(box(-2, -2, -2, 2, 2, 2), 0.1));
        voxelizeMesh(m, grid);
        int leaks = 0;
        for (int i = 0; i < 20000; ++i)
        {
            const double s = (i % 2) ? 1.0 : -1.0;  // both directions through the wall
            const Eigen::Vector3d a = w.second + u(rng) * e1 + u(rng) * e2 + s * off(rng) * n;
            const Eigen::Vector3d b = w.second + u(rng) * e1 + u(rng) * e2 - s * off(rng) * n;
            const double len = (b - a).norm();
            leaks += ddaFirstHit(grid, a, (b - a) / len, len) > len;
        }
        EXPECT_EQ(leaks, 0) << "wall normal " << n.transpose();
    }
}

TEST(Voxelize, SharedMeshesConservative)
{
    for (const std::string stem : {"complex_office", "octa_maze"})
    {
        SCOPED_TRACE(stem);
        const TriangleMesh m = worldMesh(stem);
        TruthGrid grid(GridGeometry::fromBox(box(-20, -20, -1, 20, 20, 3), 0.1));
        voxelizeMesh(m, grid);
        // The floor top (z = 0; a 0.2 m step under the maze start) lies on a cell boundary and goes
        // to the cell below it, inside the slab: looking down, the first occupied cell starts there.
        const Eigen::Vector3d start =
            stem == "complex_office" ? Eigen::Vector3d(0.5, -0.5, 1.0) : Eigen::Vector3d(0, 0, 1);
        EXPECT_FALSE(grid.occupiedAt(start));
        EXPECT_NEAR(ddaFirstHit(grid, start, -Eigen::Vector3d::UnitZ(), 5.0), stem == "complex_office" ? 1.0 : 0.8,
                    1e-9);
        EXPECT_TRUE(grid.occupiedAt(Eigen::Vector3d(start.x(), start.y(), -0.45)));  // slab bottom

        // Every ray's DDA stops no later than its exact hit on the mesh (up to 1 mm: the
        // 10 um nudge of faces lying on cell boundaries into the solid's cell).
        int late = 0, hits = 0;
        for (const Eigen::Vector3d &d : sphereDirections(2000))
        {
            const double exact = exactFirstHit(m, start, d);
            const double dda = ddaFirstHit(grid, start, d, std::min(exact, 50.0) + 1e-3);
            hits += std::isfinite(exact);
            if (std::isfinite(exact) && !(dda <= exact + 1e-3))
            {
                ++late;
                const Eigen::Vector3d q = start + exact * d;
                std::printf("late ray %.4f %.4f %.4f exact %.4f at %.4f %.4f %.4f dda %.4f\n", d.x(), d.y(), d.z(),
                            exact, q.x(), q.y(), q.z(), dda);
            }
        }
        EXPECT_GT(hits, 1000);  // no ceiling: rays up leave
        EXPECT_EQ(late, 0);

        // The building is closed: nothing reachable from the start lies outside its walls.
        const double half = stem == "complex_office" ? 15.5 : 17.5;
        const double all = reachableFreeVolume(grid, grid.geometry().bounds(), start, 0.0);
        const double inside = reachableFreeVolume(grid, box(-half, -half, -1, half, half, 3), start, 0.0);
        const double task =
            reachableFreeVolume(grid, box(-half + 0.5, -half + 0.5, 0, half - 0.5, half - 0.5, 2), start, 0.0);
        std::printf("[ volume ] %s reachable free: %.1f m^3 (task box %.1f m^3, clearance 0.2: %.1f)\n", stem.c_str(),
                    all, task,
                    reachableFreeVolume(grid, box(-half + 0.5, -half + 0.5, 0, half - 0.5, half - 0.5, 2), start, 0.2));
        EXPECT_DOUBLE_EQ(all, inside);
        EXPECT_GT(task, 0.7 * std::pow(2 * half - 1, 2) * 2);  // walls and their surface cells take the rest
    }
}

TEST(Voxelize, DarpaTunnelHasNoLeakAfterDilation)
{
    const std::vector<Eigen::Vector3d> pts = loadPcd(mapPath("darpa_tunnel.pcd"));
    TruthGrid grid(GridGeometry::fromBox(box(-25, -4, -1, 20, 20, 3), 0.1));
    voxelizePoints(pts, grid);
    const Eigen::Vector3d start(0, 0, 1);
    const Box3 task = box(-23, -3, -1, 19, 17, 3);
    // Rays (5 m) that leave the box through its x or y faces (xy = true: through a tunnel wall)
    // or through its z faces (the map's z range: through the floor or ceiling) without a hit.
    auto escapes = [&](const TruthGrid &g, bool xy)
    {
        int n = 0;
        for (const Eigen::Vector3d &d : sphereDirections(10000))
        {
            double exit = kInf;  // ray parameter at which the ray leaves the box (slab method)
            int axis = -1;
            for (int a = 0; a < 3; ++a)
            {
                const double t = d[a] != 0 ? ((d[a] > 0 ? task.max[a] : task.min[a]) - start[a]) / d[a] : kInf;
                if (t < exit)
                    exit = t, axis = a;
            }
            const double range = 5.0;
            n += (axis < 2) == xy && exit < range && ddaFirstHit(g, start, d, range) > exit;
        }
        return n;
    };
    std::printf(
        "[ tunnel ] %zu points, %zu voxels; rays escaping before dilation: %d through walls, %d through "
        "floor/ceiling\n",
        pts.size(), grid.countOccupied(), escapes(grid, true), escapes(grid, false));
    grid.dilate(1);
    EXPECT_EQ(escapes(grid, true), 0);
    // Not asserted: a gap in the cloud's floor ~0.2 m beside the start's foot lets near-vertical rays out.
    std::printf("[ tunnel ] after dilation by 1: %d rays escape through the floor/ceiling\n", escapes(grid, false));
    EXPECT_FALSE(grid.occupiedAt(start));
    // Not asserted: the free space 6-connected to the start is not confined to the tunnel (the
    // cloud has openings, e.g. the floor gap above), so it is no coverage ceiling for the tunnel.
    const double all = reachableFreeVolume(grid, grid.geometry().bounds(), start, 0.0);
    const double inTask = reachableFreeVolume(grid, task, start, 0.0);
    std::printf("[ tunnel ] reachable free volume %.1f m^3, of which in the task box %.1f m^3\n", all, inTask);
    EXPECT_GT(inTask, 100.0);
}

TEST(Voxelize, ReachableFreeVolume)
{
    // A 2 m closed room (outer cell layer occupied) split by a wall at x-cell 10 with a one-cell hole.
    TruthGrid grid(GridGeometry::fromBox(box(0, 0, 0, 2, 2, 2), 0.1));
    for (std::size_t i = 0; i < grid.data().size(); ++i)
    {
        const Cell c = grid.geometry().cellOfIndex(i);
        if ((c.array() == 0).any() || (c.array() == 19).any() || (c.x() == 10 && !(c.y() == 10 && c.z() == 10)))
            grid.setOccupied(c);
    }
    const Eigen::Vector3d left(0.5, 0.5, 0.5);
    const Box3 all = grid.geometry().bounds();
    EXPECT_NEAR(reachableFreeVolume(grid, all, left, 0.0), (17 * 18 * 18 + 1) * 1e-3, 1e-9);
    // Left room x-cells 1..9, right 11..18, plus the hole. Clearance 0.1 = one cell: the wall's
    // neighbours at exactly 0.1 still qualify.
    EXPECT_NEAR(reachableFreeVolume(grid, all, left, 0.1), (17 * 18 * 18 + 1) * 1e-3, 1e-9);
    // 0.15 blocks the wall's face and edge neighbours, and the hole: the left room only, 7x16x16.
    EXPECT_NEAR(reachableFreeVolume(grid, all, left, 0.15), 7 * 16 * 16 * 1e-3, 1e-9);
    // Counting only inside a box: cells whose centre is in x < 0.5 (cells 1..4).
    EXPECT_NEAR(reachableFreeVolume(grid, box(0, 0, 0, 0.5, 2, 2), left, 0.0), 4 * 18 * 18 * 1e-3, 1e-9);
    EXPECT_EQ(reachableFreeVolume(grid, all, Eigen::Vector3d(0.05, 0.5, 0.5), 0.0), 0.0);  // start in a wall
    EXPECT_EQ(reachableFreeVolume(grid, all, Eigen::Vector3d(5, 5, 5), 0.0), 0.0);         // outside
}
