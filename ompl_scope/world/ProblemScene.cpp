/* ompl_scope: building the ground-truth scene of a problem (load or generate, voxelise, FCL model,
   start-pose check). */
#include "ompl_scope/world/Loaders.h"
#include "ompl_scope/world/Problem.h"
#include "ompl_scope/util/Error.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        std::string lowerExtension(const std::string &path)
        {
            std::string e = std::filesystem::path(path).extension().string();
            for (char &c : e)
                c = (char)std::tolower((unsigned char)c);
            return e;
        }

        /** Occupied leaves of an OctoMap as points at the map resolution (a pruned leaf can be
            larger than one cell, so it is sampled on the cell lattice). */
        std::vector<Eigen::Vector3d> octomapPoints(const octomap::OcTree &tree, double res)
        {
            std::vector<Eigen::Vector3d> pts;
            for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
            {
                if (!tree.isNodeOccupied(*it))
                    continue;
                Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
                double size = it.getSize();
                int n = std::max(1, (int)std::ceil(size / res - 1e-9));
                double step = size / n;
                Eigen::Vector3d lo = c - Eigen::Vector3d::Constant(size / 2 - step / 2);
                for (int i = 0; i < n; ++i)
                    for (int j = 0; j < n; ++j)
                        for (int k = 0; k < n; ++k)
                            pts.push_back(lo + step * Eigen::Vector3d(i, j, k));
            }
            return pts;
        }

        /** Nearest occupied cell whose box the sphere (p, r) touches, if any. */
        bool sphereTouchesGrid(const TruthGrid &grid, const Eigen::Vector3d &p, double r, Eigen::Vector3d &hit)
        {
            const GridGeometry &g = grid.geometry();
            Cell lo = g.cellOf(p - Eigen::Vector3d::Constant(r)), hi = g.cellOf(p + Eigen::Vector3d::Constant(r));
            double best = std::numeric_limits<double>::infinity();
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int x = lo.x(); x <= hi.x(); ++x)
                    {
                        Cell c(x, y, z);
                        if (!grid.occupied(c))
                            continue;
                        Eigen::Vector3d cmin = g.origin + g.res * c.cast<double>();
                        Eigen::Vector3d q = p.cwiseMax(cmin).cwiseMin(cmin + Eigen::Vector3d::Constant(g.res));
                        double d = (q - p).norm();
                        if (d < r && d < best)
                        {
                            best = d;
                            hit = g.center(c);
                        }
                    }
            return std::isfinite(best);
        }
    }  // namespace

    Scene buildScene(const Problem &problem)
    {
        const SceneSource &src = problem.scene;
        Scene scene;
        auto truth = std::make_shared<TruthGrid>(GridGeometry::fromBox(problem.map_bounds, problem.resolution));
        SceneTransform tf;
        if (!src.epee_config.empty())
            tf = loadEpeeTransform(src.epee_config);
        if (!src.generator.empty())
        {
            scene.name = src.generator;
            try
            {
                scene.mesh = generateScene(src.generator, src.seed, problem.map_bounds, src.params);
            }
            catch (const InputError &e)
            {
                // generateScene speaks of "<api>"; say which problem file and key it was.
                if (e.file() != "<api>")
                    throw;
                std::string msg = e.what(), prefix = "<api>: " + e.field() + ": ";
                if (msg.compare(0, prefix.size(), prefix) == 0)
                    msg = msg.substr(prefix.size());
                throw InputError(problem.path, e.field() == "bounds" ? "map_bounds" : "scene.params." + e.field(), msg);
            }
            voxelizeMesh(scene.mesh, *truth);
        }
        else
        {
            scene.name = std::filesystem::path(src.file).stem().string();
            std::string ext = lowerExtension(src.file);
            if (ext == ".stl")
            {
                scene.mesh = loadStl(src.file);
                for (Eigen::Vector3d &v : scene.mesh.vertices)
                    v = tf.toWorld(v);
                voxelizeMesh(scene.mesh, *truth);
            }
            else
            {
                std::vector<Eigen::Vector3d> pts;
                if (ext == ".pcd")
                    pts = loadPcd(src.file);
                else if (ext == ".bt" || ext == ".ot")
                    pts = octomapPoints(*loadOctomap(src.file), problem.resolution);
                else
                    throw InputError(problem.path, "scene.file", "unsupported file type '" + ext + "'");
                for (Eigen::Vector3d &p : pts)
                    p = tf.toWorld(p);
                voxelizePoints(pts, *truth);
            }
        }
        if (truth->countOccupied() == 0)
            throw InputError(problem.path, "scene", "the scene has no occupied cell inside map_bounds (wrong frame or bounds?)");
        if (src.inflate > 0)
            truth->dilate(src.inflate);
        scene.truth = truth;
        scene.fclModel = scene.mesh.triangles.empty() ? FclTruthModel::fromGrid(*truth) : FclTruthModel::fromMesh(scene.mesh);

        // A start inside an obstacle must be refused here, never flown.
        const double r = problem.vehicle.radius;
        Eigen::Vector3d hit = problem.start;
        bool inGrid = sphereTouchesGrid(*truth, problem.start, r, hit);
        if (inGrid || scene.fclModel->sphereCollides(problem.start, r))
        {
            std::ostringstream s;
            s << "vehicle sphere of radius " << r << " collides with the scene at (" << problem.start.x() << ", "
              << problem.start.y() << ", " << problem.start.z() << ")";
            if (inGrid)
                s << " (occupied voxel at (" << hit.x() << ", " << hit.y() << ", " << hit.z() << "))";
            throw InputError(problem.path, "start.position", s.str());
        }
        return scene;
    }
}  // namespace ompl_scope
