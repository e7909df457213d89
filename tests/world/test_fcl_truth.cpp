/* Tests of the FCL truth models: exact contact distances, and mesh/voxel models agreeing on a scene. */
#include "ompl_scope/world/Loaders.h"
#include "ompl_scope/world/Scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

using namespace ompl_scope;

namespace
{
    std::string mapPath(const std::string &name)
    {
        const std::string p = std::string(OMPL_SCOPE_SOURCE_DIR) + "/../shared/maps/" + name;
        EXPECT_TRUE(std::filesystem::exists(p)) << "shared map missing: " << p;
        return p;
    }
}  // namespace

TEST(FclTruth, MeshWallContactDistance)
{
    TriangleMesh m;
    m.addBox(Eigen::Vector3d(1.0, -1, -1), Eigen::Vector3d(1.2, 1, 1));  // wall face at x = 1
    const auto model = FclTruthModel::fromMesh(m);
    const double r = 0.2;
    EXPECT_TRUE(model->sphereCollides(Eigen::Vector3d(1.0 - r + 0.01, 0.3, 0.2), r));
    EXPECT_FALSE(model->sphereCollides(Eigen::Vector3d(1.0 - r - 0.01, 0.3, 0.2), r));
    // The BVH is a surface: a sphere wholly inside the solid touches no triangle.
    EXPECT_FALSE(model->sphereCollides(Eigen::Vector3d(1.1, 0.0, 0.0), 0.05));
    EXPECT_TRUE(model->sphereCollides(Eigen::Vector3d(1.5, 0.9, 0.9), 0.31));  // corner at distance 0.3
    EXPECT_FALSE(model->sphereCollides(Eigen::Vector3d(1.5, 1.2, 1.2), 0.2));
    EXPECT_THROW(FclTruthModel::fromMesh(TriangleMesh()), std::invalid_argument);
}

TEST(FclTruth, GridVoxelContactDistance)
{
    // An origin that is no multiple of the resolution: the octree must still align with the voxels.
    GridGeometry g;
    g.origin = Eigen::Vector3d(0.03, -0.07, 0.011);
    g.res = 0.1;
    g.dims = Eigen::Vector3i(20, 20, 20);
    TruthGrid grid(g);
    {
        const auto empty = FclTruthModel::fromGrid(grid);
        EXPECT_FALSE(empty->sphereCollides(g.center(Cell(5, 5, 5)), 0.3));
    }
    const Cell c(5, 6, 7);
    grid.setOccupied(c);
    const auto model = FclTruthModel::fromGrid(grid);
    const Eigen::Vector3d centre = g.center(c);
    const double r = 0.2, half = 0.5 * g.res;
    for (int a = 0; a < 3; ++a)
        for (double s : {-1.0, 1.0})
        {
            const Eigen::Vector3d dir = s * Eigen::Vector3d::Unit(a);
            EXPECT_TRUE(model->sphereCollides(centre + dir * (half + r - 0.005), r)) << a << s;
            EXPECT_FALSE(model->sphereCollides(centre + dir * (half + r + 0.005), r)) << a << s;
        }
    // Towards a corner: the corner is at distance |p - corner|.
    const Eigen::Vector3d corner = centre + Eigen::Vector3d::Constant(half),
                          diag = Eigen::Vector3d::Ones().normalized();
    EXPECT_TRUE(model->sphereCollides(corner + diag * (r - 0.005), r));
    EXPECT_FALSE(model->sphereCollides(corner + diag * (r + 0.005), r));
    // A neighbouring free voxel's centre with a small sphere.
    EXPECT_FALSE(model->sphereCollides(g.center(c + Cell(1, 0, 0)), 0.04));
    EXPECT_TRUE(model->sphereCollides(centre, 0.01));
}

TEST(FclTruth, OfficeStartAndModelsAgree)
{
    TriangleMesh mesh = loadStl(mapPath("complex_office.stl"));
    const SceneTransform tf = loadEpeeTransform(mapPath("complex_office.yaml"));
    for (auto &v : mesh.vertices)
        v = tf.toWorld(v);
    TruthGrid grid(GridGeometry::fromBox(Box3{Eigen::Vector3d(-20, -20, -1), Eigen::Vector3d(20, 20, 3)}, 0.1));
    voxelizeMesh(mesh, grid);
    const auto fromMesh = FclTruthModel::fromMesh(mesh);
    const auto fromGrid = FclTruthModel::fromGrid(grid);
    // README: (0, 0, 1) is 0.17 m from the diagonal wall; (0.5, -0.5, 1) has about 0.95 m clearance.
    for (const auto &m : {fromMesh, fromGrid})
    {
        EXPECT_TRUE(m->sphereCollides(Eigen::Vector3d(0, 0, 1), 0.2));
        EXPECT_FALSE(m->sphereCollides(Eigen::Vector3d(0.5, -0.5, 1), 0.2));
    }
    // Measured clearance there: 0.879 m to the mesh (the README's "about 0.95" is rounder), 0.781 m
    // to the voxels, which reach up to a cell diagonal nearer than the surface they cover.
    EXPECT_FALSE(fromMesh->sphereCollides(Eigen::Vector3d(0.5, -0.5, 1), 0.87));
    EXPECT_TRUE(fromMesh->sphereCollides(Eigen::Vector3d(0.5, -0.5, 1), 0.89));
    EXPECT_FALSE(fromGrid->sphereCollides(Eigen::Vector3d(0.5, -0.5, 1), 0.879 - 0.1 * std::sqrt(3.0)));
    EXPECT_FALSE(fromMesh->sphereCollides(Eigen::Vector3d(0, 0, 1), 0.17));  // measured 0.1716
    EXPECT_TRUE(fromMesh->sphereCollides(Eigen::Vector3d(0, 0, 1), 0.175));

    // Voxels cover the surfaces: a mesh contact implies a voxel contact, and a voxel contact
    // implies a mesh contact once the sphere grows by a cell diagonal.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> xy(-15.0, 15.0), z(0.0, 2.5);
    int meshHits = 0, disagreements = 0;
    const double r = 0.2, slack = 0.1 * std::sqrt(3.0);
    for (int i = 0; i < 3000; ++i)
    {
        const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
        const bool m = fromMesh->sphereCollides(p, r), v = fromGrid->sphereCollides(p, r);
        meshHits += m;
        disagreements += (m && !v) || (v && !fromMesh->sphereCollides(p, r + slack));
    }
    EXPECT_GT(meshHits, 100);
    EXPECT_EQ(disagreements, 0);
}
