/* ompl_scope: building the ground-truth scene of a problem (load or generate, voxelise, FCL model,
   start-pose check). */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Loaders.h"
#include "ompl_scope/world/Problem.h"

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
            larger than one cell, so it is sampled on the cell lattice). Only the part of a leaf
            inside clip (the map bounds in the tree's frame) is sampled: a pruned leaf near the
            root spans kilometres, which would be ~1e13 points. */
        std::vector<Eigen::Vector3d> octomapPoints(const octomap::OcTree &tree, double res, const Box3 &clip)
        {
            std::vector<Eigen::Vector3d> pts;
            for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
            {
                if (!tree.isNodeOccupied(*it))
                    continue;
                const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ()),
                    half = Eigen::Vector3d::Constant(it.getSize() / 2);
                const Eigen::Vector3d lo = (c - half).cwiseMax(clip.min), hi = (c + half).cwiseMin(clip.max);
                if ((hi.array() < lo.array()).any())
                    continue;
                Eigen::Vector3i n;
                for (int a = 0; a < 3; ++a)
                    n[a] = std::max(1, (int)std::ceil((hi[a] - lo[a]) / res - 1e-9));
                const Eigen::Vector3d step = (hi - lo).cwiseQuotient(n.cast<double>());
                for (int i = 0; i < n.x(); ++i)
                    for (int j = 0; j < n.y(); ++j)
                        for (int k = 0; k < n.z(); ++k)
                            pts.push_back(lo + step.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)));
            }
            return pts;
        }

        /** Axis-aligned box of the map bounds in the scene file's frame (inverse of toWorld). */
        Box3 boundsInSceneFrame(const Box3 &world, const SceneTransform &tf)
        {
            Box3 b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                   Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
            for (int k = 0; k < 8; ++k)
            {
                const Eigen::Vector3d w((k & 1) ? world.max.x() : world.min.x(),
                                        (k & 2) ? world.max.y() : world.min.y(),
                                        (k & 4) ? world.max.z() : world.min.z());
                const Eigen::Vector3d m =
                    (tf.T_m_w.topLeftCorner<3, 3>() * w + tf.T_m_w.topRightCorner<3, 1>()) / tf.scale;
                b.min = b.min.cwiseMin(m);
                b.max = b.max.cwiseMax(m);
            }
            return b;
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
                    pts = octomapPoints(*loadOctomap(src.file), problem.resolution,
                                        boundsInSceneFrame(problem.map_bounds, tf));
                else
                    throw InputError(problem.path, "scene.file", "unsupported file type '" + ext + "'");
                for (Eigen::Vector3d &p : pts)
                    p = tf.toWorld(p);
                voxelizePoints(pts, *truth);
            }
        }
        if (truth->countOccupied() == 0)
            throw InputError(problem.path, "scene",
                             "the scene has no occupied cell inside map_bounds (wrong frame or bounds?)");
        if (src.inflate > 0)
            truth->dilate(src.inflate);
        scene.truth = truth;
        scene.fclModel =
            scene.mesh.triangles.empty() ? FclTruthModel::fromGrid(*truth) : FclTruthModel::fromMesh(scene.mesh);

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
