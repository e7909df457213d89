/* ompl_scope: FCL models of the ground truth (mesh BVH or voxel octree) for the collision audit. */
#include "ompl_scope/world/Scene.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <stdexcept>

namespace ompl_scope
{
    namespace
    {
        /** \brief Truth model holding one FCL collision object (mesh BVH or octree). */
        class FclObjectModel : public FclTruthModel
        {
        public:
            /** \brief Wraps geom at pose tf; keep keeps the octomap the FCL octree points into. */
            FclObjectModel(std::shared_ptr<fcl::CollisionGeometryd> geom, const fcl::Transform3d &tf,
                           std::shared_ptr<const octomap::OcTree> keep = nullptr)
              : object_(std::move(geom), tf), tree_(std::move(keep))
            {
                object_.computeAABB();
            }

            /** \brief FCL collide of a sphere at p against the truth object. */
            bool sphereCollides(const Eigen::Vector3d &p, double radius) const override
            {
                fcl::CollisionObjectd sphere(std::make_shared<fcl::Sphered>(radius),
                                             fcl::Transform3d(Eigen::Translation3d(p)));
                sphere.computeAABB();
                // GST_INDEP: libccd is inexact against the octree's boxes (reference notes, 4).
                fcl::CollisionRequestd request(1, false, 1, false, true, fcl::GST_INDEP);
                fcl::CollisionResultd result;
                fcl::collide(&object_, &sphere, request, result);
                return result.isCollision();
            }

        private:
            fcl::CollisionObjectd object_;
            // fcl::OcTree holds a live pointer into this octomap, so it must outlive object_.
            std::shared_ptr<const octomap::OcTree> tree_;
        };
    }  // namespace

    std::shared_ptr<FclTruthModel> FclTruthModel::fromMesh(const TriangleMesh &mesh)
    {
        if (mesh.triangles.empty())
            throw std::invalid_argument("FclTruthModel::fromMesh: the mesh has no triangles");
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        std::vector<fcl::Triangle> tris;
        tris.reserve(mesh.triangles.size());
        for (const Eigen::Vector3i &t : mesh.triangles)
            tris.emplace_back(t[0], t[1], t[2]);
        bvh->beginModel((int)tris.size(), (int)mesh.vertices.size());
        bvh->addSubModel(mesh.vertices, tris);
        bvh->endModel();
        return std::make_shared<FclObjectModel>(bvh, fcl::Transform3d::Identity());
    }

    std::shared_ptr<FclTruthModel> FclTruthModel::fromGrid(const TruthGrid &grid)
    {
        const GridGeometry &g = grid.geometry();
        // OctoMap cells are [k res, (k+1) res) about its own origin. Building the tree in grid
        // coordinates (cell c at res * c) and placing the FCL object at g.origin makes each octree
        // leaf coincide with its truth voxel whatever the grid origin is.
        auto tree = std::make_shared<octomap::OcTree>(g.res);
        const float occ = tree->getClampingThresMaxLog();
        for (std::size_t idx = 0; idx < grid.data().size(); ++idx)
        {
            if (!grid.data()[idx])
                continue;
            const Eigen::Vector3d q = g.res * (g.cellOfIndex(idx).cast<double>() + Eigen::Vector3d::Constant(0.5));
            tree->setNodeValue(octomap::point3d((float)q.x(), (float)q.y(), (float)q.z()), occ, true);
        }
        // FCL prunes its traversal on inner-node occupancy: without this every obstacle is missed.
        tree->updateInnerOccupancy();
        tree->prune();
        auto geom = std::make_shared<fcl::OcTreed>(tree);
        return std::make_shared<FclObjectModel>(geom, fcl::Transform3d(Eigen::Translation3d(g.origin)), tree);
    }
}  // namespace ompl_scope
