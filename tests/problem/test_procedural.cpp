/* Procedural scenes: deterministic per seed, inside their bounds, closed, and explorable. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Observability.h"
#include "ompl_scope/world/Problem.h"

#include <gtest/gtest.h>

#include <functional>

using namespace ompl_scope;

namespace
{
    const std::string kProblems = OMPL_SCOPE_SOURCE_DIR "/problems";
    const std::vector<std::string> kGenerators{"office",       "maze",   "tunnel", "two_floor",
                                               "three_storey", "atrium", "ramp"};
    const Box3 kBig{{-200, -200, -10}, {200, 200, 50}};

    bool sameMesh(const TriangleMesh &a, const TriangleMesh &b)
    {
        if (a.vertices.size() != b.vertices.size() || a.triangles.size() != b.triangles.size())
            return false;
        for (size_t i = 0; i < a.vertices.size(); ++i)
            if (a.vertices[i] != b.vertices[i])
                return false;
        for (size_t i = 0; i < a.triangles.size(); ++i)
            if (a.triangles[i] != b.triangles[i])
                return false;
        return true;
    }

    void expectInputError(const std::function<void()> &f, const std::string &key)
    {
        try
        {
            f();
            ADD_FAILURE() << "no InputError for " << key;
        }
        catch (const InputError &e)
        {
            EXPECT_EQ(e.field(), key) << e.what();
        }
    }
}  // namespace

TEST(Procedural, SameSeedSameMeshOtherSeedOtherMesh)
{
    for (const std::string &g : kGenerators)
    {
        SCOPED_TRACE(g);
        TriangleMesh a = generateScene(g, 7, kBig, {}), b = generateScene(g, 7, kBig, {});
        TriangleMesh c = generateScene(g, 8, kBig, {});
        EXPECT_GT(a.triangles.size(), 12u);
        EXPECT_TRUE(sameMesh(a, b));
        EXPECT_FALSE(sameMesh(a, c));
    }
}

TEST(Procedural, MeshLiesInsideTheAnnouncedExtent)
{
    for (const std::string &g : kGenerators)
        for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u})
        {
            SCOPED_TRACE(g + " seed " + std::to_string(seed));
            Box3 e = generatorExtent(g, {});
            Box3 grown{e.min.array() - 1e-9, e.max.array() + 1e-9};
            TriangleMesh m = generateScene(g, seed, e, {});
            for (const Eigen::Vector3d &v : m.vertices)
                ASSERT_TRUE(grown.contains(v)) << v.transpose();
            for (const Eigen::Vector3i &t : m.triangles)
                ASSERT_TRUE((t.array() >= 0).all() && (t.array() < (int)m.vertices.size()).all());
        }
}

TEST(Procedural, BadParametersAreInputErrors)
{
    expectInputError([] { generateScene("castle", 1, kBig, {}); }, "generator");
    expectInputError([] { generatorDefaults("castle"); }, "generator");
    expectInputError([] { generateScene("office", 1, kBig, {{"rooms", 3}}); }, "rooms");
    expectInputError([] { generateScene("office", 1, kBig, {{"door_width", 0.5}}); }, "door_width");
    expectInputError([] { generateScene("office", 1, kBig, {{"size_y", 11}}); }, "size_y");
    expectInputError([] { generateScene("maze", 1, kBig, {{"cells_x", 3.5}}); }, "cells_x");
    expectInputError([] { generateScene("tunnel", 1, kBig, {{"width_max", 2.0}}); }, "width_max");
    expectInputError([] { generateScene("two_floor", 1, kBig, {{"size_x", 5}}); }, "size_x");
    Box3 small{{-5, -5, -1}, {5, 5, 4}};
    expectInputError([&] { generateScene("maze", 1, small, {}); }, "bounds");
    EXPECT_EQ(generatorDefaults("maze").count("cell_size"), 1u);
}

TEST(Procedural, ScenesAreClosedAndConnected)
{
    for (const std::string &g : kGenerators)
    {
        SCOPED_TRACE(g);
        Problem p = loadProblem(kProblems + "/" + g + ".yaml");
        Scene s = buildScene(p);
        // Closed: a flood from the start reaches nothing outside the building's extent.
        Box3 extent = generatorExtent(g, p.scene.params);
        double inMap = reachableFreeVolume(*s.truth, p.map_bounds, p.start, 0.0);
        double inExtent = reachableFreeVolume(*s.truth, extent, p.start, 0.0);
        EXPECT_GT(inMap, 0.0);
        EXPECT_DOUBLE_EQ(inMap, inExtent);
        // Explorable: most of the interior is reachable with the planner's clearance.
        double v = reachableFreeVolume(*s.truth, p.task_box, p.start, 0.25);
        // The tunnel fills only part of its square footprint (as darpa_tunnel does its box).
        EXPECT_GT(v, (g == "tunnel" ? 0.15 : 0.4) * p.task_box.volume());
    }
}

TEST(Procedural, EveryMazeCellIsReachable)
{
    Problem p = loadProblem(kProblems + "/maze.yaml");
    p.resolution = 0.2;  // one flood per cell: a coarser grid keeps this fast
    Scene s = buildScene(p);
    const int nx = (int)p.scene.params.at("cells_x"), ny = (int)p.scene.params.at("cells_y");
    const double c = p.scene.params.at("cell_size");
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
        {
            Eigen::Vector3d centre(-nx * c / 2 + (i + 0.5) * c, -ny * c / 2 + (j + 0.5) * c, 1.0);
            Box3 probe{centre.array() - 0.2, centre.array() + 0.2};
            EXPECT_GT(reachableFreeVolume(*s.truth, probe, p.start, 0.25), 0.0) << "cell " << i << ", " << j;
        }
}

TEST(Procedural, StaircaseJoinsTheTwoFloors)
{
    Problem p = loadProblem(kProblems + "/two_floor.yaml");
    Scene s = buildScene(p);
    const auto d = generatorDefaults("two_floor");
    const double upperFloor = d.at("storey_height") + d.at("slab");  // top of the upper slab
    EXPECT_GT(p.task_box.max.z(), upperFloor + 2.0);                 // the task box spans both floors
    Box3 lower = p.task_box, upper = p.task_box;
    lower.max.z() = d.at("storey_height");
    upper.min.z() = upperFloor;
    double all = reachableFreeVolume(*s.truth, p.task_box, p.start, 0.25);
    double below = reachableFreeVolume(*s.truth, lower, p.start, 0.25);
    double above = all - below;  // reachable free volume above the upper slab
    double floorArea = (p.task_box.max.x() - p.task_box.min.x()) * (p.task_box.max.y() - p.task_box.min.y());
    std::printf("two_floor: reachable %.1f m^3, lower storey %.1f, upper storey %.1f\n", all, below, above);
    EXPECT_GT(below, 0.3 * floorArea * d.at("storey_height"));
    EXPECT_GT(above, 0.3 * floorArea * d.at("storey_height"));
    // And back down: from a start in the upper hall the lower storey is reachable too.
    Eigen::Vector3d upStart(-3.0, 1.0, upperFloor + 1.0);
    ASSERT_FALSE(s.fclModel->sphereCollides(upStart, 0.5));
    EXPECT_GT(reachableFreeVolume(*s.truth, lower, upStart, 0.25), 0.3 * floorArea * d.at("storey_height"));
}

TEST(Procedural, EveryStoreyIsReachable)
{
    // The multi-storey families: from the start on the ground floor, each storey's own slice of the
    // task box (floor top to slab underside) is reachable over a good part of its floor area.
    for (const std::string g : {"two_floor", "three_storey", "atrium", "ramp"})
    {
        SCOPED_TRACE(g);
        Problem p = loadProblem(kProblems + "/" + g + ".yaml");
        p.resolution = 0.2;  // a coarser grid keeps the floods fast
        Scene s = buildScene(p);
        const auto d = generatorDefaults(g);
        const double H = d.at("storey_height"), h = H + d.at("slab");
        const int storeys = d.count("storeys") ? (int)d.at("storeys") : 2;
        const double floorArea = (p.task_box.max.x() - p.task_box.min.x()) * (p.task_box.max.y() - p.task_box.min.y());
        for (int k = 0; k < storeys; ++k)
        {
            Box3 slice = p.task_box;
            slice.min.z() = k * h;
            slice.max.z() = k * h + H;
            EXPECT_GT(reachableFreeVolume(*s.truth, slice, p.start, 0.25), 0.3 * floorArea * H) << "storey " << k;
        }
    }
}
